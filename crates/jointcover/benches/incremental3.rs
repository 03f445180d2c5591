//! Moving one box of the 1,000-box 3D scene (the `cover` benchmark's scene, at its default
//! resolution): the incremental update against a rebuild of the same scene at the same
//! resolution, in the same run.
//!
//! `cargo bench -p finer-jointcover --bench incremental3`

use criterion::{Criterion, criterion_group, criterion_main};
use finer_jointcover::scene::Scene;
use finer_jointcover::{DecomposeOptions, IncrementalCover3, decompose};

mod common;

fn scene(text: &str) -> Scene {
    Scene::from_json_str(text, None).unwrap_or_else(|e| panic!("{e}"))
}

fn bench(c: &mut Criterion) {
    let side = 10;
    let original = scene(&common::boxes_3d(side));
    // A box in the middle of the room (above the floor), moved a little.
    let moved = scene(&common::boxes_3d_with(
        side,
        Some(([5, 5, 5], [0.03, 0.02, 0.01])),
    ));
    let mut inc = IncrementalCover3::new(&original, &DecomposeOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let options = DecomposeOptions {
        resolution: Some(inc.resolution()),
    };
    let mut g = c.benchmark_group("incremental 3D, 1,000 boxes");
    g.sample_size(10);
    g.bench_function("rebuild", |b| {
        b.iter(|| decompose(&original, &options).map(|c| c.regions.len()))
    });
    // Moved and back on alternate iterations.
    let mut there = false;
    g.bench_function("move one box", |b| {
        b.iter(|| {
            let target = if there { &original } else { &moved };
            there = !there;
            inc.update(target).map(|()| inc.cover().regions.len())
        })
    });
    g.finish();
    // Where an update's time goes: the mean of each step over 10 more moves.
    let runs = 10;
    let mut sums: Vec<(&'static str, f64)> = Vec::new();
    for _ in 0..runs {
        let target = if there { &original } else { &moved };
        there = !there;
        inc.update(target).unwrap_or_else(|e| panic!("{e}"));
        for (i, &(name, seconds)) in inc.last_update().phases.iter().enumerate() {
            if sums.len() <= i {
                sums.push((name, 0.0));
            }
            sums[i].1 += seconds;
        }
    }
    let s = inc.last_update();
    eprintln!(
        "last move: {} points out, {} in, {} rounds replayed, {} points in local tetrahedralizations, rebuilt: {}",
        s.points_removed, s.points_inserted, s.rounds, s.local_points, s.rebuilt
    );
    for (name, seconds) in sums {
        eprintln!("  {name}: {:.3} ms", 1e3 * seconds / runs as f64);
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
