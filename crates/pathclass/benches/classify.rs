//! Classifying many point paths on a large 2D scene (issue 5's speed target: 10,000 paths of
//! 100 waypoints on a scene of 1,000 obstacles in under a second, after decomposition).
//!
//! The scene is a 40 × 25 grid of 0.7 × 0.7 boxes in a 40 × 25 room (walls split), so the
//! corridors between boxes, 0.3 wide, run along the integer lines. Each path is a seeded random
//! walk over the corridor crossings, 99 unit steps, with waypoints jittered by up to 0.05 across
//! their corridor (so no waypoint sits on a symmetry line of the triangulation).
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use finer_jointcover::scene::Scene;
use finer_jointcover::{DecomposeOptions, decompose};
use finer_pathclass::Classifier;
use finer_robot_topology::point_robot;

const NX: usize = 40;
const NY: usize = 25;

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn scene_json() -> String {
    let mut obstacles = Vec::with_capacity(NX * NY);
    for i in 0..NX {
        for j in 0..NY {
            obstacles.push(format!(
                "{{\"name\": \"b{i}-{j}\", \"box\": {{\"min\": [{}, {}], \"max\": [{}, {}]}}}}",
                i as f64 + 0.15,
                j as f64 + 0.15,
                i as f64 + 0.85,
                j as f64 + 0.85
            ));
        }
    }
    format!(
        "{{\"format\": \"finer-scene/1\", \"dim\": 2, \"bounds\": {{\"min\": [0, 0], \"max\": [{NX}, {NY}]}}, \"obstacles\": [{}]}}",
        obstacles.join(", ")
    )
}

/// `n` random walks of `len` waypoints over the corridor crossings `(k, l)`, `1 ≤ k < NX`,
/// `1 ≤ l < NY`, all from the same start.
fn paths(n: usize, len: usize, seed: u64) -> Vec<Vec<Vec<f64>>> {
    let mut rng = Rng(seed);
    let jitter = |rng: &mut Rng| (rng.unit() - 0.5) * 0.1;
    (0..n)
        .map(|_| {
            let (mut k, mut l) = (NX as i64 / 2, NY as i64 / 2);
            let mut out = vec![vec![k as f64, l as f64]];
            while out.len() < len {
                let (dk, dl) = [(1, 0), (-1, 0), (0, 1), (0, -1)][(rng.next() % 4) as usize];
                let (nk, nl) = (k + dk, l + dl);
                if nk < 1 || nl < 1 || nk >= NX as i64 || nl >= NY as i64 {
                    continue;
                }
                (k, l) = (nk, nl);
                // Jitter across the corridor the step runs along, never along it, so the
                // segment stays inside the corridor.
                let p = if dk != 0 {
                    vec![
                        k as f64 + jitter(&mut rng) * 0.5,
                        l as f64 + jitter(&mut rng),
                    ]
                } else {
                    vec![
                        k as f64 + jitter(&mut rng),
                        l as f64 + jitter(&mut rng) * 0.5,
                    ]
                };
                out.push(p);
            }
            out
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let scene = Scene::from_json_str(&scene_json(), None).unwrap();
    let cover = decompose(&scene, &DecomposeOptions::default()).unwrap();
    let robot = point_robot(2).unwrap();
    let classifier = Classifier::new(&cover, &robot);
    let paths = paths(10_000, 100, 7);
    // Every path must classify (no collisions): otherwise the benchmark measures errors.
    assert!(classifier.classify_all(&paths).iter().all(Result::is_ok));
    let mut g = c.benchmark_group("classify");
    g.sample_size(10);
    g.bench_function("10,000 paths x 100 waypoints, 1,000 obstacles (2D)", |b| {
        b.iter(|| classifier.classify_all(&paths).len())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
