//! Invariance of the 3D joint cover under halving the resolution `h` (issue 3) on the bundled
//! scenes that achieve it, and a record of how far the others are.
//!
//! What is compared: the region labels (obstacle set and index), `G_A`, and the multiset of
//! portal label pairs between regions whose obstacle sets are *nested* (one contains the other).
//! Portals between regions with non-nested sets ("diagonal" portals, such as `{box, wall-y-min,
//! floor}` against `{box, wall-y-min, ceiling}`) are left out: the two regions meet only near
//! a point where four obstacles are equally near, and whether their cells share a face there or
//! are separated by the four-obstacle region is decided by the sampling at every resolution
//! (docs/jointcover.md, "Stability").
//!
//! The bundled `two-pillars-3d` is a room of height 4.37. In the earlier room of height 4 five
//! obstacles were nearly on one ball: about `(2, 6, 2)` `wall-x-min`, `wall-y-max`, the floor
//! and the ceiling at 2 and the tall pillar's edge at 2.0125, with medial features 0.014–0.028
//! long, far below any usable `h`, and three labels flipped with `h` (docs/jointcover.md,
//! "Stability").

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod cover_support;

use std::collections::BTreeSet;

use cover_support::signature;
use finer_jointcover::{DecomposeOptions, JointCover, bundled, decompose, default_resolution};

/// Labels, `G_A` and nested portal pairs.
type Stable = (
    BTreeSet<String>,
    Vec<Vec<finer_jointcover::scene::ObstacleId>>,
    Vec<(String, String)>,
);

fn set_of(label: &str) -> BTreeSet<&str> {
    label.split('#').next().unwrap_or("").split(',').collect()
}

fn nested(a: &str, b: &str) -> bool {
    let (x, y) = (set_of(a), set_of(b));
    x.is_subset(&y) || y.is_subset(&x)
}

fn stable(c: &JointCover) -> (Stable, usize) {
    let (labels, portals, graph) = signature(c);
    let total = portals.len();
    let kept: Vec<(String, String)> = portals.into_iter().filter(|(a, b)| nested(a, b)).collect();
    let diagonal = total - kept.len();
    ((labels, graph, kept), diagonal)
}

fn cover_at(name: &str, divide: f64) -> JointCover {
    cover_of(&bundled::load(name).unwrap().unwrap(), divide)
}

fn cover_of(scene: &finer_jointcover::scene::Scene, divide: f64) -> JointCover {
    cover_with(scene, default_resolution(scene) / divide)
}

fn cover_with(scene: &finer_jointcover::scene::Scene, h: f64) -> JointCover {
    decompose(
        scene,
        &DecomposeOptions {
            resolution: Some(h),
        },
    )
    .unwrap()
}

fn describe(a: &Stable, b: &Stable) -> String {
    let labels: Vec<_> = a.0.symmetric_difference(&b.0).collect();
    let pa: BTreeSet<_> = a.2.iter().collect();
    let pb: BTreeSet<_> = b.2.iter().collect();
    let portals: Vec<_> = pa.symmetric_difference(&pb).collect();
    format!(
        "labels only in one: {labels:?}; nested portal pairs only in one: {portals:?}; \
         nested portal counts {} vs {}; G_A equal: {}",
        a.2.len(),
        b.2.len(),
        a.1 == b.1
    )
}

/// The box in the room from the default `h`: halving it keeps the labels, `G_A` and the nested
/// portals. The default resolution resolves the `{floor, ceiling}` sheet 0.14 wide between the
/// box and `wall-x-max` (`FeatureSizes::min_sheet`); with the earlier default (`0.31`, from gaps
/// and feature sizes only) it was missed at `h` and found at `h / 2`, and this test failed.
#[test]
fn box_room_3d_is_invariant_from_the_default_h_to_h_over_2() {
    let scene = bundled::load("box-room-3d").unwrap().unwrap();
    let sheet = scene.feature_sizes().min_sheet.unwrap();
    assert!((sheet - 0.1404).abs() < 1e-3, "sheet {sheet}");
    assert!(default_resolution(&scene) <= sheet);
    let (a, da) = stable(&cover_at("box-room-3d", 1.0));
    let (b, db) = stable(&cover_at("box-room-3d", 2.0));
    assert!(a == b, "h against h/2: {}", describe(&a, &b));
    // The box's four sides, its top and the room: a real structure, not an empty one.
    assert!(a.0.len() >= 40, "{} regions", a.0.len());
    assert!(
        a.0.contains("6,7#1"),
        "both {{floor, ceiling}} sheets: {:?}",
        a.0
    );
    assert!(!a.1.is_empty());
    eprintln!("box-room-3d: diagonal portals {da} at h, {db} at h/2");
}

/// The box in the room from `h / 2` to `h / 4`. At `h / 4` the wall grids pass through the
/// points where the ball of radius 2 about `(2, 2, 2)` touches `wall-x-min`, `wall-y-min`, the
/// floor and the ceiling, and the tip of the `{wall-x-min, wall-y-min}` sheet there came out as
/// a separate one-cell region; it is absorbed as a sampling fragment (`regions.rs`,
/// `absorb_fragments`), without which this test fails.
#[test]
fn box_room_3d_is_invariant_from_h_over_2_to_h_over_4() {
    let (a, _) = stable(&cover_at("box-room-3d", 2.0));
    let (b, _) = stable(&cover_at("box-room-3d", 4.0));
    assert!(a == b, "h/2 against h/4: {}", describe(&a, &b));
}

/// The bundled two pillars with platforms (the paper's Figure 1, the tall pillar reaching the
/// ceiling): labels and `G_A` are invariant from the default `h` to `h / 2` and from `h / 2` to
/// `h / 4`. Without absorbing sampling fragments two one-cell regions differ at `h`; without
/// merging split pieces back, the `{pillar-short, platform-b}` ring is cut into three pieces at
/// `h / 4` and two above.
#[test]
fn two_pillars_3d_labels_and_g_a_survive_halving_h() {
    let scene = bundled::load("two-pillars-3d").unwrap().unwrap();
    let (tall, ceiling) = (
        scene.id_of("pillar-tall").unwrap(),
        scene.id_of("wall-z-max").unwrap(),
    );
    assert!(
        scene
            .touching()
            .contains(&[tall.min(ceiling), tall.max(ceiling)])
    );
    let (a, _) = stable(&cover_of(&scene, 1.0));
    let (b, _) = stable(&cover_of(&scene, 2.0));
    let (c, _) = stable(&cover_of(&scene, 4.0));
    assert!(
        a.0 == b.0 && a.1 == b.1,
        "h against h/2: {}",
        describe(&a, &b)
    );
    assert!(
        b.0 == c.0 && b.1 == c.1,
        "h/2 against h/4: {}",
        describe(&b, &c)
    );
    assert!(a.0.len() >= 100, "{} regions", a.0.len());
}

/// Three boxes, two of them 0.15 apart: labels and `G_A` are invariant from the default `h`.
#[test]
fn three_boxes_3d_labels_and_g_a_survive_halving_h() {
    let (a, _) = stable(&cover_at("three-boxes-3d", 1.0));
    let (b, _) = stable(&cover_at("three-boxes-3d", 2.0));
    assert!(
        a.0 == b.0 && a.1 == b.1,
        "h against h/2: {}",
        describe(&a, &b)
    );
}

/// The bundled scene `name` with its box obstacle `index` (0-based, in file order) moved by `d`.
fn moved(name: &str, index: usize, d: [f64; 3]) -> finer_jointcover::scene::Scene {
    let text = bundled::SCENES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
        .unwrap();
    let mut json: serde_json::Value = serde_json::from_str(text).unwrap();
    for corner in ["min", "max"] {
        for (k, dk) in d.iter().enumerate() {
            let x = &mut json["obstacles"][index]["box"][corner][k];
            *x = serde_json::json!(x.as_f64().unwrap() + dk);
        }
    }
    finer_jointcover::scene::Scene::from_json_str(&json.to_string(), None).unwrap()
}

/// A tenth of the smallest gap, counting the narrowest medial sheet as a gap: moving the box
/// 0.19 (a tenth of its 2.1 gap to `wall-y-min`) towards `wall-x-max` closes the 0.14 wide
/// `{floor, ceiling}` sheet beside it, which is a real change of the free space's structure.
fn small_step(scene: &finer_jointcover::scene::Scene) -> f64 {
    let fs = scene.feature_sizes();
    let gap = fs.min_gap.unwrap();
    0.09 * fs.min_sheet.map_or(gap, |w| w.min(gap))
}

/// Moving the box in the room by 0.09 of the smallest gap (sheets counted) along ±x and ±y
/// (it stands on the floor, so not along z) keeps labels, `G_A` and nested portals, at the
/// default resolution of the unmoved scene.
#[test]
fn box_room_3d_survives_small_moves_of_the_box() {
    let scene = bundled::load("box-room-3d").unwrap().unwrap();
    let step = small_step(&scene);
    let h = default_resolution(&scene);
    let at = |s: &finer_jointcover::scene::Scene| stable(&cover_with(s, h)).0;
    let base = at(&scene);
    for d in [
        [step, 0.0, 0.0],
        [-step, 0.0, 0.0],
        [0.0, step, 0.0],
        [0.0, -step, 0.0],
    ] {
        let b = at(&moved("box-room-3d", 0, d));
        assert!(base == b, "moved by {d:?}: {}", describe(&base, &b));
    }
}

/// Moving each of the three boxes by 0.09 of the smallest gap along +x and +y keeps labels and
/// `G_A` (nested portals around `{box-a, floor}` can change, as under halving `h`).
#[test]
fn three_boxes_3d_labels_and_g_a_survive_small_moves() {
    let scene = bundled::load("three-boxes-3d").unwrap().unwrap();
    let step = small_step(&scene);
    let h = default_resolution(&scene);
    let at = |s: &finer_jointcover::scene::Scene| stable(&cover_with(s, h)).0;
    let base = at(&scene);
    for index in 0..3 {
        for d in [[step, 0.0, 0.0], [0.0, step, 0.0]] {
            let b = at(&moved("three-boxes-3d", index, d));
            assert!(
                base.0 == b.0 && base.1 == b.1,
                "box {index} moved by {d:?}: {}",
                describe(&base, &b)
            );
        }
    }
}
