//! Forward kinematics of all key points (Panda, TALOS, a planar chain) and one collision query.
//! Run: `cargo bench -p finer-robot-topology --bench fk`.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a failure should panic

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use finer_robot_topology::{
    Environment, PlanarBase, QueryCount, Robot, TopologyOptions, planar_chain, urdf_from_file,
};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

/// Deterministic configurations inside the joint limits (a small LCG, fixed seed).
fn configs(r: &Robot, n: usize) -> Vec<Vec<f64>> {
    let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            r.joint_limits()
                .iter()
                .map(|&[lo, hi]| {
                    let (lo, hi) = (lo.max(-3.0), hi.min(3.0));
                    lo + next() * (hi - lo)
                })
                .collect()
        })
        .collect()
}

fn bench_positions(c: &mut Criterion, label: &str, r: &Robot) {
    let qs = configs(r, 1024);
    let mut out = vec![[0.0; 3]; r.key_points().len()];
    let mut g = c.benchmark_group("positions");
    g.throughput(Throughput::Elements(qs.len() as u64));
    g.bench_function(
        format!("{label} ({} key points, {} dof) x1024", out.len(), r.dof()),
        |b| {
            b.iter(|| {
                for q in &qs {
                    r.positions(black_box(q), &mut out).unwrap();
                }
                black_box(out[out.len() - 1])
            })
        },
    );
    g.finish();
}

fn fk(c: &mut Criterion) {
    let opts = TopologyOptions::default();
    let panda = urdf_from_file(&data("panda.urdf"), None, &opts).unwrap();
    bench_positions(c, "panda", &panda);
    let talos = urdf_from_file(&data("talos_reduced_box.urdf"), None, &opts).unwrap();
    bench_positions(c, "talos", &talos);
    let chain = planar_chain(PlanarBase::Free, &[1.0; 8], 0.05, None, &opts).unwrap();
    bench_positions(c, "planar chain 8 links", &chain);

    let qs = configs(&panda, 256);
    let mut env = Environment::new(3).unwrap();
    env.add_box(&[0.3, -0.2, 0.0], &[0.5, 0.2, 0.6]).unwrap();
    env.add_box(&[-0.6, -0.6, 0.9], &[0.6, 0.6, 1.0]).unwrap();
    let mut g = c.benchmark_group("collision");
    g.throughput(Throughput::Elements(qs.len() as u64));
    g.bench_function("panda in_collision, 2 boxes x256", |b| {
        b.iter(|| {
            let mut count = QueryCount::default();
            let mut hits = 0;
            for q in &qs {
                hits += usize::from(panda.in_collision(black_box(q), &env, &mut count).unwrap());
            }
            black_box((hits, count))
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .sample_size(20);
    targets = fk
}
criterion_main!(benches);
