//! The joint cover's speed targets (issue 3): decomposing 10,000 polygons (about 100,000
//! vertices) in 2D and 1,000 boxes in 3D, and the throughput of `locate` + `trace`, the hot
//! path of classification, in cells visited per second. Scenes are generated deterministically
//! (`benches/common`), at the default resolution.
//!
//! `cargo bench -p finer-jointcover --bench cover` (add a filter such as `trace` to run one).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use finer_jointcover::scene::Scene;
use finer_jointcover::{DecomposeOptions, JointCover, decompose};

mod common;

use common::{boxes_3d, free_points, polygons_2d};

fn scene(text: &str) -> Scene {
    Scene::from_json_str(text, None).unwrap_or_else(|e| panic!("{e}"))
}

fn cover(scene: &Scene) -> JointCover {
    decompose(scene, &DecomposeOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

/// Traces the polyline through `points` (each segment from where the last one ended, the
/// end cell as the hint), returning the cells visited.
fn trace_all(
    c: &JointCover,
    points: &[Vec<f64>],
    out: &mut Vec<finer_jointcover::WalkStep>,
) -> usize {
    let mut hint = 0;
    let mut steps = 0;
    for w in points.windows(2) {
        out.clear();
        let end = c
            .trace_into(&w[0], &w[1], hint, out)
            .unwrap_or_else(|e| panic!("{e}"));
        hint = end.cell;
        steps += end.steps;
    }
    steps
}

fn walks(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    c: &JointCover,
) {
    let points = free_points(c, 2000, 5);
    let mut out = Vec::new();
    // The walks over the walk index (built here, not in the timed loop).
    c.prepare_walks();
    let steps = trace_all(c, &points, &mut out);
    g.throughput(Throughput::Elements(steps as u64));
    g.bench_function(
        format!(
            "locate + trace, {name}, {} segments, {steps} steps",
            points.len() - 1
        ),
        |b| b.iter(|| trace_all(c, &points, &mut out)),
    );
    g.throughput(Throughput::Elements(points.len() as u64));
    g.bench_function(format!("locate, {name}, {} points", points.len()), |b| {
        b.iter(|| {
            let mut hint = 0;
            for p in &points {
                hint = c.locate(p, hint).map(|l| l.cell).unwrap_or(0);
            }
            hint
        })
    });
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("cover");
    g.sample_size(10);
    let polygons = scene(&polygons_2d(100));
    g.bench_function("decompose 2D, 10,000 polygons", |b| {
        b.iter(|| cover(&polygons))
    });
    let boxes = scene(&boxes_3d(10));
    g.bench_function("decompose 3D, 1,000 boxes", |b| b.iter(|| cover(&boxes)));
    g.finish();

    let mut g = c.benchmark_group("walk");
    g.sample_size(20);
    let c2 = cover(&polygons);
    walks(&mut g, "2D 10,000 polygons", &c2);
    drop(c2);
    let c3 = cover(&boxes);
    walks(&mut g, "3D 1,000 boxes", &c3);
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
