//! Property tests: overlap decisions on random boxes and sheared boxes agree with an interval
//! oracle; random non-overlapping layouts always load, and adding an overlapping box always
//! fails naming it. Case counts follow `PROPTEST_CASES` (default 256).

// Tests may unwrap (clippy.toml allows it inside #[test] functions, not in their helpers).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use finer_jointcover::scene::{ObstacleId, Scene, SceneError};
use proptest::prelude::*;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Rel {
    Apart,
    Touch,
    Overlap,
}

/// The relation of two integer boxes from their intervals.
fn oracle<const D: usize>(a: &([i32; D], [i32; D]), b: &([i32; D], [i32; D])) -> Rel {
    let mut touch = false;
    for k in 0..D {
        let lo = a.0[k].max(b.0[k]);
        let hi = a.1[k].min(b.1[k]);
        if lo > hi {
            return Rel::Apart;
        }
        if lo == hi {
            touch = true;
        }
    }
    if touch { Rel::Touch } else { Rel::Overlap }
}

fn rel(r: Result<Scene, SceneError>) -> Rel {
    match r {
        Ok(s) if s.touching().contains(&[ObstacleId(1), ObstacleId(2)]) => Rel::Touch,
        Ok(_) => Rel::Apart,
        Err(SceneError::Overlap { .. }) => Rel::Overlap,
        Err(e) => panic!("{e}"),
    }
}

fn box2() -> impl Strategy<Value = ([i32; 2], [i32; 2])> {
    (0..8i32, 0..8i32, 1..5i32, 1..5i32).prop_map(|(x, y, w, h)| ([x, y], [x + w, y + h]))
}

fn box3() -> impl Strategy<Value = ([i32; 3], [i32; 3])> {
    (0..6i32, 0..6i32, 0..6i32, 1..4i32, 1..4i32, 1..4i32)
        .prop_map(|(x, y, z, w, h, d)| ([x, y, z], [x + w, y + h, z + d]))
}

/// A box as a polygon: sheared by `x += shear * y` (exact on small integers, keeps every
/// relation), started at vertex `start`, maybe clockwise, maybe with a collinear midpoint.
fn polygon(
    b: &([i32; 2], [i32; 2]),
    shear: i32,
    start: usize,
    clockwise: bool,
    mid: bool,
) -> String {
    let (lo, hi) = (b.0, b.1);
    let mut v: Vec<[f64; 2]> = vec![
        [lo[0] as f64, lo[1] as f64],
        [hi[0] as f64, lo[1] as f64],
        [hi[0] as f64, hi[1] as f64],
        [lo[0] as f64, hi[1] as f64],
    ];
    if mid {
        v.insert(1, [(lo[0] + hi[0]) as f64 / 2.0, lo[1] as f64]);
    }
    for p in &mut v {
        p[0] += shear as f64 * p[1];
    }
    if clockwise {
        v.reverse();
    }
    let n = v.len();
    v.rotate_left(start % n);
    serde_json::to_string(&v).unwrap()
}

fn scene2(a: &str, b: &str) -> String {
    format!(
        r#"{{"format": "finer-scene/1", "dim": 2, "bounds": {{"min": [-40, -40], "max": [60, 60]}},
          "walls": "none", "obstacles": [{{"name": "A", {a}}}, {{"name": "B", {b}}}]}}"#
    )
}

fn scene3(a: &str, b: &str) -> String {
    format!(
        r#"{{"format": "finer-scene/1", "dim": 3, "bounds": {{"min": [-40, -40, -40], "max": [60, 60, 60]}},
          "walls": "none", "obstacles": [{{"name": "A", {a}}}, {{"name": "B", {b}}}]}}"#
    )
}

proptest! {
    #[test]
    fn boxes_2d_agree_with_intervals(a in box2(), b in box2()) {
        let expected = oracle(&a, &b);
        let text = scene2(
            &format!(r#""box": {{"min": {:?}, "max": {:?}}}"#, a.0, a.1),
            &format!(r#""box": {{"min": {:?}, "max": {:?}}}"#, b.0, b.1),
        );
        prop_assert_eq!(rel(Scene::from_json_str(&text, None)), expected);
    }

    #[test]
    fn sheared_polygons_2d_agree_with_intervals(
        a in box2(), b in box2(), shear in -2..3i32,
        sa in 0..5usize, sb in 0..5usize, ca: bool, cb: bool, ma: bool, mb: bool,
    ) {
        let expected = oracle(&a, &b);
        let text = scene2(
            &format!(r#""polygon": {}"#, polygon(&a, shear, sa, ca, ma)),
            &format!(r#""polygon": {}"#, polygon(&b, shear, sb, cb, mb)),
        );
        prop_assert_eq!(rel(Scene::from_json_str(&text, None)), expected);
    }

    #[test]
    fn boxes_and_prisms_3d_agree_with_intervals(
        a in box3(), b in box3(), shear in -1..2i32, pa: bool, pb: bool, sa in 0..5usize, ma: bool,
    ) {
        let expected = oracle(&a, &b);
        // Either a box or a sheared prism (the shear applies to both, so a box is only used
        // when there is no shear).
        let shape = |x: &([i32; 3], [i32; 3]), prism: bool, start: usize, mid: bool| {
            if prism || shear != 0 {
                let footprint = ([x.0[0], x.0[1]], [x.1[0], x.1[1]]);
                format!(
                    r#""prism": {{"polygon": {}, "z": [{}, {}]}}"#,
                    polygon(&footprint, shear, start, false, mid), x.0[2], x.1[2]
                )
            } else {
                format!(r#""box": {{"min": {:?}, "max": {:?}}}"#, x.0, x.1)
            }
        };
        let text = scene3(&shape(&a, pa, sa, ma), &shape(&b, pb, 0, false));
        prop_assert_eq!(rel(Scene::from_json_str(&text, None)), expected);
    }

    #[test]
    fn non_overlapping_layouts_load_and_an_overlapping_box_is_named(
        cells in proptest::collection::vec((0..3i32, 0..3i32, 1..4i32, 1..4i32, 0..2i32), 12),
        victim in 0..12usize,
        dim3: bool,
    ) {
        // Box k lives in grid cell k (4 x 3 cells of 4 x 4), so boxes never overlap but touch
        // their neighbours whenever they reach a cell border.
        let mut boxes = Vec::new();
        for (k, &(x, y, w, h, z)) in cells.iter().enumerate() {
            let (cx, cy) = ((k % 4) as i32 * 4, (k / 4) as i32 * 4);
            let lo = [cx + x, cy + y];
            let hi = [(cx + x + w).min(cx + 4), (cy + y + h).min(cy + 4)];
            boxes.push((lo, hi, z));
        }
        let obstacle = |name: String, lo: [i32; 2], hi: [i32; 2], z: i32| {
            if dim3 {
                format!(r#"{{"name": "{name}", "box": {{"min": [{}, {}, 0], "max": [{}, {}, {}]}}}}"#,
                    lo[0], lo[1], hi[0], hi[1], 1 + z)
            } else {
                format!(r#"{{"name": "{name}", "box": {{"min": {lo:?}, "max": {hi:?}}}}}"#)
            }
        };
        let mut list: Vec<String> = boxes
            .iter()
            .enumerate()
            .map(|(k, &(lo, hi, z))| obstacle(format!("b{k}"), lo, hi, z))
            .collect();
        let bounds = if dim3 { "[0, 0, 0], \"max\": [16, 12, 2]" } else { "[0, 0], \"max\": [16, 12]" };
        let text = |list: &[String]| format!(
            r#"{{"format": "finer-scene/1", "dim": {}, "bounds": {{"min": {bounds}}}, "obstacles": [{}]}}"#,
            if dim3 { 3 } else { 2 }, list.join(", ")
        );
        let scene = Scene::from_json_str(&text(&list), None);
        prop_assert!(scene.is_ok(), "{:?}", scene.err().map(|e| e.to_string()));
        // A box overlapping the victim's interior (and possibly neighbours).
        let (lo, hi, _) = boxes[victim];
        let extra = obstacle("intruder".into(), [lo[0], lo[1]], [(lo[0] + 1).max(hi[0]), hi[1]], 0);
        list.push(extra);
        match Scene::from_json_str(&text(&list), None) {
            Err(SceneError::Overlap { second, .. }) => prop_assert_eq!(second, "intruder"),
            other => prop_assert!(false, "expected an overlap, got {:?}", other.map(|_| ())),
        }
    }
}
