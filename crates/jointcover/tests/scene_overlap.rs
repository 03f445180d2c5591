//! Exact overlap and touching decisions: touching obstacles are accepted (and recorded), any
//! interior intersection is rejected, in every degenerate configuration.

// Tests may unwrap (clippy.toml allows it inside #[test] functions, not in their helpers).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use finer_jointcover::scene::{ObstacleId, Scene, SceneError};

/// Loads a 2D scene (bounds [-10, 10]^2, no walls) with two polygons named A and B.
fn pair2(a: &str, b: &str) -> Result<Scene, SceneError> {
    let text = format!(
        r#"{{"format": "finer-scene/1", "dim": 2, "bounds": {{"min": [-10, -10], "max": [10, 10]}},
  "walls": "none",
  "obstacles": [{{"name": "A", "polygon": {a}}}, {{"name": "B", "polygon": {b}}}]}}"#
    );
    Scene::from_json_str(&text, None)
}

fn pair3(a: &str, b: &str) -> Result<Scene, SceneError> {
    let text = format!(
        r#"{{"format": "finer-scene/1", "dim": 3, "bounds": {{"min": [-10, -10, -10], "max": [10, 10, 10]}},
  "walls": "none",
  "obstacles": [{{"name": "A", {a}}}, {{"name": "B", {b}}}]}}"#
    );
    Scene::from_json_str(&text, None)
}

#[derive(Debug, PartialEq)]
enum Rel {
    Apart,
    Touch,
    Overlap,
}

fn rel(r: Result<Scene, SceneError>) -> Rel {
    match r {
        Ok(s) if s.touching().contains(&[ObstacleId(1), ObstacleId(2)]) => Rel::Touch,
        Ok(_) => Rel::Apart,
        Err(SceneError::Overlap { first, second, .. }) => {
            assert_eq!((first.as_str(), second.as_str()), ("A", "B"));
            Rel::Overlap
        }
        Err(e) => panic!("unexpected error: {e}"),
    }
}

/// Checks a 2D case both ways round and with both polygons reversed.
fn case2(a: &str, b: &str, expected: Rel) {
    let rev = |s: &str| {
        let v: Vec<[f64; 2]> = serde_json::from_str(s).unwrap();
        serde_json::to_string(&v.into_iter().rev().collect::<Vec<_>>()).unwrap()
    };
    for (x, y) in [
        (a.to_string(), b.to_string()),
        (b.to_string(), a.to_string()),
        (rev(a), rev(b)),
        (rev(b), a.to_string()),
    ] {
        assert_eq!(rel(pair2(&x, &y)), expected, "A = {x}, B = {y}");
    }
}

const SQUARE: &str = "[[0, 0], [2, 0], [2, 2], [0, 2]]";

#[test]
fn shared_edge_from_outside_is_touching() {
    case2(SQUARE, "[[2, 0], [4, 0], [4, 2], [2, 2]]", Rel::Touch);
    // Part of an edge, offset.
    case2(SQUARE, "[[2, 1], [4, 1], [4, 3], [2, 3]]", Rel::Touch);
    // A longer edge containing the whole shared edge.
    case2(SQUARE, "[[2, -1], [4, -1], [4, 3], [2, 3]]", Rel::Touch);
}

#[test]
fn shared_edge_from_inside_is_overlap() {
    // A small square inside, sharing part of the bottom edge.
    case2(
        SQUARE,
        "[[0.5, 0], [1.5, 0], [1.5, 1], [0.5, 1]]",
        Rel::Overlap,
    );
    // Sharing a whole edge and two half edges (a half of the square).
    case2(SQUARE, "[[0, 0], [2, 0], [2, 1], [0, 1]]", Rel::Overlap);
    // A triangle whose edges all lie on the square's boundary or its diagonal.
    case2(SQUARE, "[[0, 0], [2, 0], [2, 2]]", Rel::Overlap);
}

#[test]
fn containment_and_identity_are_overlap() {
    case2(
        SQUARE,
        "[[0.5, 0.5], [1.5, 0.5], [1.5, 1.5], [0.5, 1.5]]",
        Rel::Overlap,
    );
    case2(SQUARE, SQUARE, Rel::Overlap);
    // Same square, other starting vertex and extra collinear vertices.
    case2(
        SQUARE,
        "[[2, 2], [0, 2], [0, 1], [0, 0], [1, 0], [2, 0]]",
        Rel::Overlap,
    );
    // A diamond inscribed in the square: all its vertices on the square's edges.
    case2(SQUARE, "[[1, 0], [2, 1], [1, 2], [0, 1]]", Rel::Overlap);
}

#[test]
fn vertex_on_an_edge() {
    // Tip touching the top edge from outside.
    case2(SQUARE, "[[1, 2], [2, 4], [0, 4]]", Rel::Touch);
    // Tip touching a corner from outside.
    case2(SQUARE, "[[2, 2], [4, 3], [3, 4]]", Rel::Touch);
    // An edge passing through a corner and into the interior.
    case2(SQUARE, "[[1, 1], [3, 3], [1, 3]]", Rel::Overlap);
    // A polygon entering through a vertex on the edge: vertex on the edge, edges inside.
    case2(SQUARE, "[[1, 2], [1.5, 1], [0.5, 1]]", Rel::Overlap);
    // A vertex on the edge with one edge along it (inside) and one going out.
    case2(SQUARE, "[[1, 2], [2, 2], [3, 3]]", Rel::Touch);
    case2(SQUARE, "[[1, 2], [0, 2], [1, 1]]", Rel::Overlap);
}

#[test]
fn concave_pockets() {
    // A U and a square filling its slot exactly: three shared edges, touching.
    let u = "[[0, 0], [3, 0], [3, 3], [2, 3], [2, 1], [1, 1], [1, 3], [0, 3]]";
    case2(u, "[[1, 1], [2, 1], [2, 3], [1, 3]]", Rel::Touch);
    case2(u, "[[1, 1], [2, 1], [2, 4], [1, 4]]", Rel::Touch);
    // Slightly too wide: overlap.
    case2(u, "[[0.9, 1], [2, 1], [2, 3], [0.9, 3]]", Rel::Overlap);
    // Apart inside the slot.
    case2(
        u,
        "[[1.2, 1.5], [1.8, 1.5], [1.8, 2.5], [1.2, 2.5]]",
        Rel::Apart,
    );
}

#[test]
fn exact_at_one_ulp() {
    let eps = f64::EPSILON;
    let out = format!("[[1, {}], [2, 4], [0, 4]]", 2.0 + 2.0 * eps);
    let inside = format!("[[1, {}], [2, 4], [0, 4]]", 2.0 - eps);
    case2(SQUARE, &out, Rel::Apart);
    case2(SQUARE, &inside, Rel::Overlap);
    // A tip on a slanted edge, and one ulp across it.
    let tri = "[[0, 0], [3, 1], [0, 1]]";
    case2(tri, "[[1.5, 0.5], [3, -1], [4, 0]]", Rel::Touch);
    let x = 1.5f64.next_down();
    case2(tri, &format!("[[{x}, 0.5], [3, -1], [4, 0]]"), Rel::Overlap);
    let x = 1.5f64.next_up();
    case2(tri, &format!("[[{x}, 0.5], [3, -1], [4, 0]]"), Rel::Apart);
}

fn cube(lo: [f64; 3], hi: [f64; 3]) -> String {
    format!(r#""box": {{"min": {lo:?}, "max": {hi:?}}}"#)
}

#[test]
fn boxes_in_3d() {
    let a = cube([0.0; 3], [2.0; 3]);
    let c = |lo, hi| rel(pair3(&a, &cube(lo, hi)));
    // Face to face (a platform attached to a pillar), partial faces, edges, corners.
    assert_eq!(c([2.0, 0.0, 0.0], [4.0, 2.0, 2.0]), Rel::Touch);
    assert_eq!(c([2.0, 0.5, 0.5], [3.0, 1.5, 1.5]), Rel::Touch);
    assert_eq!(c([2.0, 1.0, 1.0], [3.0, 3.0, 3.0]), Rel::Touch);
    assert_eq!(c([2.0, 2.0, 0.0], [3.0, 3.0, 1.0]), Rel::Touch);
    assert_eq!(c([2.0, 2.0, 2.0], [3.0, 3.0, 3.0]), Rel::Touch);
    assert_eq!(c([-1.0, -1.0, 2.0], [3.0, 3.0, 3.0]), Rel::Touch);
    // Overlaps: partial, contained, identical, sharing faces from inside.
    assert_eq!(c([1.0, 1.0, 1.0], [3.0, 3.0, 3.0]), Rel::Overlap);
    assert_eq!(c([0.5, 0.5, 0.5], [1.5, 1.5, 1.5]), Rel::Overlap);
    assert_eq!(c([0.0; 3], [2.0; 3]), Rel::Overlap);
    assert_eq!(c([0.0; 3], [1.0, 2.0, 2.0]), Rel::Overlap);
    assert_eq!(c([0.0, 0.0, 0.0], [1.0, 1.0, 1.0]), Rel::Overlap);
    assert_eq!(c([1.0, 0.0, 0.0], [3.0, 2.0, 2.0]), Rel::Overlap);
    // A slab through the middle with its faces flush with the cube's sides.
    assert_eq!(c([0.0, 0.0, 0.5], [2.0, 2.0, 1.5]), Rel::Overlap);
    // Apart.
    assert_eq!(c([2.5, 0.0, 0.0], [3.0, 1.0, 1.0]), Rel::Apart);
}

#[test]
fn tetrahedron_inscribed_in_a_cube_overlaps() {
    // Its vertices are cube corners, its edges face diagonals: nothing of it is strictly inside
    // except its faces' interiors.
    let tet = r#""mesh": {"vertices": [[0,0,0], [2,2,0], [2,0,2], [0,2,2]],
        "triangles": [[0,2,1], [0,1,3], [0,3,2], [1,2,3]]}"#;
    let a = cube([0.0; 3], [2.0; 3]);
    assert_eq!(rel(pair3(&a, tet)), Rel::Overlap);
    assert_eq!(rel(pair3(tet, &a)), Rel::Overlap);
}

#[test]
fn prisms_and_concave_notches() {
    // An L-shaped prism with a box sitting in its notch, touching both inner faces.
    let l =
        r#""prism": {"polygon": [[0, 0], [3, 0], [3, 1], [1, 1], [1, 3], [0, 3]], "z": [0, 2]}"#;
    assert_eq!(
        rel(pair3(l, &cube([1.0, 1.0, 0.0], [2.0, 2.0, 2.0]))),
        Rel::Touch
    );
    assert_eq!(
        rel(pair3(l, &cube([1.0, 1.0, 0.0], [2.0, 2.0, 3.0]))),
        Rel::Touch
    );
    assert_eq!(
        rel(pair3(l, &cube([0.5, 0.5, 0.5], [2.0, 2.0, 1.0]))),
        Rel::Overlap
    );
    // A box on top of the L.
    assert_eq!(
        rel(pair3(l, &cube([0.0, 0.0, 2.0], [3.0, 3.0, 3.0]))),
        Rel::Touch
    );
    // A wedge resting its edge on a box's top face.
    let wedge = r#""prism": {"polygon": [[0.5, 0], [1.5, 0], [1.0, 1]], "z": [-1, 1]}"#;
    let top = cube([-1.0, -2.0, -1.0], [3.0, 0.0, 1.0]);
    assert_eq!(rel(pair3(&top, wedge)), Rel::Touch);
    let sunk = r#""prism": {"polygon": [[0.5, -0.1], [1.5, -0.1], [1.0, 1]], "z": [-1, 1]}"#;
    assert_eq!(rel(pair3(&top, sunk)), Rel::Overlap);
}
