//! Property tests of the 2D joint cover on random scenes (boxes and star-shaped, mostly concave
//! polygons in a grid of cells, some touching each other or a wall; walls split, single or
//! none), checked by the independent oracles of `cover_support`. Case counts follow
//! `PROPTEST_CASES` (small by default, so `cargo test` stays fast).

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod cover_support;

use cover_support::*;
use finer_jointcover::scene::Scene;
use finer_jointcover::{DecomposeOptions, JointCover, WalkStep, decompose};
use proptest::prelude::*;

fn cover(scene: &Scene, h: Option<f64>) -> JointCover {
    decompose(scene, &DecomposeOptions { resolution: h }).unwrap()
}

/// Small deterministic generator for query points.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    fn point(&mut self, size: &[f64; 2]) -> [f64; 2] {
        [self.next() * size[0], self.next() * size[1]]
    }
}

/// The resolution used by the stability properties: a third of the smallest gap or feature,
/// so that gaps are at least three samples wide before halving and six after.
fn fine_resolution(scene: &Scene) -> f64 {
    let fs = scene.feature_sizes();
    let size = fs.min_gap.unwrap_or(fs.diameter).min(fs.min_feature);
    size / 3.0
}

proptest! {
    #![proptest_config(config(12))]

    /// Measures sum, no free cell meets an obstacle (exactly), regions are contractible,
    /// face-connected and labelled uniquely, portals and `G_A` are right, walks are consistent,
    /// and the report is deterministic.
    #[test]
    fn random_2d_covers_satisfy_the_invariants(
        s in scene2(),
        h in prop_oneof![Just(None), Just(Some(0.5)), Just(Some(0.23))],
        seed in any::<u64>(),
    ) {
        let scene = s.scene();
        let c = cover(&scene, h);
        check_structure(&c, 1e-9);
        check_geometry2(&s, &scene, &c);

        // locate and trace.
        let mut rng = Lcg(seed);
        let mut hint = 0;
        let mut steps = Vec::new();
        for _ in 0..12 {
            let p = rng.point(&s.size);
            let q = rng.point(&s.size);
            let at = c.locate(&p, hint).unwrap();
            prop_assert!(cell_contains(&c, at.cell, &p));
            prop_assert_eq!(at.region, c.cell_region(at.cell));
            steps.clear();
            let end = c.trace_into(&p, &q, at.cell, &mut steps).unwrap();
            check_walk(&c, &p, &q, &steps, end.cell);
            prop_assert!(end.steps >= 1);
            hint = end.cell;
        }
        // A segment from an obstacle's interior reports the obstacle first.
        let inside = c
            .mesh
            .kind
            .iter()
            .position(|k| matches!(k, finer_jointcover::mesh::CellKind::Obstacle(_)));
        if let Some(cell) = inside {
            let g = c.mesh.centroid(cell as u32);
            let walk = c.trace(&[g[0], g[1]], &[s.size[0] / 2.0, s.size[1] / 2.0], 0).unwrap();
            let finer_jointcover::mesh::CellKind::Obstacle(o) = c.mesh.kind[cell] else {
                unreachable!()
            };
            prop_assert_eq!(walk[0], WalkStep::Obstacle(o));
        }

        // Determinism.
        let again = cover(&scene, h);
        prop_assert_eq!(report_without_time(&c), report_without_time(&again));
    }

    /// Halving `h` leaves labels, portal label pairs and `G_A` unchanged, on scenes sampled at
    /// a third of their smallest gap and feature (so every gap is at least three samples wide).
    #[test]
    fn random_2d_labels_survive_halving_h(s in brick_scene2()) {
        let scene = s.scene();
        let h = fine_resolution(&scene);
        let a = signature(&cover(&scene, Some(h)));
        let b = signature(&cover(&scene, Some(h / 2.0)));
        prop_assert!(a == b, "h = {h}: {}\n{}", signature_diff(&a, &b), s.json());
    }

    /// Moving an obstacle that touches nothing by less than a tenth of the smallest gap leaves
    /// labels, portal label pairs and `G_A` unchanged (same resolution for both).
    #[test]
    fn random_2d_labels_survive_small_moves(
        s in brick_scene2(),
        pick in any::<prop::sample::Index>(),
        angle in 0.0..std::f64::consts::TAU,
        fraction in 0.01..0.1f64,
    ) {
        let scene = s.scene();
        let free: Vec<usize> = (0..s.obstacles.len())
            .filter(|&i| {
                let id = finer_jointcover::scene::ObstacleId(i as u32 + 1);
                !scene.touching().iter().any(|pair| pair.contains(&id))
            })
            .collect();
        prop_assume!(!free.is_empty());
        let i = free[pick.index(free.len())];
        let fs = scene.feature_sizes();
        let gap = fs.min_gap.unwrap_or(fs.diameter);
        let d = [fraction * gap * angle.cos(), fraction * gap * angle.sin()];
        // The moved obstacle must stay inside the box (which, with walls "none", is no
        // obstacle and so not part of the smallest gap).
        let margin = s.polygons()[i]
            .iter()
            .flat_map(|v| [v[0], v[1], s.size[0] - v[0], s.size[1] - v[1]])
            .fold(f64::INFINITY, f64::min);
        prop_assume!(margin > fraction * gap);
        let moved = s.moved(i, d);
        let moved_scene = moved.scene();
        let h = fine_resolution(&scene);
        let a = signature(&cover(&scene, Some(h)));
        let b = signature(&cover(&moved_scene, Some(h)));
        prop_assert!(
            a == b,
            "moving obstacle {} by {d:?} (gap {gap}, h = {h}): {}\n{}",
            i + 1,
            signature_diff(&a, &b),
            s.json()
        );
    }
}

/// Regions sharing an adjacency set keep their indices when `h` changes: a scene found by the
/// random search (walls "single") whose corner regions, all `{walls}`, swapped indices at h/2
/// while regions were ordered by centroid x first (two corners on one side of the room have
/// almost the same x).
#[test]
fn regions_with_one_set_keep_their_indices_when_h_halves() {
    let s = Scene2 {
        size: [4.0, 6.0],
        walls: "single",
        obstacles: vec![
            Shape2::Box {
                min: [0.26444715803371666, 0.2269164674497892],
                max: [2.0, 1.5068986533819981],
            },
            Shape2::Box {
                min: [2.571804211592581, 2.5345747502875606],
                max: [3.5566986338794, 4.0],
            },
            Shape2::Box {
                min: [0.0, 4.2067171928107765],
                max: [2.0, 5.458911385370619],
            },
        ],
    };
    let scene = s.scene();
    let h = fine_resolution(&scene);
    let reference = signature(&cover(&scene, Some(h)));
    assert!(
        reference.0.contains("4#1"),
        "two corner regions: {:?}",
        reference.0
    );
    for f in [2.0, 4.0] {
        let other = signature(&cover(&scene, Some(h / f)));
        assert!(
            reference == other,
            "h/{f}: {}",
            signature_diff(&reference, &other)
        );
    }
}

/// A box floating in a room with walls "single": the region `{box, walls}` around it is a ring,
/// split into two halves that meet in two separate places, so two portals (they were one while
/// 2D portal faces were joined through the padding entry of their vertex lists).
#[test]
fn the_halves_of_a_split_ring_share_two_portals() {
    let s = Scene2 {
        size: [4.0, 4.0],
        walls: "single",
        obstacles: vec![Shape2::Box {
            min: [0.5, 0.5],
            max: [1.5, 1.2],
        }],
    };
    let scene = s.scene();
    let c = cover(&scene, None);
    check_structure(&c, 1e-9);
    check_geometry2(&s, &scene, &c);
    let halves: Vec<_> = c
        .regions
        .iter()
        .filter(|r| r.label.obstacles.len() == 2)
        .collect();
    assert_eq!(halves.len(), 2);
    assert!(halves.iter().all(|r| r.split && r.contractible));
    assert_eq!(c.portals_between(halves[0].id, halves[1].id).count(), 2);
}
