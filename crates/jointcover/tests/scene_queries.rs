//! The geometry queries the joint cover uses: ids and walls, point in obstacle, boundaries at a
//! point, distances, feature sizes, and mesh files.

// Tests may unwrap (clippy.toml allows it inside #[test] functions, not in their helpers).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use finer_jointcover::scene::{
    Containment, Geometry, ObstacleId, Planar, Scene, ShapeKind, Spatial, WallsMode,
};

fn planar(text: &str) -> (Scene, Planar) {
    let s = Scene::from_json_str(text, None).unwrap_or_else(|e| panic!("{e}"));
    let Geometry::Planar(g) = s.geometry.clone() else {
        panic!("not 2D")
    };
    (s, g)
}

fn spatial(text: &str, origin: Option<&Path>) -> (Scene, Spatial) {
    let s = Scene::from_json_str(text, origin).unwrap_or_else(|e| panic!("{e}"));
    let Geometry::Spatial(g) = s.geometry.clone() else {
        panic!("not 3D")
    };
    (s, g)
}

const ROOM2: &str = r#"{"format": "finer-scene/1", "dim": 2, "bounds": {"min": [0, 0], "max": [10, 6]},
  "obstacles": [
    {"name": "A", "polygon": [[1, 1], [1, 4], [3, 4], [3, 1]]},
    {"name": "B", "box": {"min": [3, 0], "max": [5, 2.5]}},
    {"name": "C", "polygon": [[7, 3], [9, 3], [8, 5]]}
  ],
  "queries": [{"name": "q1", "start": [0.5, 0.5], "goal": [9.5, 5.5]}]}"#;

#[test]
fn ids_names_and_walls_2d() {
    let (s, g) = planar(ROOM2);
    assert_eq!(s.walls, WallsMode::Split);
    assert_eq!(s.obstacle_count(), 7);
    let names: Vec<&str> = (1..=7).map(|i| s.name(ObstacleId(i)).unwrap()).collect();
    assert_eq!(
        names,
        [
            "A",
            "B",
            "C",
            "wall-x-min",
            "wall-x-max",
            "wall-y-min",
            "wall-y-max"
        ]
    );
    assert_eq!(s.id_of("wall-y-max"), Some(ObstacleId(7)));
    assert_eq!(g.polygons[1].shape, ShapeKind::Box);
    // Walls run counter-clockwise around the box.
    for w in &g.walls {
        let inner = [5.0, 3.0];
        let o = (w.b[0] - w.a[0]) * (inner[1] - w.a[1]) - (w.b[1] - w.a[1]) * (inner[0] - w.a[0]);
        assert!(o > 0.0, "{}", w.name);
    }
    // A and B share part of the edge x = 3; B stands on the floor.
    assert_eq!(
        s.touching(),
        &[
            [ObstacleId(1), ObstacleId(2)],
            [ObstacleId(2), ObstacleId(6)],
            [ObstacleId(4), ObstacleId(6)],
            [ObstacleId(4), ObstacleId(7)],
            [ObstacleId(5), ObstacleId(6)],
            [ObstacleId(5), ObstacleId(7)],
        ]
    );
    assert_eq!(s.queries[0].goal, vec![9.5, 5.5]);
}

#[test]
fn walls_single_and_none() {
    let single = ROOM2.replace("\"obstacles\"", "\"walls\": \"single\", \"obstacles\"");
    let (s, g) = planar(&single);
    assert_eq!(s.obstacle_count(), 4);
    assert_eq!(g.walls.len(), 4);
    assert!(
        g.walls
            .iter()
            .all(|w| w.id == ObstacleId(4) && w.name == "walls")
    );
    assert_eq!(g.boundaries_at(&[0.0, 0.0]), vec![ObstacleId(4)]);
    assert_eq!(
        g.boundaries_at(&[4.0, 0.0]),
        vec![ObstacleId(2), ObstacleId(4)]
    );
    let none = ROOM2.replace("\"obstacles\"", "\"walls\": \"none\", \"obstacles\"");
    let (s, g) = planar(&none);
    assert_eq!(s.obstacle_count(), 3);
    assert!(g.walls.is_empty());
    assert_eq!(g.boundaries_at(&[4.0, 0.0]), vec![ObstacleId(2)]);
}

#[test]
fn point_queries_2d() {
    let (_, g) = planar(ROOM2);
    let (a, b, c) = (ObstacleId(1), ObstacleId(2), ObstacleId(3));
    assert_eq!(g.containment(a, &[2.0, 2.0]), Containment::Inside);
    assert_eq!(g.containment(a, &[3.0, 2.0]), Containment::Boundary);
    assert_eq!(g.containment(a, &[3.5, 2.0]), Containment::Outside);
    assert_eq!(
        g.containment(ObstacleId(4), &[0.0, 3.0]),
        Containment::Boundary
    );
    assert_eq!(
        g.containment(ObstacleId(4), &[0.1, 3.0]),
        Containment::Outside
    );
    assert_eq!(
        g.containment(ObstacleId(99), &[2.0, 2.0]),
        Containment::Outside
    );
    assert_eq!(g.obstacle_at(&[2.0, 2.0]), Some(a));
    assert_eq!(g.obstacle_at(&[4.0, 1.0]), Some(b));
    assert_eq!(g.obstacle_at(&[8.0, 4.0]), Some(c));
    assert_eq!(g.obstacle_at(&[3.0, 2.0]), None);
    assert_eq!(g.obstacle_at(&[6.0, 1.0]), None);
    // Shared boundary points belong to both obstacles; corners of the box to two walls.
    assert_eq!(g.boundaries_at(&[3.0, 2.0]), vec![a, b]);
    assert_eq!(g.boundaries_at(&[3.0, 2.5]), vec![a, b]);
    assert_eq!(g.boundaries_at(&[3.0, 3.0]), vec![a]);
    assert_eq!(g.boundaries_at(&[5.0, 0.0]), vec![b, ObstacleId(6)]);
    assert_eq!(
        g.boundaries_at(&[10.0, 6.0]),
        vec![ObstacleId(5), ObstacleId(7)]
    );
    assert!(g.boundaries_at(&[6.0, 3.0]).is_empty());
    // Exact: one ulp off an edge is off it.
    assert_eq!(
        g.boundaries_at(&[3.0f64.next_up(), 3.0]),
        Vec::<ObstacleId>::new()
    );
    assert_eq!(g.boundaries_near(&[3.0f64.next_up(), 3.0], 1e-9), vec![a]);
    assert_eq!(
        g.boundaries_near(&[5.05, 0.05], 0.1),
        vec![b, ObstacleId(6)]
    );
    // Distances.
    assert_eq!(g.distance(a, &[2.0, 2.0]), 0.0);
    assert!((g.distance(a, &[0.0, 2.0]) - 1.0).abs() < 1e-12);
    assert!((g.distance(c, &[8.0, 2.0]) - 1.0).abs() < 1e-12);
    assert!((g.distance(ObstacleId(7), &[2.0, 2.0]) - 4.0).abs() < 1e-12);
    assert!((g.boundary_distance(a, &[2.0, 2.0]) - 1.0).abs() < 1e-12);
}

#[test]
fn feature_sizes_2d() {
    let (s, _) = planar(ROOM2);
    let f = s.feature_sizes();
    // A to the wall x-min is 1, A to the floor is 1; C to the ceiling is 1, C to B is more.
    assert!((f.min_gap.unwrap() - 1.0).abs() < 1e-12, "{f:?}");
    assert!((f.diameter - (136f64).sqrt()).abs() < 1e-12);
    // Shortest edge: C's slanted edges are sqrt(5), B is 2 x 2.5, A 2 x 3.
    assert!((f.min_feature - 2.0).abs() < 1e-12, "{f:?}");
    // A narrow slot inside one polygon is a feature, a narrow gap between two is a gap.
    let slot = r#"{"format": "finer-scene/1", "dim": 2, "bounds": {"min": [0, 0], "max": [10, 10]},
      "walls": "none",
      "obstacles": [
        {"name": "U", "polygon": [[1, 1], [5, 1], [5, 5], [3.1, 5], [3.1, 2], [2.9, 2], [2.9, 5], [1, 5]]},
        {"name": "V", "box": {"min": [5.05, 1], "max": [6, 2]}}
      ]}"#;
    let (s, _) = planar(slot);
    let f = s.feature_sizes();
    assert!((f.min_feature - 0.2).abs() < 1e-12, "{f:?}");
    assert!((f.min_gap.unwrap() - 0.05).abs() < 1e-12, "{f:?}");
    assert_eq!(f.min_gap_between, Some([ObstacleId(1), ObstacleId(2)]));
    // All touching: no gap.
    let touching = r#"{"format": "finer-scene/1", "dim": 2, "bounds": {"min": [0, 0], "max": [2, 1]},
      "walls": "single", "obstacles": [{"name": "L", "box": {"min": [0, 0], "max": [1, 1]}},
      {"name": "R", "box": {"min": [1, 0], "max": [2, 1]}}]}"#;
    assert_eq!(planar(touching).0.feature_sizes().min_gap, None);
}

const ROOM3: &str = r#"{"format": "finer-scene/1", "dim": 3, "bounds": {"min": [0, 0, 0], "max": [10, 6, 4]},
  "obstacles": [
    {"name": "pillar", "box": {"min": [2, 2, 0], "max": [3, 3, 4]}},
    {"name": "shelf", "box": {"min": [3, 2.2, 1], "max": [4.5, 2.8, 1.2]}},
    {"name": "tent", "prism": {"polygon": [[6, 1], [8, 1], [8, 3], [7, 2], [6, 3]], "z": [0, 1.5]}}
  ]}"#;

#[test]
fn ids_walls_and_contacts_3d() {
    let (s, g) = spatial(ROOM3, None);
    assert_eq!(s.obstacle_count(), 9);
    let names: Vec<&str> = (4..=9).map(|i| s.name(ObstacleId(i)).unwrap()).collect();
    assert_eq!(
        names,
        [
            "wall-x-min",
            "wall-x-max",
            "wall-y-min",
            "wall-y-max",
            "wall-z-min",
            "wall-z-max"
        ]
    );
    let floor = s.id_of("wall-z-min").unwrap();
    let ceiling = s.id_of("wall-z-max").unwrap();
    let t = s.touching();
    assert!(t.contains(&[ObstacleId(1), ObstacleId(2)]));
    assert!(t.contains(&[ObstacleId(1), floor]));
    assert!(t.contains(&[ObstacleId(1), ceiling]));
    assert!(t.contains(&[ObstacleId(3), floor]));
    assert!(!t.contains(&[ObstacleId(2), floor]));
    assert!(!t.contains(&[ObstacleId(1), ObstacleId(3)]));
    // Wall rectangles lie on the box and their corners' normal points inside.
    for w in &g.walls {
        let c = w.corners();
        let (u, v) = (
            [c[1][0] - c[0][0], c[1][1] - c[0][1], c[1][2] - c[0][2]],
            [c[2][0] - c[0][0], c[2][1] - c[0][1], c[2][2] - c[0][2]],
        );
        let n = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        let to_centre = [5.0 - c[0][0], 3.0 - c[0][1], 2.0 - c[0][2]];
        assert!(
            n[0] * to_centre[0] + n[1] * to_centre[1] + n[2] * to_centre[2] > 0.0,
            "{}",
            w.name
        );
        assert_eq!(w.min[w.side.axis], w.max[w.side.axis]);
    }
    // Meshes are closed and outward: positive volume equal to the shape's.
    let volume = |m: &finer_jointcover::scene::Mesh| -> f64 {
        m.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| m.vertices[i as usize]);
                a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                    + a[2] * (b[0] * c[1] - b[1] * c[0])
            })
            .sum::<f64>()
            / 6.0
    };
    assert!((volume(&g.meshes[0]) - 4.0).abs() < 1e-9);
    assert!(
        (volume(&g.meshes[2]) - 1.5 * 3.0).abs() < 1e-9,
        "{}",
        volume(&g.meshes[2])
    );
    assert_eq!(g.meshes[2].triangles.len(), 2 * 3 + 2 * 5);
}

#[test]
fn point_queries_3d() {
    let (_, g) = spatial(ROOM3, None);
    let (pillar, shelf, tent) = (ObstacleId(1), ObstacleId(2), ObstacleId(3));
    assert_eq!(g.containment(pillar, &[2.5, 2.5, 2.0]), Containment::Inside);
    assert_eq!(
        g.containment(pillar, &[3.0, 2.5, 2.0]),
        Containment::Boundary
    );
    assert_eq!(
        g.containment(pillar, &[2.5, 2.5, 4.0]),
        Containment::Boundary
    );
    assert_eq!(
        g.containment(pillar, &[3.1, 2.5, 2.0]),
        Containment::Outside
    );
    // The tent's notch (concave prism) is outside it.
    assert_eq!(g.containment(tent, &[7.0, 2.5, 0.5]), Containment::Outside);
    assert_eq!(g.containment(tent, &[7.0, 1.5, 0.5]), Containment::Inside);
    assert_eq!(g.containment(tent, &[7.0, 2.0, 0.5]), Containment::Boundary);
    assert_eq!(g.obstacle_at(&[4.0, 2.5, 1.1]), Some(shelf));
    assert_eq!(g.obstacle_at(&[5.0, 2.5, 1.1]), None);
    assert_eq!(
        g.containment(ObstacleId(8), &[5.0, 3.0, 0.0]),
        Containment::Boundary
    );
    // Contact of shelf and pillar: both; pillar on the floor: pillar and floor.
    assert_eq!(g.boundaries_at(&[3.0, 2.5, 1.1]), vec![pillar, shelf]);
    assert_eq!(
        g.boundaries_at(&[2.5, 2.5, 0.0]),
        vec![pillar, ObstacleId(8)]
    );
    assert_eq!(
        g.boundaries_at(&[2.0, 2.0, 4.0]),
        vec![pillar, ObstacleId(9)]
    );
    // Sample points computed in floating point: a tolerance recovers the contact.
    let p = [3.0 + 1e-13, 2.2 + (2.8 - 2.2) / 3.0, 1.0 + 0.2 / 7.0];
    assert!(g.boundaries_at(&p).is_empty());
    assert_eq!(g.boundaries_near(&p, 1e-9), vec![pillar, shelf]);
    assert_eq!(g.boundaries_near(&[4.4, 2.5, 1.25], 0.1), vec![shelf]);
    // Distances.
    assert_eq!(g.distance(pillar, &[2.5, 2.5, 1.0]), 0.0);
    assert!((g.distance(pillar, &[1.0, 2.5, 1.0]) - 1.0).abs() < 1e-12);
    assert!((g.distance(shelf, &[4.0, 2.5, 2.2]) - 1.0).abs() < 1e-12);
    assert!((g.distance(ObstacleId(9), &[4.0, 2.5, 2.2]) - 1.8).abs() < 1e-12);
    assert!((g.boundary_distance(pillar, &[2.5, 2.5, 1.0]) - 0.5).abs() < 1e-12);
    let f = g.feature_sizes();
    // Shelf to floor 1; tent to pillar more; shelf thickness 0.2 is the smallest feature.
    assert!((f.min_gap.unwrap() - 1.0).abs() < 1e-12, "{f:?}");
    assert!((f.min_feature - 0.2).abs() < 1e-12, "{f:?}");
}

fn mesh_scene(file: &str) -> String {
    format!(
        r#"{{"format": "finer-scene/1", "dim": 3, "bounds": {{"min": [0, 0, 0], "max": [5, 5, 5]}},
      "obstacles": [{{"name": "cube", "mesh_file": "{file}"}},
                    {{"name": "lid", "box": {{"min": [2, 2, 3], "max": [3, 3, 4]}}}}]}}"#
    )
}

#[test]
fn obj_and_stl_files_load_the_same_cube() {
    let origin = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/mesh.scene.json");
    let dir = tempfile::tempdir().unwrap();
    // A binary STL written here, and an inward-oriented copy of the OBJ.
    let (_, reference) = spatial(&mesh_scene("cube.obj"), Some(&origin));
    let cube = &reference.meshes[0];
    let facets: Vec<stl_io::Triangle> = (0..cube.triangles.len())
        .map(|t| {
            let [a, b, c] = cube.triangle(t);
            let v = |p: [f64; 3]| stl_io::Vector::new([p[0] as f32, p[1] as f32, p[2] as f32]);
            stl_io::Triangle {
                normal: stl_io::Vector::new([0.0, 0.0, 0.0]),
                vertices: [v(a), v(c), v(b)],
            }
        })
        .collect();
    let binary = dir.path().join("cube-binary-inward.stl");
    let mut f = std::fs::File::create(&binary).unwrap();
    stl_io::write_stl(&mut f, facets.iter()).unwrap();
    drop(f);
    let binary_origin = dir.path().join("x.scene.json");
    for (text, origin) in [
        (mesh_scene("cube.obj"), origin.clone()),
        (mesh_scene("cube.stl"), origin.clone()),
        (mesh_scene("cube-binary-inward.stl"), binary_origin),
    ] {
        let (s, g) = spatial(&text, Some(&origin));
        let m = &g.meshes[0];
        assert_eq!(m.vertices.len(), 8, "{text}");
        assert_eq!(m.triangles.len(), 12);
        assert_eq!(m.shape, ShapeKind::MeshFile);
        assert_eq!(
            g.containment(ObstacleId(1), &[2.5, 2.5, 2.5]),
            Containment::Inside
        );
        assert_eq!(
            g.containment(ObstacleId(1), &[2.5, 2.5, 3.0]),
            Containment::Boundary
        );
        // The lid sits on the cube: face contact.
        assert!(s.touching().contains(&[ObstacleId(1), ObstacleId(2)]));
        // Outward after loading, whatever the file's orientation.
        let [a, b, c] = m.triangle(0);
        let n = [
            (b[1] - a[1]) * (c[2] - a[2]) - (b[2] - a[2]) * (c[1] - a[1]),
            (b[2] - a[2]) * (c[0] - a[0]) - (b[0] - a[0]) * (c[2] - a[2]),
            (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]),
        ];
        let centre = [2.5, 2.5, 2.5];
        let out = [a[0] - centre[0], a[1] - centre[1], a[2] - centre[2]];
        assert!(n[0] * out[0] + n[1] * out[1] + n[2] * out[2] > 0.0);
    }
}

#[test]
fn a_hollow_mesh_keeps_its_cavity() {
    // An outer cube [1,4]^3 and an inner cube [2,3]^3 given with the same orientation: the inner
    // surface bounds a cavity, so it must face inward after loading.
    let cube = |lo: f64, hi: f64, base: usize| {
        let v: Vec<[f64; 3]> = (0..8)
            .map(|i| {
                [
                    if i & 1 == 0 { lo } else { hi },
                    if i & 2 == 0 { lo } else { hi },
                    if i & 4 == 0 { lo } else { hi },
                ]
            })
            .collect();
        let quads = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        let t: Vec<[usize; 3]> = quads
            .iter()
            .flat_map(|q| {
                [
                    [q[0] + base, q[1] + base, q[2] + base],
                    [q[0] + base, q[2] + base, q[3] + base],
                ]
            })
            .collect();
        (v, t)
    };
    let (mut v, mut t) = cube(1.0, 4.0, 0);
    let (v2, t2) = cube(2.0, 3.0, 8);
    v.extend(v2);
    t.extend(t2);
    let text = format!(
        r#"{{"format": "finer-scene/1", "dim": 3, "bounds": {{"min": [0, 0, 0], "max": [5, 5, 5]}},
          "obstacles": [{{"name": "shell", "mesh": {{"vertices": {}, "triangles": {}}}}}]}}"#,
        serde_json::to_string(&v).unwrap(),
        serde_json::to_string(&t).unwrap()
    );
    let (_, g) = spatial(&text, None);
    assert_eq!(
        g.containment(ObstacleId(1), &[1.5, 1.5, 1.5]),
        Containment::Inside
    );
    assert_eq!(
        g.containment(ObstacleId(1), &[2.5, 2.5, 2.5]),
        Containment::Outside
    );
    assert_eq!(
        g.containment(ObstacleId(1), &[2.0, 2.5, 2.5]),
        Containment::Boundary
    );
    let m = &g.meshes[0];
    let volume: f64 = m
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| m.vertices[i as usize]);
            a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                + a[2] * (b[0] * c[1] - b[1] * c[0])
        })
        .sum::<f64>()
        / 6.0;
    assert!((volume - 26.0).abs() < 1e-9, "{volume}");
}

#[test]
fn numbers_are_read_exactly() {
    // Decimal strings must give the correctly rounded double, or exact decisions are made on
    // other numbers than the user wrote.
    let text = ROOM2.replace(
        "[7, 3], [9, 3], [8, 5]",
        "[7, 3], [9, 3], [8, 4.999999999999999]",
    );
    let (_, g) = planar(&text);
    assert_eq!(
        g.polygons[2].vertices[2][1],
        "4.999999999999999".parse::<f64>().unwrap()
    );
    let x: f64 = "2.0000000000000004".parse().unwrap();
    let text = ROOM2.replace("[1, 1], [1, 4]", "[1, 1], [1, 2.0000000000000004], [1, 4]");
    let (_, g) = planar(&text);
    assert!(g.polygons[0].vertices.iter().any(|v| v[1] == x));
}
