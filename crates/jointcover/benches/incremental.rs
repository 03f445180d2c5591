//! Moving one obstacle of a 1,024-obstacle 2D scene: the incremental update against a rebuild
//! of the same scene at the same resolution, in the same run.

use criterion::{Criterion, criterion_group, criterion_main};
use finer_jointcover::scene::{ObstacleId, Scene};
use finer_jointcover::{DecomposeOptions, IncrementalCover2, decompose};

mod common;

fn bench(c: &mut Criterion) {
    let text = common::polygons_2d(32);
    let scene = Scene::from_json_str(&text, None).unwrap_or_else(|e| panic!("{e}"));
    let mut inc = IncrementalCover2::new(&scene, &DecomposeOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let options = DecomposeOptions {
        resolution: Some(inc.resolution()),
    };
    let mut g = c.benchmark_group("incremental 2D, 1,024 polygons");
    g.sample_size(20);
    g.bench_function("rebuild", |b| {
        b.iter(|| decompose(&scene, &options).map(|c| c.regions.len()))
    });
    // The polygon in the middle, moved a little and back on alternate iterations.
    let id = ObstacleId(16 * 32 + 16 + 1);
    let mut sign = 1.0;
    g.bench_function("move one obstacle", |b| {
        b.iter(|| {
            let r = inc.move_obstacle(id, [0.03 * sign, 0.02 * sign]);
            sign = -sign;
            r.map(|()| inc.cover().regions.len())
        })
    });
    // A move followed by one walk: the first walk after an edit pays for the walk index.
    g.bench_function("move one obstacle, then locate a point", |b| {
        b.iter(|| {
            let r = inc.move_obstacle(id, [0.03 * sign, 0.02 * sign]);
            sign = -sign;
            r.map(|()| inc.cover().locate(&[0.5, 0.5], 0).is_ok())
        })
    });
    g.finish();
    // Where an update's time goes: the mean of each step over 100 more moves.
    let runs = 100;
    let mut sums: Vec<(&'static str, f64)> = Vec::new();
    let (mut local, mut assembling) = (0.0, 0.0);
    for _ in 0..runs {
        inc.move_obstacle(id, [0.03 * sign, 0.02 * sign])
            .unwrap_or_else(|e| panic!("{e}"));
        sign = -sign;
        let s = inc.last_update();
        local += s.seconds_local;
        assembling += s.seconds_assemble;
        for (i, &(name, seconds)) in s.phases.iter().enumerate() {
            if sums.len() <= i {
                sums.push((name, 0.0));
            }
            sums[i].1 += seconds;
        }
    }
    let s = inc.last_update();
    eprintln!(
        "last move: {} triangles changed, {} points out, {} in; mean of {runs} moves: {:.3} ms local, {:.3} ms assembling",
        s.triangles_changed,
        s.points_removed,
        s.points_inserted,
        1e3 * local / runs as f64,
        1e3 * assembling / runs as f64
    );
    for (name, seconds) in sums {
        eprintln!("  {name}: {:.3} ms", 1e3 * seconds / runs as f64);
    }
    // Removing and adding renumber obstacle ids: a rougher path, timed here only (mean of 10
    // removals of the middle polygon, each added back at the end).
    let (mut removing, mut adding) = (0.0, 0.0);
    let rounds = 10;
    for _ in 0..rounds {
        let p = inc.plane().polygons[id.0 as usize - 1].clone();
        let t = std::time::Instant::now();
        inc.remove_obstacle(id).unwrap_or_else(|e| panic!("{e}"));
        removing += t.elapsed().as_secs_f64();
        let t = std::time::Instant::now();
        inc.add_obstacle(&p.name, &p.vertices)
            .unwrap_or_else(|e| panic!("{e}"));
        adding += t.elapsed().as_secs_f64();
    }
    for (name, seconds) in &inc.last_update().phases {
        eprintln!("  (last add) {name}: {:.3} ms", 1e3 * seconds);
    }
    eprintln!(
        "remove one obstacle: {:.3} ms, add one: {:.3} ms (mean of {rounds})",
        1e3 * removing / rounds as f64,
        1e3 * adding / rounds as f64
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
