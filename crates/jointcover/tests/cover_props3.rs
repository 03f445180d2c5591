//! Property tests of the 3D joint cover on small random scenes (up to four boxes in the cells
//! of a 2×2×2 grid, some touching each other, a wall or standing on the floor; walls split,
//! single or none), checked by the oracles of `cover_support`. Case counts follow
//! `PROPTEST_CASES` (small by default).

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod cover_support;

use cover_support::*;
use finer_jointcover::{CoverError, DecomposeOptions, decompose};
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
        let c = decompose(&scene, &options);
        // Two faces a hair apart (a step far below `h`) can need more refinement rounds than
        // there are: that is an error, never a cover that straddles a face.
        prop_assume!(!matches!(c, Err(CoverError::RefinementIncomplete { .. })));
        let c = c.unwrap();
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

/// The 4 × 4 × 3 room of the random scenes, walls split, with `boxes`.
fn room_of(boxes: Vec<([f64; 3], [f64; 3])>) -> Scene3 {
    Scene3 {
        size: [4.0, 4.0, 3.0],
        walls: "split",
        boxes,
    }
}

/// Decomposes `s` at `h` and checks the structure and geometry oracles on the cover.
fn checked_cover(s: &Scene3, h: f64) -> finer_jointcover::JointCover {
    let scene = s.scene();
    let c = decompose(
        &scene,
        &DecomposeOptions {
            resolution: Some(h),
        },
    )
    .unwrap();
    check_structure(&c, 1e-6);
    check_geometry3(s, &scene, &c);
    c
}

/// Two boxes resting against each other with crossing edges (a case the random scenes with
/// touching boxes found): the crossing is sampled, so refinement finishes with no tetrahedron
/// straddling a face.
#[test]
fn touching_boxes_with_crossing_edges_conform() {
    let s = room_of(vec![
        ([2.0, 0.0, 0.0], [4.0, 2.0, 0.9018579363953476]),
        ([0.0, 0.0, 0.0], [2.0, 1.6117953598972208, 1.5]),
    ]);
    for h in [0.45, 0.3] {
        let c = checked_cover(&s, h);
        assert!(
            c.stats.refinement_rounds < 24,
            "h = {h}: refinement needed the old round limit"
        );
    }
}

/// Two stacked boxes whose `y = 2` faces share an edge (the upper box's bottom edge lies along
/// the lower one's top edge, a case the random scenes with touching boxes found): at `h = 0.6`
/// a tetrahedron across the upper box's `x = 3.48` face asked for a point on the shared edge
/// outside its circumscribed ball, so inserting it left the tetrahedron in place and
/// refinement stopped with it straddling the face (region measures 1.6e-4 over the free
/// volume). Such a tetrahedron now gets the point where its centroid's segment to the probe
/// crosses the face.
#[test]
fn stacked_boxes_sharing_an_edge_conform() {
    let s = room_of(vec![
        ([2.2787, 2.0, 0.0], [4.0, 3.67, 1.5]),
        ([2.0, 2.0, 1.5], [3.48, 3.686, 3.0]),
    ]);
    for h in [0.6, 0.3] {
        checked_cover(&s, h);
    }
}

/// Two stacked boxes whose `y`-min faces are 1e-6 apart: at `h = 0.6` refinement is still
/// closing in on the step after its last round, which is an error naming the resolution, not
/// a cover; at the default resolution the scene decomposes and conforms.
#[test]
fn a_step_far_below_h_is_an_error_not_a_straddling_cover() {
    let s = room_of(vec![
        ([0.0, 2.404_854_747_440_141_7, 1.5], [2.0, 3.75, 3.0]),
        ([0.0, 2.404_855_747_440_141_7, 0.0], [1.75, 4.0, 1.5]),
    ]);
    let scene = s.scene();
    let coarse = decompose(
        &scene,
        &DecomposeOptions {
            resolution: Some(0.6),
        },
    );
    match coarse {
        Err(e @ CoverError::RefinementIncomplete { .. }) => {
            assert!(e.to_string().contains("resolution 0.6"), "{e}");
        }
        other => panic!(
            "expected RefinementIncomplete, got {:?}",
            other.map(|c| c.stats)
        ),
    }
    checked_cover(&s, finer_jointcover::default_resolution(&scene));
}

/// Two stacked boxes whose sides are 3.3e-4 apart (the random scenes' case): at `h = 0.6`
/// refinement needs 31 rounds, more than the earlier limit of 24, and then conforms.
#[test]
fn a_step_of_3e_4_conforms_after_31_rounds() {
    let s = room_of(vec![
        ([0.0, 2.404_527_281_086_384_2, 1.5], [2.0, 3.75, 3.0]),
        ([0.0, 2.404_855_747_440_141_7, 0.0], [1.75, 4.0, 1.5]),
    ]);
    assert_eq!(checked_cover(&s, 0.6).stats.refinement_rounds, 31);
}

/// Two floor-to-ceiling boxes sharing a vertical edge: the `{A, B}` wedges on either side of
/// the edge meet only on it (a contact of A and B), so they are two regions at `h`, `h / 2`
/// and `h / 4`, not a sampling fragment absorbed into a neighbour.
#[test]
fn wedges_on_either_side_of_a_shared_edge_stay_two_regions() {
    let s = room_of(vec![
        ([1.0, 0.8, 0.0], [2.0, 2.0, 3.0]),
        ([2.0, 2.0, 0.0], [3.3, 3.1, 3.0]),
    ]);
    let scene = s.scene();
    let h = finer_jointcover::default_resolution(&scene);
    for divide in [1.0, 2.0, 4.0] {
        let c = checked_cover(&s, h / divide);
        let pair: Vec<_> = c
            .regions
            .iter()
            .filter(|r| r.obstacles().iter().map(|o| o.0).collect::<Vec<_>>() == [1, 2])
            .collect();
        assert_eq!(pair.len(), 2, "h / {divide}: {{A, B}} regions");
        assert!(pair.iter().all(|r| r.absorbed == 0));
    }
}
