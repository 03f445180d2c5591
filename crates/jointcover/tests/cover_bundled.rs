//! The joint cover of the bundled scenes: every scene decomposes with measures summing to the
//! free measure and the structural invariants; the 2D scenes pass the exact geometric checks
//! and keep their labels and portal label pairs at h/2 and h/4; the region walks left, right
//! and over the box in the room differ; `locate` finds every query's start and goal; a segment
//! through an obstacle reports it; the paper's labels on the box in the room.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod cover_support;

use std::collections::BTreeMap;

use cover_support::*;
use finer_jointcover::scene::{ObstacleId, Scene};
use finer_jointcover::{
    Crossing, DecomposeOptions, JointCover, RegionId, WalkStep, bundled, decompose,
    default_resolution,
};
use num_bigint::BigInt;

fn load(name: &str) -> Scene {
    bundled::load(name).unwrap().unwrap()
}

fn cover(scene: &Scene, h: Option<f64>) -> JointCover {
    decompose(scene, &DecomposeOptions { resolution: h }).unwrap()
}

/// A polyline's walk in `S_W`: the region it starts in and its portal crossings, freely
/// reduced (crossing a portal and straight back cancels). Panics if the polyline enters an
/// obstacle.
fn reduced_walk(c: &JointCover, polyline: &[&[f64]]) -> (RegionId, Vec<Crossing>) {
    let mut steps = Vec::new();
    let mut hint = 0;
    for w in polyline.windows(2) {
        let mut segment = Vec::new();
        let end = c.trace_into(w[0], w[1], hint, &mut segment).unwrap();
        check_walk(c, w[0], w[1], &segment, end.cell);
        steps.extend(segment);
        hint = end.cell;
    }
    let WalkStep::Region(start) = steps[0] else {
        panic!("polyline starts outside free space: {:?}", steps[0]);
    };
    let mut word: Vec<Crossing> = Vec::new();
    for s in &steps {
        match *s {
            WalkStep::Portal(x) => {
                if word.last() == Some(&x.inverse()) {
                    word.pop();
                } else {
                    word.push(x);
                }
            }
            WalkStep::Obstacle(o) => panic!("polyline enters obstacle {o}"),
            WalkStep::Region(_) => {}
        }
    }
    (start, word)
}

#[test]
fn every_bundled_scene_decomposes_with_its_invariants() {
    for (name, _) in bundled::SCENES {
        let scene = load(name);
        let c = cover(&scene, None);
        assert!(!c.regions.is_empty(), "{name}");
        let rel = if scene.dim() == 2 { 1e-9 } else { 1e-6 };
        let sum: f64 = c.regions.iter().map(|r| r.measure).sum();
        assert!(
            (sum - c.free_measure).abs() <= rel * c.free_measure,
            "{name}: regions sum to {sum}, free measure {}",
            c.free_measure
        );
        // The full structural check on all but the largest 3D cover (which has ~300k cells).
        if c.mesh.cells.len() < 100_000 {
            check_structure(&c, rel);
        }
        if scene.dim() == 2 {
            check_geometry2(&scene2_of(&scene), &scene, &c);
        }
    }
}

#[test]
fn bundled_2d_labels_and_portals_survive_halving_h_twice() {
    for (name, _) in bundled::SCENES {
        let scene = load(name);
        if scene.dim() != 2 {
            continue;
        }
        let h = default_resolution(&scene);
        let base = signature(&cover(&scene, Some(h)));
        for f in [2.0, 4.0] {
            let finer = signature(&cover(&scene, Some(h / f)));
            assert!(
                base == finer,
                "{name} at h/{f}: {}",
                signature_diff(&base, &finer)
            );
        }
    }
}

#[test]
fn box_room_3d_walks_left_right_and_over_differ() {
    let c = cover(&load("box-room-3d"), None);
    // The box is [4.3, 5.9] x [2.1, 3.8] x [0, 1.6]; start and goal are the query's.
    let (s, g): (&[f64], &[f64]) = (&[1.2, 3.1, 0.9], &[8.7, 2.9, 1.1]);
    let left = reduced_walk(&c, &[s, &[4.0, 1.0, 1.0], &[6.2, 1.0, 1.0], g]);
    let right = reduced_walk(&c, &[s, &[4.0, 5.0, 1.0], &[6.2, 5.0, 1.0], g]);
    let over = reduced_walk(&c, &[s, &[4.0, 3.0, 2.6], &[6.2, 3.0, 2.6], g]);
    assert_eq!(left.0, right.0);
    assert_eq!(left.0, over.0);
    assert!(!left.1.is_empty() && !right.1.is_empty() && !over.1.is_empty());
    assert_ne!(left, right, "left and right of the box");
    assert_ne!(left, over, "left of and over the box");
    assert_ne!(right, over, "right of and over the box");
}

#[test]
fn box_room_2d_walks_below_and_above_differ_and_homotopic_walks_agree() {
    let c = cover(&load("box-room-2d"), None);
    // The box is [4.3, 5.9] x [2.1, 3.8].
    let (s, g): (&[f64], &[f64]) = (&[1.2, 3.1], &[8.7, 2.9]);
    let below = reduced_walk(&c, &[s, &[4.0, 1.0], &[6.2, 1.0], g]);
    let above = reduced_walk(&c, &[s, &[4.0, 5.0], &[6.2, 5.0], g]);
    assert!(!below.1.is_empty() && !above.1.is_empty());
    assert_ne!(below, above);
    // In 2D walks are homotopy classes (Lemma `lemma:point_finer`): another path below the box,
    // through other regions and with a detour that comes back, has the same reduced walk.
    let below2 = reduced_walk(
        &c,
        &[
            s,
            &[2.0, 0.4],
            &[5.0, 1.5],
            &[5.0, 0.3],
            &[7.0, 0.6],
            &[9.5, 1.5],
            g,
        ],
    );
    assert_eq!(below, below2);
    let above2 = reduced_walk(&c, &[s, &[3.0, 5.6], &[9.0, 5.2], g]);
    assert_eq!(above, above2);
}

#[test]
fn locate_finds_the_region_of_every_query_end() {
    for (name, _) in bundled::SCENES {
        let scene = load(name);
        let c = cover(&scene, None);
        let mut hint = 0;
        for q in &scene.queries {
            for p in [&q.start, &q.goal] {
                let at = c.locate(p, hint).unwrap();
                assert!(
                    cell_contains(&c, at.cell, p),
                    "{name} {}: wrong cell",
                    q.name
                );
                let r = at.region.unwrap_or_else(|| {
                    panic!("{name} {}: {p:?} is not in free space ({at:?})", q.name)
                });
                assert_eq!(Some(r), c.cell_region(at.cell));
                assert!(at.obstacle.is_none());
                // From any hint.
                assert_eq!(c.locate(p, 0).unwrap().region, Some(r));
                assert_eq!(c.locate(p, u32::MAX).unwrap().region, Some(r));
                hint = at.cell;
            }
        }
    }
}

#[test]
fn tracing_through_an_obstacle_reports_it() {
    for (name, p, q) in [
        ("box-room-2d", vec![1.2, 3.0], vec![8.7, 3.0]),
        ("box-room-3d", vec![1.2, 3.0, 0.8], vec![8.7, 3.0, 0.8]),
    ] {
        let scene = load(name);
        let c = cover(&scene, None);
        let walk = c.trace(&p, &q, 0).unwrap();
        let box_id = scene.id_of("box").unwrap();
        let i = walk
            .iter()
            .position(|s| *s == WalkStep::Obstacle(box_id))
            .unwrap_or_else(|| panic!("{name}: {walk:?} misses the box"));
        // It enters from free space and comes out into free space.
        assert!(matches!(walk[0], WalkStep::Region(_)));
        assert!(i > 0 && i + 1 < walk.len());
        assert!(matches!(walk.last(), Some(WalkStep::Region(_))));
        // Segments of the wrong dimension or outside the box are errors, not panics.
        assert!(c.trace(&p[..1], &q, 0).is_err());
        let mut far = q.clone();
        far[0] = 1e9;
        assert!(c.trace(&p, &far, 0).is_err());
        let mut nan = q.clone();
        nan[1] = f64::NAN;
        assert!(c.locate(&nan, 0).is_err());
    }
}

/// The paper's numbering on the box in a room (walls split, so N = 5 obstacles: the box is 1,
/// then wall-x-min 2, wall-x-max 3, wall-y-min 4, wall-y-max 5): a pair `{j, i}`, `j < i`, is
/// `N*i + j`; a triple `i1 > i2 > i3` is `2^i1 * 3^i2 * 5^i3`. Worked out by hand from the
/// definition in the paper's Section 3.
#[test]
fn paper_labels_on_the_box_room() {
    let scene = load("box-room-2d");
    let ids: Vec<u32> = [
        "box",
        "wall-x-min",
        "wall-x-max",
        "wall-y-min",
        "wall-y-max",
    ]
    .iter()
    .map(|n| scene.id_of(n).unwrap().0)
    .collect();
    assert_eq!(ids, vec![1, 2, 3, 4, 5]);
    let c = cover(&scene, None);
    let expected: BTreeMap<Vec<u32>, u64> = [
        (vec![1, 2], 5 * 2 + 1),      // box, left wall: 11
        (vec![1, 3], 5 * 3 + 1),      // box, right wall: 16
        (vec![1, 4], 5 * 4 + 1),      // box, floor of the picture: 21
        (vec![1, 5], 5 * 5 + 1),      // box, top: 26
        (vec![2, 4], 5 * 4 + 2),      // lower left corner: 22
        (vec![2, 5], 5 * 5 + 2),      // upper left corner: 27
        (vec![3, 4], 5 * 4 + 3),      // lower right corner: 23
        (vec![3, 5], 5 * 5 + 3),      // upper right corner: 28
        (vec![1, 2, 4], 16 * 9 * 5),  // 2^4 3^2 5^1 = 720
        (vec![1, 2, 5], 32 * 9 * 5),  // 2^5 3^2 5^1 = 1440
        (vec![1, 3, 4], 16 * 27 * 5), // 2^4 3^3 5^1 = 2160
        (vec![1, 3, 5], 32 * 27 * 5), // 2^5 3^3 5^1 = 4320
    ]
    .into_iter()
    .collect();
    let got: BTreeMap<Vec<u32>, BigInt> = c
        .regions
        .iter()
        .map(|r| {
            assert_eq!(
                r.label.index, 0,
                "{} is not the only region of its set",
                r.label
            );
            assert_eq!(r.hole, None);
            (
                r.label.obstacles.iter().map(|o: &ObstacleId| o.0).collect(),
                r.paper_label(scene.obstacle_count()),
            )
        })
        .collect();
    let want: BTreeMap<Vec<u32>, BigInt> = expected
        .into_iter()
        .map(|(k, v)| (k, BigInt::from(v)))
        .collect();
    assert_eq!(got, want);
}
