//! Criterion benchmarks of `delaunay_3d`: 100k and 1M uniform points and the 50³ grid.
//! `benches/compare_cgal_3d.sh` runs them and CGAL's `Delaunay_triangulation_3` back to back.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

#[allow(dead_code)]
mod dt3_cases;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("delaunay_3d");
    group.sample_size(10);
    group.warm_up_time(Duration::from_millis(500));
    for (name, kind, n) in [
        ("uniform_100k", "uniform", 100_000),
        ("grid_50", "grid", 50),
        ("uniform_1M", "uniform", 1_000_000),
    ] {
        let Some(points) = dt3_cases::case(kind, n) else {
            continue;
        };
        println!(
            "{name}: {} points, checksum {:.6}",
            points.len(),
            dt3_cases::checksum(&points)
        );
        let secs = if points.len() >= 1_000_000 { 40 } else { 8 };
        group.measurement_time(Duration::from_secs(secs));
        group.bench_with_input(BenchmarkId::from_parameter(name), &points, |b, p| {
            b.iter(|| {
                let t =
                    finer_triangulate::delaunay_3d(black_box(p)).unwrap_or_else(|e| panic!("{e}"));
                black_box(t.tetrahedra().len())
            });
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
