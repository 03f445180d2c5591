//! Property tests: fixed-distance bonds keep their length under random configurations; the chain
//! decomposition covers every bond exactly once; the Jacobian matches finite differences.
//! Cases default to 48 per property; set `PROPTEST_CASES` for heavier runs.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a failure should panic

use std::path::PathBuf;
use std::sync::OnceLock;

use finer_robot_topology::{
    Bond, BondKind, PlanarBase, Robot, TopologyOptions, decompose_chains, planar_chain,
    urdf_from_file,
};
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(48)
}

fn robots() -> &'static Vec<Robot> {
    static ROBOTS: OnceLock<Vec<Robot>> = OnceLock::new();
    ROBOTS.get_or_init(|| {
        let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data");
        let mut v: Vec<Robot> = [
            "panda.urdf",
            "ur5.urdf",
            "simple_humanoid.urdf",
            "solo12.urdf",
            "talos_reduced_box.urdf",
            "double_pendulum.urdf",
        ]
        .iter()
        .map(|f| urdf_from_file(&dir.join(f), None, &TopologyOptions::default()).unwrap())
        .collect();
        v.push(
            planar_chain(
                PlanarBase::Free,
                &[1.0, 0.7, 1.3, 0.4],
                0.05,
                None,
                &TopologyOptions::default(),
            )
            .unwrap(),
        );
        v.push(
            planar_chain(
                PlanarBase::Fixed([1.0, -2.0, 0.5]),
                &[0.6, 0.6],
                0.1,
                Some(&[[-1.0, 1.0], [-2.0, 2.0]]),
                &TopologyOptions::default(),
            )
            .unwrap(),
        );
        v
    })
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// A configuration from unit-interval samples: inside finite limits, in [-pi, pi] (or a few
/// metres for an unlimited base) otherwise.
fn config(r: &Robot, u: &[f64]) -> Vec<f64> {
    r.joint_limits()
        .iter()
        .zip(u.iter().cycle())
        .map(|(&[lo, hi], &t)| {
            let (lo, hi) = (lo.max(-std::f64::consts::PI), hi.min(std::f64::consts::PI));
            lo + t * (hi - lo)
        })
        .collect()
}

fn check_cover(n: usize, bonds: &[Bond], chains: &[finer_robot_topology::Chain]) {
    let mut seen = vec![0usize; bonds.len()];
    for c in chains {
        let k = c.key_points.len();
        let expected = if c.closed { k } else { k - 1 };
        assert_eq!(c.bonds.len(), expected);
        for (i, &b) in c.bonds.iter().enumerate() {
            seen[b] += 1;
            let (p, q) = (c.key_points[i], c.key_points[(i + 1) % k]);
            let bond = &bonds[b];
            assert!(
                (bond.a == p && bond.b == q) || (bond.a == q && bond.b == p),
                "chain bond {b} does not join consecutive points {p}, {q}"
            );
        }
        assert!(c.key_points.iter().all(|&v| v < n));
    }
    assert!(seen.iter().all(|&s| s == 1), "bond coverage {seen:?}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn fixed_distance_bonds_keep_their_length(
        u in proptest::collection::vec(0.0f64..1.0, 32),
    ) {
        for r in robots() {
            let q = config(r, &u);
            let p = r.positions_vec(&q).unwrap();
            for b in r.bonds() {
                if b.kind == BondKind::Rigid {
                    let d = dist(p[b.a], p[b.b]);
                    prop_assert!(
                        (d - b.length).abs() < 1e-9,
                        "bond {}-{}: {} vs {}",
                        r.key_points()[b.a].name, r.key_points()[b.b].name, d, b.length
                    );
                    prop_assert!(b.length <= TopologyOptions::default().spacing + 1e-9);
                }
            }
            if r.dim() == 2 {
                prop_assert!(p.iter().all(|x| x[2] == 0.0));
            }
        }
    }

    #[test]
    fn jacobian_matches_finite_differences(
        u in proptest::collection::vec(0.05f64..0.95, 32),
        pick in 0usize..1000,
    ) {
        for r in robots() {
            let q = config(r, &u);
            let k = pick % r.key_points().len();
            let mut jac = vec![[0.0; 3]; r.dof()];
            r.jacobian(&q, k, &mut jac).unwrap();
            let h = 1e-6;
            for j in 0..r.dof() {
                let mut qp = q.clone();
                let mut qm = q.clone();
                qp[j] += h;
                qm[j] -= h;
                let (pp, pm) = (r.positions_vec(&qp).unwrap(), r.positions_vec(&qm).unwrap());
                for d in 0..3 {
                    let fd = (pp[k][d] - pm[k][d]) / (2.0 * h);
                    prop_assert!((fd - jac[j][d]).abs() < 1e-6, "dof {j} axis {d}: {fd} vs {}", jac[j][d]);
                }
            }
        }
    }

    #[test]
    fn chains_cover_every_bond_once_on_random_graphs(
        n in 2usize..25,
        parents in proptest::collection::vec(0usize..1000, 24),
        extra in proptest::collection::vec((0usize..1000, 0usize..1000), 0..5),
        root_pick in 0usize..1000,
    ) {
        // A random tree plus a few extra edges (grasps making cycles).
        let mut bonds = Vec::new();
        let bond = |a, b, kind| Bond { a, b, kind, length: 1.0, radius: 0.0 };
        for v in 1..n {
            bonds.push(bond(parents[v - 1] % v, v, BondKind::Rigid));
        }
        for (a, b) in extra {
            let (a, b) = (a % n, b % n);
            if a != b && !bonds.iter().any(|x: &Bond| (x.a == a && x.b == b) || (x.a == b && x.b == a)) {
                bonds.push(bond(a, b, BondKind::Grasp));
            }
        }
        let chains = decompose_chains(n, &bonds, root_pick % n);
        check_cover(n, &bonds, &chains);
        // Interior points of every chain have degree 2 and are not the root.
        let mut deg = vec![0; n];
        for b in &bonds { deg[b.a] += 1; deg[b.b] += 1; }
        for c in &chains {
            let k = c.key_points.len();
            let interior = if c.closed { &c.key_points[1..] } else { &c.key_points[1..k - 1] };
            for &v in interior {
                prop_assert_eq!(deg[v], 2);
                prop_assert!(v != root_pick % n);
            }
        }
    }
}

#[test]
fn chains_cover_every_bond_once_on_the_real_robots() {
    for r in robots() {
        check_cover(r.key_points().len(), r.bonds(), r.chains());
    }
}

#[test]
fn grasp_makes_a_rigid_closed_chain() {
    let talos = &robots()[4];
    let l = talos.key_point("gripper_left_base_link_joint").unwrap();
    let rt = talos.key_point("gripper_right_base_link_joint").unwrap();
    let q = talos.reference_configuration().to_vec();
    let g = talos.with_grasp(l, rt, &q).unwrap();
    check_cover(g.key_points().len(), g.bonds(), g.chains());
    let closed: Vec<_> = g.chains().iter().filter(|c| c.closed).collect();
    assert_eq!(closed.len(), 1);
    let c = closed[0];
    assert!(c.rigid);
    assert!(c.key_points.contains(&l) && c.key_points.contains(&rt));
    // The loop runs through the torso junction: left arm, grasp, right arm.
    assert_eq!(
        g.key_points()[c.key_points[0]].name,
        "torso_1_joint",
        "{:?}",
        c.key_points
    );
    // One chain fewer than before: both arm chains merged into one loop.
    assert_eq!(g.chains().len(), talos.chains().len() - 1);
    let grasp = g.bonds().last().unwrap();
    assert_eq!(grasp.kind, BondKind::Grasp);
    assert!(talos.with_grasp(l, l, &q).is_err());
}
