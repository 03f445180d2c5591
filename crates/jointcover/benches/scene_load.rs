//! Loading and validating large scenes, and their feature sizes: the part of `finer decompose`
//! that runs before sampling. Scenes are generated deterministically.

use criterion::{Criterion, criterion_group, criterion_main};
use finer_jointcover::scene::Scene;

struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `side * side` star-shaped 10-gons (concave), one per unit cell.
fn polygons_2d(side: usize) -> String {
    let mut rng = Lcg(7);
    let mut obstacles = Vec::new();
    for i in 0..side {
        for j in 0..side {
            let (cx, cy) = (i as f64 + 0.5, j as f64 + 0.5);
            let pts: Vec<String> = (0..10)
                .map(|k| {
                    let a = k as f64 * std::f64::consts::TAU / 10.0 + 0.1 * rng.next();
                    let r = if k % 2 == 0 { 0.4 } else { 0.2 } * (0.8 + 0.2 * rng.next());
                    format!("[{}, {}]", cx + r * a.cos(), cy + r * a.sin())
                })
                .collect();
            obstacles.push(format!(
                r#"{{"name": "p{i}-{j}", "polygon": [{}]}}"#,
                pts.join(", ")
            ));
        }
    }
    format!(
        r#"{{"format": "finer-scene/1", "dim": 2, "bounds": {{"min": [0, 0], "max": [{side}, {side}]}},
          "obstacles": [{}]}}"#,
        obstacles.join(",\n")
    )
}

/// `side^3` boxes, one per unit cell, the bottom layer standing on the floor.
fn boxes_3d(side: usize) -> String {
    let mut rng = Lcg(11);
    let mut obstacles = Vec::new();
    for i in 0..side {
        for j in 0..side {
            for k in 0..side {
                let lo: Vec<f64> = [i, j, k]
                    .iter()
                    .map(|&c| c as f64 + 0.1 + 0.2 * rng.next())
                    .collect();
                let hi: Vec<f64> = lo.iter().map(|&c| c + 0.3 + 0.3 * rng.next()).collect();
                let lo_z = if k == 0 { 0.0 } else { lo[2] };
                obstacles.push(format!(
                    r#"{{"name": "b{i}-{j}-{k}", "box": {{"min": [{}, {}, {lo_z}], "max": [{}, {}, {}]}}}}"#,
                    lo[0], lo[1], hi[0], hi[1], hi[2]
                ));
            }
        }
    }
    format!(
        r#"{{"format": "finer-scene/1", "dim": 3, "bounds": {{"min": [0, 0, 0], "max": [{side}, {side}, {side}]}},
          "obstacles": [{}]}}"#,
        obstacles.join(",\n")
    )
}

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
