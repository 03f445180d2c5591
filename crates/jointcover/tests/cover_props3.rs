//! Property tests of the 3D joint cover on small random scenes (up to four boxes in the cells
//! of a 2×2×2 grid, some touching each other, a wall or standing on the floor; walls split,
//! single or none), checked by the oracles of `cover_support`. Case counts follow
//! `PROPTEST_CASES` (small by default).

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod cover_support;

use cover_support::*;
use finer_jointcover::{DecomposeOptions, decompose};
use proptest::prelude::*;

struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    fn point(&mut self, size: &[f64; 3]) -> [f64; 3] {
        [
            self.next() * size[0],
            self.next() * size[1],
            self.next() * size[2],
        ]
    }
}

proptest! {
    #![proptest_config(config(6))]

    /// Measures sum (relative 1e-6), no free tetrahedron's probes lie inside a box, regions are
    /// contractible (Euler characteristic counted independently), face-connected and uniquely
    /// labelled, portals, `S_W` and `G_A` are right, walks are consistent, and the report is
    /// deterministic.
    #[test]
    fn random_3d_covers_satisfy_the_invariants(
        s in scene3(),
        h in prop_oneof![Just(0.6), Just(0.45)],
        seed in any::<u64>(),
    ) {
        let scene = s.scene();
        let options = DecomposeOptions { resolution: Some(h) };
        let c = decompose(&scene, &options).unwrap();
        check_structure(&c, 1e-6);
        check_geometry3(&s, &scene, &c);
        let mut rng = Lcg(seed);
        let mut hint = 0;
        let mut steps = Vec::new();
        for _ in 0..8 {
            let p = rng.point(&s.size);
            let q = rng.point(&s.size);
            let at = c.locate(&p, hint).unwrap();
            prop_assert!(cell_contains(&c, at.cell, &p));
            steps.clear();
            let end = c.trace_into(&p, &q, at.cell, &mut steps).unwrap();
            check_walk(&c, &p, &q, &steps, end.cell);
            hint = end.cell;
        }
        let again = decompose(&scene, &options).unwrap();
        prop_assert_eq!(report_without_time(&c), report_without_time(&again));
    }
}

/// Two boxes resting against each other with crossing edges (a case the random scenes with
/// touching boxes found): the crossing is sampled, so refinement finishes with no tetrahedron
/// straddling a face.
#[test]
fn touching_boxes_with_crossing_edges_conform() {
    let s = Scene3 {
        size: [4.0, 4.0, 3.0],
        walls: "split",
        boxes: vec![
            ([2.0, 0.0, 0.0], [4.0, 2.0, 0.9018579363953476]),
            ([0.0, 0.0, 0.0], [2.0, 1.6117953598972208, 1.5]),
        ],
    };
    let scene = s.scene();
    for h in [0.45, 0.3] {
        let c = decompose(
            &scene,
            &DecomposeOptions {
                resolution: Some(h),
            },
        )
        .unwrap();
        assert!(
            c.stats.refinement_rounds < 24,
            "h = {h}: refinement hit its round limit"
        );
        check_structure(&c, 1e-6);
        check_geometry3(&s, &scene, &c);
    }
}
