//! Every bundled scene loads, validates, and has the features it is there to show.

// Tests may unwrap (clippy.toml allows it inside #[test] functions, not in their helpers).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use finer_jointcover::bundled;
use finer_jointcover::scene::{Containment, Geometry, ObstacleId, Scene};

fn load(name: &str) -> Scene {
    match bundled::load(name) {
        Some(Ok(s)) => s,
        Some(Err(e)) => panic!("bundled scene {name} is invalid: {e}"),
        None => panic!("no bundled scene {name}"),
    }
}

fn id(scene: &Scene, name: &str) -> ObstacleId {
    scene
        .id_of(name)
        .unwrap_or_else(|| panic!("no obstacle {name}"))
}

fn touch(scene: &Scene, a: &str, b: &str) -> bool {
    let (a, b) = (id(scene, a), id(scene, b));
    scene.touching().contains(&[a.min(b), a.max(b)])
}

#[test]
fn every_bundled_scene_loads_with_robot_queries_and_description() {
    assert_eq!(bundled::SCENES.len(), 6);
    for (name, text) in bundled::SCENES {
        assert!(Scene::problems(text, None).is_empty(), "{name}");
        let scene = load(name);
        let kind = scene
            .robot
            .as_ref()
            .and_then(|r| r.get("kind"))
            .and_then(|k| k.as_str());
        assert!(
            matches!(kind, Some("point") | Some("disc")),
            "{name}: robot {kind:?}"
        );
        let description = scene
            .meta
            .get("description")
            .and_then(|d| d.as_str())
            .unwrap_or("");
        assert!(description.len() > 40, "{name}: description");
        assert!(!scene.queries.is_empty(), "{name}: queries");
        // Every query end is a free point of the workspace, of the scene's dimension.
        for q in &scene.queries {
            for p in [&q.start, &q.goal] {
                assert_eq!(p.len(), scene.dim(), "{name}/{}", q.name);
                match &scene.geometry {
                    Geometry::Planar(g) => {
                        let p = [p[0], p[1]];
                        assert!(g.bounds.contains(&p));
                        assert_eq!(g.obstacle_at(&p), None, "{name}/{}", q.name);
                        assert!(g.boundaries_at(&p).is_empty(), "{name}/{}", q.name);
                    }
                    Geometry::Spatial(g) => {
                        let p = [p[0], p[1], p[2]];
                        assert!(g.bounds.contains(&p));
                        assert_eq!(g.obstacle_at(&p), None, "{name}/{}", q.name);
                    }
                }
            }
        }
        // Walls split: 4 or 6 walls after the obstacles.
        let n = match &scene.geometry {
            Geometry::Planar(g) => g.polygons.len(),
            Geometry::Spatial(g) => g.meshes.len(),
        };
        assert_eq!(scene.obstacle_count(), n + 2 * scene.dim(), "{name}");
        assert_eq!(scene.name(ObstacleId(n as u32 + 1)), Some("wall-x-min"));
    }
}

#[test]
fn gaps_are_wide_except_the_deliberate_narrow_one() {
    for (name, _) in bundled::SCENES {
        let scene = load(name);
        let f = scene.feature_sizes();
        let gap = f.min_gap.unwrap_or(f64::INFINITY);
        if *name == "three-boxes-3d" {
            assert!((gap - 0.15).abs() < 1e-9, "{name}: {f:?}");
            let pair = f.min_gap_between.unwrap();
            assert_eq!(pair, [id(&scene, "box-a"), id(&scene, "box-b")]);
            let radius = scene.robot.as_ref().unwrap()["radius"].as_f64().unwrap();
            assert!(2.0 * radius > gap, "the ball must not fit through the gap");
        } else {
            assert!(gap > f.diameter / 20.0, "{name}: {f:?}");
        }
        assert!(f.min_feature > 0.0 && f.min_feature <= f.diameter);
    }
}

#[test]
fn box_room_box_stands_on_the_floor_below_the_ceiling() {
    let scene = load("box-room-3d");
    assert!(touch(&scene, "box", "wall-z-min"));
    assert!(!touch(&scene, "box", "wall-z-max"));
    for wall in ["wall-x-min", "wall-x-max", "wall-y-min", "wall-y-max"] {
        assert!(!touch(&scene, "box", wall), "{wall}");
    }
    let Geometry::Spatial(g) = &scene.geometry else {
        panic!()
    };
    let q = &scene.queries[0];
    // Start and goal on opposite sides of the box in x.
    assert!(
        q.start[0]
            < g.meshes[0]
                .vertices
                .iter()
                .map(|v| v[0])
                .fold(f64::MAX, f64::min)
    );
    assert!(
        q.goal[0]
            > g.meshes[0]
                .vertices
                .iter()
                .map(|v| v[0])
                .fold(f64::MIN, f64::max)
    );
    let scene2 = load("box-room-2d");
    assert_eq!(scene2.dim(), 2);
    assert!(
        scene2
            .touching()
            .iter()
            .all(|p| !p.contains(&ObstacleId(1)))
    );
}

#[test]
fn two_pillars_match_the_papers_figure() {
    let scene = load("two-pillars-3d");
    assert!(touch(&scene, "pillar-tall", "wall-z-min"));
    assert!(touch(&scene, "pillar-tall", "wall-z-max"));
    assert!(touch(&scene, "pillar-short", "wall-z-min"));
    assert!(!touch(&scene, "pillar-short", "wall-z-max"));
    assert!(touch(&scene, "platform-a", "pillar-tall"));
    assert!(touch(&scene, "platform-b", "pillar-short"));
    assert!(!touch(&scene, "platform-a", "platform-b"));
    assert!(!touch(&scene, "platform-a", "pillar-short"));
    assert!(!touch(&scene, "platform-b", "pillar-tall"));
}

#[test]
fn random_polygons_are_simple_some_concave_none_touching() {
    let scene = load("random-polygons-2d");
    let Geometry::Planar(g) = &scene.geometry else {
        panic!()
    };
    assert!((6..=10).contains(&g.polygons.len()));
    let concave = g
        .polygons
        .iter()
        .filter(|p| {
            let n = p.vertices.len();
            (0..n).any(|i| {
                let (a, b, c) = (
                    p.vertices[i],
                    p.vertices[(i + 1) % n],
                    p.vertices[(i + 2) % n],
                );
                (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) < 0.0
            })
        })
        .count();
    assert!(concave >= 3, "{concave} concave");
    // No obstacle touches another obstacle or a wall: only wall-wall contacts remain.
    let n = g.polygons.len() as u32;
    assert!(
        scene.touching().iter().all(|p| p[0].0 > n),
        "{:?}",
        scene.touching()
    );
    // Each polygon's vertices are on its own boundary and no other.
    for p in &g.polygons {
        for v in &p.vertices {
            assert_eq!(g.boundaries_at(v), vec![p.id]);
            assert_eq!(g.containment(p.id, v), Containment::Boundary);
        }
    }
}

#[test]
fn maze_bars_touch_the_walls_and_each_other() {
    let scene = load("maze-2d");
    assert!(touch(&scene, "bar-1", "wall-x-min"));
    assert!(!touch(&scene, "bar-1", "wall-x-max"));
    assert!(touch(&scene, "bar-2", "wall-x-max"));
    assert!(!touch(&scene, "bar-2", "wall-x-min"));
    assert!(touch(&scene, "stub-1", "wall-y-min"));
    assert!(touch(&scene, "stub-2", "bar-2"));
    assert!(touch(&scene, "stub-3", "wall-y-max"));
    assert!(!touch(&scene, "block", "bar-2"));
}
