//! The incremental 2D cover equals a rebuild after every edit: moving, adding and removing
//! obstacles on random scenes (touching obstacles and walls included), and refuses exactly the
//! edits the scene loader would refuse.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod cover_support;

use cover_support::{Scene2, Shape2, check_structure, config, identical, scene2};
use finer_jointcover::{
    DecomposeOptions, IncrementalCover2, JointCover, UpdateError, decompose, scene::ObstacleId,
};
use proptest::prelude::*;

/// Everything of a cover that does not depend on how its cells are numbered.
fn describe(c: &JointCover) -> (Vec<String>, Vec<String>, String) {
    let round = |x: f64| format!("{:.9e}", x);
    let regions = c
        .regions
        .iter()
        .map(|r| {
            format!(
                "{} cells={} measure={} centroid=({}, {}) contractible={} split={} hole={:?} portals={}",
                r.label,
                r.cells,
                round(r.measure),
                round(r.centroid[0]),
                round(r.centroid[1]),
                r.contractible,
                r.split,
                r.hole,
                r.portals.len()
            )
        })
        .collect();
    let mut portals: Vec<String> = c
        .portals
        .iter()
        .map(|p| {
            let [a, b] = p.regions.map(|r| c.regions[r.0 as usize].label.to_string());
            format!(
                "{a}|{b} faces={} width={} centroid=({}, {})",
                p.faces.len(),
                round(p.width),
                round(p.centroid[0]),
                round(p.centroid[1])
            )
        })
        .collect();
    portals.sort();
    let rest = format!(
        "points={} cells={} free={} G_A={:?} two-cells={} obstacles={}",
        c.mesh.points.len(),
        c.mesh.cells.len(),
        round(c.free_measure),
        c.obstacle_graph.simplices,
        c.complex.cells.len(),
        c.obstacles.len()
    );
    (regions, portals, rest)
}

fn same(inc: &JointCover, fresh: &JointCover) -> Result<(), TestCaseError> {
    let (a, b) = (describe(inc), describe(fresh));
    for (x, y) in a.0.iter().zip(&b.0) {
        prop_assert_eq!(x, y, "first differing region");
    }
    prop_assert_eq!(a.0.len(), b.0.len(), "region count");
    prop_assert_eq!(a.1, b.1, "portals");
    prop_assert_eq!(a.2, b.2);
    identical(inc, fresh)
}

#[derive(Debug, Clone)]
enum Edit {
    Move(f64, [f64; 2]),
    Add([f64; 2], [f64; 2]),
    Remove(f64),
}

fn edit() -> impl Strategy<Value = Edit> {
    let d = || -0.4..0.4f64;
    prop_oneof![
        3 => (0.0..1.0f64, [d(), d()]).prop_map(|(f, dd)| Edit::Move(f, dd)),
        1 => ([0.0..7.5f64, 0.0..5.5f64], [0.2..1.0f64, 0.2..1.0f64])
            .prop_map(|(lo, size)| Edit::Add(lo, size)),
        1 => (0.0..1.0f64).prop_map(Edit::Remove),
    ]
}

fn pick(f: f64, n: usize) -> usize {
    ((f * n as f64) as usize).min(n - 1)
}

proptest! {
    #![proptest_config(config(24))]

    #[test]
    fn every_edit_gives_the_rebuilt_cover(s in scene2(), edits in prop::collection::vec(edit(), 1..5)) {
        let scene = s.scene();
        let mut inc = IncrementalCover2::new(&scene, &DecomposeOptions::default()).unwrap();
        let options = DecomposeOptions { resolution: Some(inc.resolution()) };
        same(inc.cover(), &decompose(&scene, &options).unwrap())?;
        let mut current = s.clone();
        for (k, e) in edits.iter().enumerate() {
            let n = current.obstacles.len();
            let (next, result) = match *e {
                Edit::Move(f, d) => {
                    let i = pick(f, n);
                    (current.moved(i, d), inc.move_obstacle(ObstacleId(i as u32 + 1), d))
                }
                Edit::Add(lo, size) => {
                    let hi = [lo[0] + size[0], lo[1] + size[1]];
                    let mut t = current.clone();
                    t.obstacles.push(Shape2::Box { min: lo, max: hi });
                    let v = [lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]];
                    let r = inc.add_obstacle(&format!("added-{k}"), &v).map(|id| {
                        assert_eq!(id, ObstacleId(n as u32 + 1));
                    });
                    (t, r)
                }
                Edit::Remove(f) => {
                    if n == 1 {
                        continue;
                    }
                    let i = pick(f, n);
                    let mut t = current.clone();
                    t.obstacles.remove(i);
                    (t, inc.remove_obstacle(ObstacleId(i as u32 + 1)))
                }
            };
            let loaded = finer_jointcover::scene::Scene::from_json_str(&next.json(), None);
            match (result, loaded) {
                (Ok(()), Ok(scene)) => {
                    let fresh = decompose(&scene, &options).unwrap();
                    same(inc.cover(), &fresh)
                        .map_err(|e| TestCaseError::fail(format!("after edit {k} {e:?}: {e}\n{}", next.json())))?;
                    check_structure(inc.cover(), 1e-9);
                    current = next;
                }
                (Err(UpdateError::Rejected(_)), Err(_)) => {}
                (r, l) => prop_assert!(false, "edit {:?}: incremental {:?}, loader {:?}", e, r.err(), l.err()),
            }
        }
    }
}

/// The update is local: moving one box among many re-samples it alone and touches a few
/// dozen triangles.
#[test]
fn a_small_move_touches_little() {
    let mut obstacles = Vec::new();
    for i in 0..6 {
        for j in 0..4 {
            let (x, y) = (1.0 + 2.0 * i as f64, 1.0 + 2.0 * j as f64);
            obstacles.push(Shape2::Box {
                min: [x, y],
                max: [x + 1.0, y + 0.8],
            });
        }
    }
    let s = Scene2 {
        size: [13.0, 9.0],
        walls: "split",
        obstacles,
    };
    let mut inc = IncrementalCover2::new(&s.scene(), &DecomposeOptions::default()).unwrap();
    let total = inc.cover().mesh.cells.len();
    inc.move_obstacle(ObstacleId(8), [0.1, 0.05]).unwrap();
    let stats = inc.last_update().clone();
    assert_eq!(stats.affected, vec![ObstacleId(8)]);
    assert!(!stats.resampled_everything);
    assert!(
        stats.triangles_changed * 10 < total,
        "{} of {total}",
        stats.triangles_changed
    );
    let options = DecomposeOptions {
        resolution: Some(inc.resolution()),
    };
    let fresh = decompose(&s.moved(7, [0.1, 0.05]).scene(), &options).unwrap();
    assert_eq!(describe(inc.cover()), describe(&fresh));
    identical(inc.cover(), &fresh).unwrap();
    // Refused edits leave the cover alone.
    let before = describe(inc.cover());
    assert!(
        matches!(inc.move_obstacle(ObstacleId(8), [2.0, 0.0]), Err(UpdateError::Rejected(m)) if m.contains("overlap"))
    );
    assert!(
        matches!(inc.move_obstacle(ObstacleId(1), [-5.0, 0.0]), Err(UpdateError::Rejected(m)) if m.contains("outside"))
    );
    assert!(matches!(
        inc.move_obstacle(ObstacleId(25), [0.0, 0.0]),
        Err(UpdateError::UnknownObstacle(25))
    ));
    assert!(
        matches!(inc.add_obstacle("o1", &[[0.1, 0.1], [0.5, 0.1], [0.5, 0.5]]), Err(UpdateError::Rejected(m)) if m.contains("already"))
    );
    assert_eq!(describe(inc.cover()), before);
}

#[path = "../benches/common/mod.rs"]
mod generated;

/// The scene file of a 2D geometry (walls split, the default).
fn scene_json(plane: &finer_jointcover::scene::Planar) -> String {
    let obstacles: Vec<String> = plane
        .polygons
        .iter()
        .map(|p| {
            let v: Vec<String> = p
                .vertices
                .iter()
                .map(|q| format!("[{:?}, {:?}]", q[0], q[1]))
                .collect();
            format!(r#"{{"name": "{}", "polygon": [{}]}}"#, p.name, v.join(", "))
        })
        .collect();
    let (lo, hi) = (plane.bounds.min, plane.bounds.max);
    format!(
        r#"{{"format": "finer-scene/1", "dim": 2, "bounds": {{"min": [{:?}, {:?}], "max": [{:?}, {:?}]}}, "obstacles": [{}]}}"#,
        lo[0],
        lo[1],
        hi[0],
        hi[1],
        obstacles.join(", ")
    )
}

/// One edit of an incremental cover.
type EditFn = Box<dyn Fn(&mut IncrementalCover2) -> Result<(), UpdateError>>;

/// On a scene of 100 polygons the edits' windows are a small part of the numbering (unlike
/// the random scenes above): moves there and back, a move that changes the sample count,
/// removing and adding, each compared with a rebuild bit for bit.
#[test]
fn edits_in_a_larger_scene_give_the_rebuilt_cover() {
    let scene =
        finer_jointcover::scene::Scene::from_json_str(&generated::polygons_2d(10), None).unwrap();
    let mut inc = IncrementalCover2::new(&scene, &DecomposeOptions::default()).unwrap();
    let options = DecomposeOptions {
        resolution: Some(inc.resolution()),
    };
    let square = [[2.96, 2.96], [3.04, 2.96], [3.04, 3.04], [2.96, 3.04]];
    let edits: Vec<EditFn> = vec![
        Box::new(|c| c.move_obstacle(ObstacleId(45), [0.03, 0.02])),
        Box::new(|c| c.move_obstacle(ObstacleId(45), [-0.03, -0.02])),
        Box::new(|c| c.move_obstacle(ObstacleId(12), [0.05, -0.04])),
        Box::new(|c| c.move_obstacle(ObstacleId(88), [-0.07, 0.06])),
        Box::new(|c| c.remove_obstacle(ObstacleId(30))),
        Box::new(move |c| c.add_obstacle("square", &square).map(|_| ())),
        Box::new(|c| c.move_obstacle(ObstacleId(100), [0.01, 0.0])),
    ];
    // Segments across the scene, walked before and after every edit with the walk index built
    // before the edit (so a stale index must not survive it), and after it both without and
    // with a new index.
    let segments: Vec<([f64; 2], [f64; 2])> = (0..40)
        .map(|i| {
            let t = i as f64 / 40.0;
            ([0.05 + 9.0 * t, 0.05], [9.9 - 9.0 * t, 9.9 * t + 0.05])
        })
        .collect();
    let walks = |c: &finer_jointcover::JointCover| -> Vec<_> {
        segments
            .iter()
            .map(|(p, q)| c.trace(p, q, 0).map_err(|e| e.to_string()))
            .collect()
    };
    for (k, e) in edits.iter().enumerate() {
        inc.cover().prepare_walks();
        let _ = walks(inc.cover());
        e(&mut inc).unwrap_or_else(|err| panic!("edit {k}: {err}"));
        let scene =
            finer_jointcover::scene::Scene::from_json_str(&scene_json(inc.plane()), None).unwrap();
        let fresh = decompose(&scene, &options).unwrap();
        identical(inc.cover(), &fresh).unwrap_or_else(|err| panic!("after edit {k}: {err}"));
        let expected = walks(&fresh);
        assert_eq!(walks(inc.cover()), expected, "walks after edit {k}");
        inc.cover().prepare_walks();
        assert_eq!(walks(inc.cover()), expected, "indexed walks after edit {k}");
        fresh.prepare_walks();
        assert_eq!(walks(&fresh), expected, "indexed walks of the rebuild {k}");
        let total = fresh.mesh.cells.len();
        assert!(
            inc.last_update().triangles_changed * 10 < total,
            "edit {k} changed {} of {total} triangles",
            inc.last_update().triangles_changed
        );
    }
}
