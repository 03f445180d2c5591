//! 2D Delaunay and constrained Delaunay triangulation: finer against spade's bulk loading, on the
//! same point sets in the same run.
//!
//! Run with `cargo bench -p finer-triangulate --bench delaunay_2d`; peak memory is measured by the
//! separate `peak_memory_2d` binary.
#![allow(clippy::unwrap_used)]

mod inputs;

use std::hint::black_box;
use std::time::Duration;

use criterion::{BatchSize, BenchmarkId, Criterion, criterion_group, criterion_main};
use finer_triangulate::{constrained_delaunay_2d, delaunay_2d};
use spade::{ConstrainedDelaunayTriangulation, DelaunayTriangulation, Point2, Triangulation};

fn spade_points(points: &[[f64; 2]]) -> Vec<Point2<f64>> {
    points.iter().map(|p| Point2::new(p[0], p[1])).collect()
}

fn finer_vs_spade(c: &mut Criterion, name: &str, points: &[[f64; 2]], samples: usize) {
    let mut group = c.benchmark_group(format!("delaunay_2d/{name}"));
    group
        .sample_size(samples)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(8));
    group.bench_function(BenchmarkId::new("finer", points.len()), |b| {
        b.iter(|| {
            let t = delaunay_2d(black_box(points)).unwrap();
            black_box(t.triangles().len())
        })
    });
    let sp = spade_points(points);
    group.bench_function(BenchmarkId::new("spade", points.len()), |b| {
        b.iter_batched(
            || sp.clone(),
            |v| {
                let t = DelaunayTriangulation::<Point2<f64>>::bulk_load(v).unwrap();
                black_box(t.num_inner_faces())
            },
            BatchSize::LargeInput,
        )
    });
    group.finish();
}

fn uniform(c: &mut Criterion) {
    finer_vs_spade(c, "uniform", &inputs::uniform(100_000, 1), 20);
    finer_vs_spade(c, "uniform", &inputs::uniform(1_000_000, 2), 10);
}

fn grid(c: &mut Criterion) {
    finer_vs_spade(c, "grid", &inputs::grid(1000), 10);
}

fn constrained(c: &mut Criterion) {
    let (points, edges) = inputs::polygons(100, 10, 3);
    let mut group = c.benchmark_group("constrained_2d/polygons");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(6));
    group.bench_function(BenchmarkId::new("finer", points.len()), |b| {
        b.iter(|| {
            let t = constrained_delaunay_2d(black_box(&points), black_box(&edges)).unwrap();
            black_box(t.triangulation().triangles().len())
        })
    });
    let sp = spade_points(&points);
    let sp_edges: Vec<[usize; 2]> = edges
        .iter()
        .map(|e| [e[0] as usize, e[1] as usize])
        .collect();
    group.bench_function(BenchmarkId::new("spade", points.len()), |b| {
        b.iter_batched(
            || (sp.clone(), sp_edges.clone()),
            |(v, e)| {
                let t =
                    ConstrainedDelaunayTriangulation::<Point2<f64>>::bulk_load_cdt(v, e).unwrap();
                black_box(t.num_inner_faces())
            },
            BatchSize::LargeInput,
        )
    });
    group.finish();
}

criterion_group!(benches, uniform, grid, constrained);
criterion_main!(benches);
