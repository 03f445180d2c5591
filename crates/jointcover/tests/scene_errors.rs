//! Every kind of bad scene input gives one clear line naming the file, the obstacle (or query)
//! and the problem.

// Tests may unwrap (clippy.toml allows it inside #[test] functions, not in their helpers).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};

use finer_jointcover::scene::{ProblemKind, Scene, SceneError, Within};

const FILE: &str = "bad.scene.json";

/// A 2D scene 10 x 10 with a valid obstacle "ok" and then `extra` obstacles.
fn scene2(extra: &str) -> String {
    format!(
        r#"{{"format": "finer-scene/1", "dim": 2, "bounds": {{"min": [0, 0], "max": [10, 10]}},
  "obstacles": [
    {{"name": "ok", "box": {{"min": [8, 8], "max": [9, 9]}}}}{}{extra}
  ],
  "robot": {{"kind": "point"}}
}}"#,
        if extra.is_empty() { "" } else { ",\n    " }
    )
}

/// A 3D scene 10 x 10 x 10 with a valid obstacle "ok" and then `extra` obstacles.
fn scene3(extra: &str) -> String {
    format!(
        r#"{{"format": "finer-scene/1", "dim": 3, "bounds": {{"min": [0, 0, 0], "max": [10, 10, 10]}},
  "obstacles": [
    {{"name": "ok", "box": {{"min": [8, 8, 8], "max": [9, 9, 9]}}}}{}{extra}
  ],
  "robot": {{"kind": "point"}}
}}"#,
        if extra.is_empty() { "" } else { ",\n    " }
    )
}

fn err_at(text: &str, origin: &Path) -> SceneError {
    match Scene::from_json_str(text, Some(origin)) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => {
            let line = e.to_string();
            assert!(!line.contains('\n'), "not one line: {line}");
            assert!(line.starts_with(&origin.display().to_string()), "{line}");
            e
        }
    }
}

fn err(text: &str) -> SceneError {
    err_at(text, Path::new(FILE))
}

fn expect(e: &SceneError, kind: ProblemKind, obstacle: &str, words: &str) {
    let line = e.to_string();
    assert_eq!(e.kind(), Some(kind), "{line}");
    assert_eq!(e.obstacle(), Some(obstacle), "{line}");
    assert!(line.contains(&format!("obstacle \"{obstacle}\"")), "{line}");
    assert!(line.contains(words), "{line} lacks {words:?}");
}

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

/// A closed unit cube mesh at `[x, x+1]^3` as inline JSON arrays.
fn cube_mesh(x: f64, drop: Option<usize>, flip: Option<usize>) -> String {
    let v: Vec<[f64; 3]> = (0..8)
        .map(|i| {
            let b = [(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64];
            [x + b[0], x + b[1], x + b[2]]
        })
        .collect();
    // Outward quads over vertex bits (x = bit 0, y = bit 1, z = bit 2).
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let mut tris: Vec<[usize; 3]> = Vec::new();
    for q in quads {
        tris.push([q[0], q[1], q[2]]);
        tris.push([q[0], q[2], q[3]]);
    }
    if let Some(k) = flip {
        tris[k].swap(1, 2);
    }
    if let Some(k) = drop {
        tris.remove(k);
    }
    format!(
        r#"{{"vertices": {}, "triangles": {}}}"#,
        serde_json::to_string(&v).unwrap(),
        serde_json::to_string(&tris).unwrap()
    )
}

#[test]
fn the_templates_are_valid() {
    assert!(Scene::from_json_str(&scene2(""), None).is_ok());
    assert!(Scene::from_json_str(&scene3(""), None).is_ok());
    let cube = format!(
        r#"{{"name": "cube", "mesh": {}}}"#,
        cube_mesh(2.0, None, None)
    );
    assert!(Scene::from_json_str(&scene3(&cube), None).is_ok());
}

#[test]
fn json_syntax_error_has_line_and_column() {
    let text = "{\"format\": \"finer-scene/1\",\n \"dim\": 2\n \"bounds\": {}}";
    let e = err(text);
    let SceneError::Json { line, column, .. } = &e else {
        panic!("{e}")
    };
    assert_eq!((*line, *column), (3, 2), "{e}");
    assert!(e.to_string().starts_with("bad.scene.json:3:2: "), "{e}");
}

#[test]
fn unknown_fields_are_rejected_with_position_and_obstacle() {
    let e = err(&scene2("").replace("\"robot\"", "\"wals\": \"split\", \"robot\""));
    assert!(e.to_string().contains("unknown field `wals`"), "{e}");
    let e = err(&scene2(
        r#"{"name": "B", "box": {"min": [1, 1], "max": [2, 2]}, "colour": "red"}"#,
    ));
    assert_eq!(e.obstacle(), Some("B"), "{e}");
    let line = e.to_string();
    assert!(line.starts_with("bad.scene.json:4:"), "{line}");
    assert!(
        line.contains("obstacle \"B\": unknown field `colour`"),
        "{line}"
    );
    let e = err(&scene2(
        r#"{"name": "C", "box": {"min": [1, 1], "max": [2, 2], "centre": [1, 1]}}"#,
    ));
    assert!(
        e.to_string()
            .contains("obstacle \"C\": unknown field `centre`"),
        "{e}"
    );
    let e = err(&scene2(
        r#"{"name": "D", "polygon": [[1, 1], [2, 1, 0], [2, 2]]}"#,
    ));
    assert!(e.to_string().contains("obstacle \"D\""), "{e}");
    // Unknown fields under meta are fine.
    let text = scene2("").replace(
        "\"robot\"",
        "\"meta\": {\"anything\": [1, {\"x\": 2}]}, \"robot\"",
    );
    assert!(Scene::from_json_str(&text, None).is_ok());
}

#[test]
fn wrong_dimension_for_a_shape() {
    let e = err(&scene3(
        r#"{"name": "flat", "polygon": [[1, 1], [2, 1], [2, 2]]}"#,
    ));
    expect(&e, ProblemKind::WrongDim, "flat", "2D shape");
    let mesh = format!(
        r#"{{"name": "solid", "mesh": {}}}"#,
        cube_mesh(2.0, None, None)
    );
    expect(
        &err(&scene2(&mesh)),
        ProblemKind::WrongDim,
        "solid",
        "3D shape",
    );
    let prism = r#"{"name": "p", "prism": {"polygon": [[1, 1], [2, 1], [2, 2]], "z": [0, 1]}}"#;
    expect(&err(&scene2(prism)), ProblemKind::WrongDim, "p", "prism");
    let file = r#"{"name": "f", "mesh_file": "cube.obj"}"#;
    expect(&err(&scene2(file)), ProblemKind::WrongDim, "f", "mesh_file");
    let b = r#"{"name": "b", "box": {"min": [1, 1, 1], "max": [2, 2, 2]}}"#;
    expect(
        &err(&scene2(b)),
        ProblemKind::WrongLength,
        "b",
        "3 coordinates",
    );
}

#[test]
fn exactly_one_shape_per_obstacle() {
    let two = r#"{"name": "two", "polygon": [[1, 1], [2, 1], [2, 2]], "box": {"min": [3, 3], "max": [4, 4]}}"#;
    expect(
        &err(&scene2(two)),
        ProblemKind::ShapeCount,
        "two",
        "polygon, box",
    );
    expect(
        &err(&scene2(r#"{"name": "none"}"#)),
        ProblemKind::ShapeCount,
        "none",
        "no shape",
    );
}

#[test]
fn overlapping_obstacles_name_both() {
    let e = err(&scene2(
        r#"{"name": "A", "box": {"min": [1, 1], "max": [3, 3]}}, {"name": "B", "polygon": [[2, 2], [4, 2], [4, 4]]}"#,
    ));
    let SceneError::Overlap { first, second, .. } = &e else {
        panic!("{e}")
    };
    assert_eq!((first.as_str(), second.as_str()), ("A", "B"));
    assert!(
        e.to_string().contains("obstacles \"A\" and \"B\" overlap"),
        "{e}"
    );
    let e = err(&scene3(
        r#"{"name": "A", "box": {"min": [1, 1, 1], "max": [3, 3, 3]}}, {"name": "B", "box": {"min": [2, 2, 2], "max": [4, 4, 4]}}"#,
    ));
    assert!(
        e.to_string().contains("obstacles \"A\" and \"B\" overlap"),
        "{e}"
    );
}

#[test]
fn polygon_problems() {
    let bow = r#"{"name": "bow", "polygon": [[1, 1], [3, 3], [3, 1], [1, 3]]}"#;
    expect(
        &err(&scene2(bow)),
        ProblemKind::SelfIntersecting,
        "bow",
        "not simple",
    );
    let closed = r#"{"name": "closed", "polygon": [[1, 1], [3, 1], [3, 3], [1, 1]]}"#;
    expect(
        &err(&scene2(closed)),
        ProblemKind::RepeatedVertex,
        "closed",
        "repeats the first",
    );
    let twice = r#"{"name": "twice", "polygon": [[1, 1], [3, 1], [3, 1], [3, 3]]}"#;
    expect(
        &err(&scene2(twice)),
        ProblemKind::RepeatedVertex,
        "twice",
        "same point",
    );
    let few = r#"{"name": "few", "polygon": [[1, 1], [3, 1]]}"#;
    expect(
        &err(&scene2(few)),
        ProblemKind::TooFewVertices,
        "few",
        "at least 3",
    );
    let pinched =
        r#"{"name": "pinch", "polygon": [[1, 1], [5, 1], [3, 3], [5, 5], [1, 5], [3, 3]]}"#;
    expect(
        &err(&scene2(pinched)),
        ProblemKind::SelfIntersecting,
        "pinch",
        "not simple",
    );
    let prism =
        r#"{"name": "pr", "prism": {"polygon": [[1, 1], [3, 3], [3, 1], [1, 3]], "z": [0, 1]}}"#;
    expect(
        &err(&scene3(prism)),
        ProblemKind::SelfIntersecting,
        "pr",
        "prism polygon",
    );
}

#[test]
fn empty_boxes() {
    let b = r#"{"name": "thin", "box": {"min": [1, 1], "max": [1, 2]}}"#;
    expect(
        &err(&scene2(b)),
        ProblemKind::EmptyBox,
        "thin",
        "not below max",
    );
    let b = r#"{"name": "upside", "box": {"min": [1, 1, 3], "max": [2, 2, 2]}}"#;
    expect(&err(&scene3(b)), ProblemKind::EmptyBox, "upside", "in z");
    let p = r#"{"name": "pz", "prism": {"polygon": [[1, 1], [2, 1], [2, 2]], "z": [2, 2]}}"#;
    expect(
        &err(&scene3(p)),
        ProblemKind::EmptyBox,
        "pz",
        "bottom must be below",
    );
}

#[test]
fn bad_meshes() {
    let open = format!(
        r#"{{"name": "open", "mesh": {}}}"#,
        cube_mesh(2.0, Some(3), None)
    );
    expect(
        &err(&scene3(&open)),
        ProblemKind::OpenMesh,
        "open",
        "not closed",
    );
    let flipped = format!(
        r#"{{"name": "flip", "mesh": {}}}"#,
        cube_mesh(2.0, None, Some(5))
    );
    expect(
        &err(&scene3(&flipped)),
        ProblemKind::InconsistentOrientation,
        "flip",
        "inconsistently",
    );
    // Two tetrahedra sharing only a vertex: a non-manifold vertex.
    let bowtie = r#"{"name": "bowtie", "mesh": {
        "vertices": [[1,1,1], [2,1,1], [1,2,1], [1,1,2], [0,1,1], [1,0,1], [1,1,0]],
        "triangles": [[0,2,1], [0,1,3], [0,3,2], [1,2,3], [0,4,5], [0,6,4], [0,5,6], [4,6,5]]}}"#;
    expect(
        &err(&scene3(bowtie)),
        ProblemKind::NonManifold,
        "bowtie",
        "vertex 0",
    );
    // Two tetrahedra sharing an edge: four triangles on one edge.
    let fin = r#"{"name": "fin", "mesh": {
        "vertices": [[1,1,1], [2,1,1], [1,2,1], [1,1,2], [1.5,0,0], [1.5,0.5,0]],
        "triangles": [[0,2,1], [0,1,3], [0,3,2], [1,2,3], [0,1,4], [1,0,5], [4,1,5], [0,4,5]]}}"#;
    expect(
        &err(&scene3(fin)),
        ProblemKind::NonManifold,
        "fin",
        "edge 0-1 belongs to 4 triangles",
    );
    // Two interpenetrating tetrahedra given as one mesh.
    let cross = r#"{"name": "cross", "mesh": {
        "vertices": [[1,1,1], [3,1,1], [1,3,1], [1,1,3], [1.5,1.5,1.5], [4,2,2], [2,4,2], [2,2,4]],
        "triangles": [[0,2,1], [0,1,3], [0,3,2], [1,2,3], [4,6,5], [4,5,7], [4,7,6], [5,6,7]]}}"#;
    expect(
        &err(&scene3(cross)),
        ProblemKind::SelfIntersectingMesh,
        "cross",
        "intersects itself",
    );
    let index = r#"{"name": "idx", "mesh": {"vertices": [[1,1,1], [2,1,1], [1,2,1]], "triangles": [[0,1,7]]}}"#;
    expect(
        &err(&scene3(index)),
        ProblemKind::DegenerateTriangle,
        "idx",
        "vertex 7",
    );
    let flat = r#"{"name": "flat", "mesh": {"vertices": [[1,1,1], [2,1,1], [3,1,1], [1,2,1]],
        "triangles": [[0,1,2], [0,2,3], [0,3,1], [1,3,2]]}}"#;
    expect(
        &err(&scene3(flat)),
        ProblemKind::DegenerateTriangle,
        "flat",
        "no area",
    );
    let empty = r#"{"name": "nothing", "mesh": {"vertices": [], "triangles": []}}"#;
    expect(
        &err(&scene3(empty)),
        ProblemKind::NoVolume,
        "nothing",
        "no triangles",
    );
}

#[test]
fn bad_mesh_files() {
    let origin = data("mesh.scene.json");
    let missing = r#"{"name": "gone", "mesh_file": "no-such-file.obj"}"#;
    expect(
        &err_at(&scene3(missing), &origin),
        ProblemKind::MeshFile,
        "gone",
        "does not exist",
    );
    let broken = r#"{"name": "broken", "mesh_file": "broken.stl"}"#;
    expect(
        &err_at(&scene3(broken), &origin),
        ProblemKind::MeshFile,
        "broken",
        "cannot read",
    );
    let index = r#"{"name": "badobj", "mesh_file": "bad-index.obj"}"#;
    expect(
        &err_at(&scene3(index), &origin),
        ProblemKind::MeshFile,
        "badobj",
        "cannot read",
    );
    let ply = r#"{"name": "ply", "mesh_file": "cube.ply"}"#;
    expect(
        &err_at(&scene3(ply), &origin),
        ProblemKind::MeshFile,
        "ply",
        "unknown format",
    );
    let open = r#"{"name": "open", "mesh_file": "open-cube.obj"}"#;
    expect(
        &err_at(&scene3(open), &origin),
        ProblemKind::OpenMesh,
        "open",
        "not closed",
    );
}

#[test]
fn outside_the_bounds() {
    let p = r#"{"name": "out", "polygon": [[9, 1], [10.5, 1], [10, 2]]}"#;
    expect(
        &err(&scene2(p)),
        ProblemKind::OutsideBounds,
        "out",
        "vertex 1 [10.5, 1]",
    );
    let b = r#"{"name": "low", "box": {"min": [1, 1, -0.5], "max": [2, 2, 2]}}"#;
    expect(
        &err(&scene3(b)),
        ProblemKind::OutsideBounds,
        "low",
        "outside the bounds",
    );
    // On the boundary is inside.
    let b = r#"{"name": "edge", "box": {"min": [0, 0, 0], "max": [2, 2, 10]}}"#;
    assert!(Scene::from_json_str(&scene3(b), None).is_ok());
}

#[test]
fn duplicate_names() {
    let e = err(&scene2(
        r#"{"name": "ok", "box": {"min": [1, 1], "max": [2, 2]}}"#,
    ));
    let SceneError::DuplicateName { name, .. } = &e else {
        panic!("{e}")
    };
    assert_eq!(name, "ok");
    assert!(
        e.to_string()
            .contains("obstacle \"ok\": the name is used more than once"),
        "{e}"
    );
    let wall = r#"{"name": "wall-x-min", "box": {"min": [1, 1], "max": [2, 2]}}"#;
    let e = err(&scene2(wall));
    assert!(e.to_string().contains("name of a wall"), "{e}");
    // Without walls the name is free.
    let text = scene2(wall).replace("\"robot\"", "\"walls\": \"none\", \"robot\"");
    assert!(Scene::from_json_str(&text, None).is_ok());
    let text = scene2("")
        .replace("\"robot\"", "\"walls\": \"single\", \"robot\"")
        .replace("\"ok\"", "\"walls\"");
    assert!(err(&text).to_string().contains("obstacle \"walls\""));
}

#[test]
fn empty_scene() {
    let text = r#"{"format": "finer-scene/1", "dim": 2, "bounds": {"min": [0, 0], "max": [1, 1]}, "walls": "none"}"#;
    let e = err(text);
    assert!(matches!(e, SceneError::Scene { .. }), "{e}");
    assert!(e.to_string().contains("empty"), "{e}");
    // An empty room with walls is a scene.
    let text = text.replace("\"none\"", "\"split\"");
    assert!(Scene::from_json_str(&text, None).is_ok());
}

#[test]
fn non_finite_and_out_of_range_numbers() {
    let e = err(&scene2(
        r#"{"name": "huge", "polygon": [[1, 1], [1e999, 1], [2, 2]]}"#,
    ));
    let SceneError::Json {
        within, message, ..
    } = &e
    else {
        panic!("{e}")
    };
    assert_eq!(within, &Some(Within::Obstacle("huge".into())));
    assert!(message.contains("finite"), "{e}");
    let e = err(&scene2(
        r#"{"name": "big", "polygon": [[1, 1], [1e300, 1], [2, 2]]}"#,
    ));
    expect(&e, ProblemKind::BadNumber, "big", "exact predicates");
    let e = err(&scene2("").replace(
        "\"robot\"",
        "\"queries\": [{\"name\": \"q1\", \"start\": [1, 1], \"goal\": [-1e999, 1]}], \"robot\"",
    ));
    assert!(e.to_string().contains("query \"q1\""), "{e}");
    let e = err(&scene2("").replace("[10, 10]", "[1e999, 10]"));
    assert!(e.to_string().contains("finite"), "{e}");
}

#[test]
fn scene_level_problems() {
    let e = err(&scene2("").replace("finer-scene/1", "finer-scene/2"));
    assert!(e.to_string().contains("expected \"finer-scene/1\""), "{e}");
    let e = err(&scene2("").replace("\"dim\": 2", "\"dim\": 4"));
    assert!(e.to_string().contains("dim is 4"), "{e}");
    let e = err(&scene2("").replace("[10, 10]", "[10, 0]"));
    assert!(
        e.to_string()
            .contains("bounds min [0, 0] is not below max [10, 0] in y"),
        "{e}"
    );
    let e = err(&scene2("").replace("[10, 10]", "[10, 10, 10]"));
    assert!(e.to_string().contains("bounds"), "{e}");
    let e = err(&scene2("").replace("\"robot\"", "\"walls\": \"some\", \"robot\""));
    assert!(e.to_string().contains("some"), "{e}");
    let q = "\"queries\": [{\"name\": \"q\", \"start\": [1, 1], \"goal\": [2, 2]}, {\"name\": \"q\", \"start\": [1, 1], \"goal\": [2, 2]}], \"robot\"";
    let e = err(&scene2("").replace("\"robot\"", q));
    assert!(
        e.to_string()
            .contains("query \"q\": the name is used more than once"),
        "{e}"
    );
}

#[test]
fn all_problems_are_listed_in_file_order() {
    let text = scene2(
        r#"{"name": "few", "polygon": [[1, 1], [3, 1]]}, {"name": "thin", "box": {"min": [1, 1], "max": [1, 2]}}"#,
    );
    let all = Scene::problems(&text, Some(Path::new(FILE)));
    let names: Vec<Option<&str>> = all.iter().map(|e| e.obstacle()).collect();
    assert_eq!(names, vec![Some("few"), Some("thin")]);
}
