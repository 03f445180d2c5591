//! Times `trace_into` and `locate` on the large generated benchmark scenes against the
//! straightforward walks over the cell arrays (`trace_direct_into`, `locate_direct`: what a
//! cover uses before its walk index pays; development aid, for profiling):
//! `cargo run --release -p finer-jointcover --example walkprof -- 3d 10` (scene, rounds; add
//! `new` or `old` as a third argument to time one of them only).
#[path = "../benches/common/mod.rs"]
mod common;

use std::time::Instant;

use finer_jointcover::WalkStep;

/// User + system CPU seconds of this thread (wall time is unreliable on a shared machine).
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").unwrap_or_default();
    let fields: Vec<&str> = stat
        .rsplit(')')
        .next()
        .unwrap_or("")
        .split_whitespace()
        .collect();
    let ticks = |i: usize| {
        fields
            .get(i)
            .and_then(|s| s.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    // Fields 14 and 15 of stat (utime, stime), counted after the command name's ')'.
    (ticks(11) + ticks(12)) / 100.0
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map_or("3d", |s| s.as_str());
    let rounds: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(10);
    let only = args.get(3).map_or("", |s| s.as_str());
    let text = match which {
        "2d" => common::polygons_2d(100),
        "3d2" => common::boxes_3d(2),
        "3d4" => common::boxes_3d(4),
        _ => common::boxes_3d(10),
    };
    let scene = finer_jointcover::scene::Scene::from_json_str(&text, None)?;
    let t = Instant::now();
    let cover = finer_jointcover::decompose(&scene, &Default::default())?;
    println!(
        "built in {:.2}s, {} cells",
        t.elapsed().as_secs_f64(),
        cover.mesh.cells.len()
    );
    let t = Instant::now();
    cover.prepare_walks();
    cover.locate(&vec![cover.bounds.0[0]; cover.dim()], 0)?;
    println!(
        "first walk (builds the walk index): {:.3}s",
        t.elapsed().as_secs_f64()
    );
    let points = common::free_points(&cover, 2000, 5);
    let mut out: Vec<WalkStep> = Vec::new();
    let mut reference: Vec<WalkStep> = Vec::new();
    // Same results first.
    let (mut hint, mut ref_hint) = (0, 0);
    for w in points.windows(2) {
        out.clear();
        reference.clear();
        let end = cover.trace_into(&w[0], &w[1], hint, &mut out)?;
        let reference_end = cover.trace_direct_into(&w[0], &w[1], ref_hint, &mut reference)?;
        assert_eq!(end, reference_end);
        assert_eq!(out, reference);
        hint = end.cell;
        ref_hint = reference_end.cell;
    }
    // Rounds alternate between the two walks, so that both see the same machine load.
    let mut trace_cpu = [0.0f64; 2];
    let mut trace_wall = [0.0f64; 2];
    let mut locate_wall = [0.0f64; 2];
    let mut steps = [0usize; 2];
    let run = |i: usize| only.is_empty() || only == ["new", "old"][i];
    for _ in 0..rounds {
        for (i, new) in [true, false].into_iter().enumerate() {
            if !run(i) {
                continue;
            }
            let t = Instant::now();
            let cpu = cpu_seconds();
            let mut hint = 0;
            for w in points.windows(2) {
                out.clear();
                if new {
                    let end = cover.trace_into(&w[0], &w[1], hint, &mut out)?;
                    hint = end.cell;
                    steps[i] += end.steps;
                } else {
                    let end = cover.trace_direct_into(&w[0], &w[1], hint, &mut out)?;
                    hint = end.cell;
                    steps[i] += end.steps;
                }
            }
            trace_wall[i] += t.elapsed().as_secs_f64();
            trace_cpu[i] += cpu_seconds() - cpu;
            let t = Instant::now();
            let mut h = 0;
            for p in &points {
                h = if new {
                    cover.locate(p, h).map(|l| l.cell).unwrap_or(0)
                } else {
                    cover.locate_direct(p, h).unwrap_or(0)
                };
            }
            locate_wall[i] += t.elapsed().as_secs_f64();
        }
    }
    for i in 0..2 {
        if !run(i) {
            continue;
        }
        println!(
            "{} trace: {} steps/round, {:.1} ns/step ({:.1} CPU), {:.2} M steps/s; locate {:.2} k points/s",
            ["new", "old"][i],
            steps[i] / rounds,
            trace_wall[i] * 1e9 / steps[i] as f64,
            trace_cpu[i] * 1e9 / steps[i] as f64,
            steps[i] as f64 / trace_wall[i] / 1e6,
            (rounds * points.len()) as f64 / locate_wall[i] / 1e3
        );
    }
    Ok(())
}
