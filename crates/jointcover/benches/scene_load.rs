//! Loading and validating large scenes, and their feature sizes: the part of `finer decompose`
//! that runs before sampling. Scenes are generated deterministically.

use criterion::{Criterion, criterion_group, criterion_main};
use finer_jointcover::scene::Scene;

mod common;

use common::{boxes_3d, polygons_2d};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("scene");
    g.sample_size(10);
    let text2 = polygons_2d(100);
    g.bench_function("load 10,000 polygons (100,000 vertices)", |b| {
        b.iter(|| Scene::from_json_str(&text2, None).map(|s| s.obstacle_count()))
    });
    let scene2 = Scene::from_json_str(&text2, None).unwrap_or_else(|e| panic!("{e}"));
    g.bench_function("feature sizes, 10,000 polygons", |b| {
        b.iter(|| scene2.feature_sizes())
    });
    let text3 = boxes_3d(10);
    g.bench_function("load 1,000 boxes", |b| {
        b.iter(|| Scene::from_json_str(&text3, None).map(|s| s.obstacle_count()))
    });
    let scene3 = Scene::from_json_str(&text3, None).unwrap_or_else(|e| panic!("{e}"));
    g.bench_function("feature sizes, 1,000 boxes", |b| {
        b.iter(|| scene3.feature_sizes())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
