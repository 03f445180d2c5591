//! The incremental 3D cover equals a rebuild after every edit — moving, adding and removing
//! boxes in random rooms (walls split, single and none; boxes on the floor, against the walls
//! and touching each other) — bit for bit, and refuses edits that change the room.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod cover_support;

use cover_support::{CELL3, config, identical, report_without_time, scene3_with};
use finer_jointcover::scene::{ObstacleId, Scene};
use finer_jointcover::{
    CoverError, DecomposeOptions, IncrementalCover3, UpdateError, UpdateStats3, decompose,
};
use proptest::prelude::*;

/// A room of named boxes (names stay with their boxes across edits).
#[derive(Debug, Clone)]
struct Room {
    size: [f64; 3],
    walls: &'static str,
    boxes: Vec<(String, [f64; 3], [f64; 3])>,
}

impl Room {
    fn json(&self) -> String {
        let obstacles: Vec<String> = self
            .boxes
            .iter()
            .map(|(name, lo, hi)| {
                format!(
                    r#"{{"name": "{name}", "box": {{"min": [{:?}, {:?}, {:?}], "max": [{:?}, {:?}, {:?}]}}}}"#,
                    lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]
                )
            })
            .collect();
        format!(
            r#"{{"format": "finer-scene/1", "dim": 3, "bounds": {{"min": [0, 0, 0], "max": [{:?}, {:?}, {:?}]}},
               "walls": "{}", "obstacles": [{}]}}"#,
            self.size[0],
            self.size[1],
            self.size[2],
            self.walls,
            obstacles.join(",\n")
        )
    }

    fn scene(&self) -> Result<Scene, String> {
        Scene::from_json_str(&self.json(), None).map_err(|e| e.to_string())
    }
}

#[derive(Debug, Clone)]
enum Edit {
    /// Move box (index picked from the fraction) by a delta.
    Move(f64, [f64; 3]),
    /// Add a box in a grid cell with margins.
    Add(usize, [f64; 3]),
    /// Remove box (index picked from the fraction).
    Remove(f64),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        3 => (0.0..1.0f64, [-0.3..0.3f64, -0.3..0.3f64, -0.2..0.2f64]).prop_map(|(f, d)| Edit::Move(f, d)),
        1 => (0..8usize, [0.25..0.6f64, 0.25..0.6f64, 0.2..0.5f64]).prop_map(|(c, m)| Edit::Add(c, m)),
        1 => (0.0..1.0f64).prop_map(Edit::Remove),
    ]
}

fn pick(f: f64, n: usize) -> usize {
    ((f * n as f64) as usize).min(n.saturating_sub(1))
}

/// The room after `e`, or `None` when the edit does not apply (nothing to move or remove).
fn apply(room: &Room, e: &Edit, serial: usize) -> Option<Room> {
    let mut next = room.clone();
    match *e {
        Edit::Move(f, d) => {
            if room.boxes.is_empty() {
                return None;
            }
            let b = &mut next.boxes[pick(f, room.boxes.len())];
            for k in 0..3 {
                b.1[k] += d[k];
                b.2[k] += d[k];
            }
        }
        Edit::Add(cell, m) => {
            let c = [cell % 2, (cell / 2) % 2, cell / 4];
            let lo: [f64; 3] = std::array::from_fn(|k| c[k] as f64 * CELL3[k] + m[k]);
            let hi: [f64; 3] = std::array::from_fn(|k| (c[k] + 1) as f64 * CELL3[k] - m[k]);
            next.boxes.push((format!("added{serial}"), lo, hi));
        }
        Edit::Remove(f) => {
            if room.boxes.is_empty() {
                return None;
            }
            next.boxes.remove(pick(f, room.boxes.len()));
        }
    }
    Some(next)
}

const H: f64 = 0.3;

fn options() -> DecomposeOptions {
    DecomposeOptions {
        resolution: Some(H),
    }
}

/// Updates `inc` to `scene` and checks the result against a rebuild at `options`: the same
/// cover and refinement rounds, reached without falling back to a rebuild. Returns what the
/// update did, or `None` when the rebuild fails because refinement runs out of rounds (two
/// faces a hair apart) and the update fails the same way.
fn update_and_compare(
    inc: &mut IncrementalCover3,
    scene: &Scene,
    options: &DecomposeOptions,
) -> Result<Option<UpdateStats3>, TestCaseError> {
    let incomplete = |e: &CoverError| matches!(e, CoverError::RefinementIncomplete { .. });
    if let Err(e) = decompose(scene, options)
        && incomplete(&e)
    {
        let before = report_without_time(inc.cover());
        let err = inc.update(scene);
        prop_assert!(
            matches!(&err, Err(UpdateError::Cover(e)) if incomplete(e)),
            "a rebuild ran out of rounds, the update gave {err:?}"
        );
        prop_assert_eq!(
            before,
            report_without_time(inc.cover()),
            "a failed update changed the cover"
        );
        return Ok(None);
    }
    inc.update(scene)
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    let stats = inc.last_update().clone();
    prop_assert!(!stats.rebuilt, "the update fell back to a rebuild");
    let fresh = decompose(scene, options).map_err(|e| TestCaseError::fail(e.to_string()))?;
    identical(inc.cover(), &fresh)?;
    prop_assert_eq!(
        inc.cover().stats.refinement_rounds,
        fresh.stats.refinement_rounds
    );
    Ok(Some(stats))
}

proptest! {
    #![proptest_config(config(12))]

    #[test]
    fn every_edit_gives_the_rebuilt_cover(
        s in scene3_with(true),
        edits in prop::collection::vec(edit(), 1..4),
    ) {
        let mut room = Room {
            size: s.size,
            walls: s.walls,
            boxes: s
                .boxes
                .iter()
                .enumerate()
                .map(|(i, (lo, hi))| (format!("b{}", i + 1), *lo, *hi))
                .collect(),
        };
        let mut inc = IncrementalCover3::new(&room.scene().unwrap(), &options()).unwrap();
        for (serial, e) in edits.iter().enumerate() {
            let Some(next) = apply(&room, e, serial) else { continue };
            // Edits the loader refuses (overlap, outside the bounds) are not updates.
            let Ok(scene) = next.scene() else { continue };
            if update_and_compare(&mut inc, &scene, &options())?.is_none() {
                break;
            }
            room = next;
        }
    }
}

/// Two pillars and a platform: a move that changes how the platform's sheet meets a pillar,
/// then a removal (renumbering the walls) and an addition, each equal to a rebuild; a move
/// replays only a small part of the refinement. The move's local tetrahedralization has to be
/// widened, and takes balls that reach beyond its points as empty of the points outside: both
/// ways it extends are compared with a rebuild here.
#[test]
fn edits_of_a_room_with_pillars_give_the_rebuilt_cover() {
    let mut room = Room {
        size: [6.0, 4.0, 3.0],
        walls: "split",
        boxes: vec![
            ("pillar-a".into(), [1.0, 1.0, 0.0], [1.6, 1.6, 3.0]),
            ("pillar-b".into(), [4.0, 2.0, 0.0], [4.6, 2.6, 2.2]),
            ("platform".into(), [2.0, 0.5, 1.0], [3.4, 1.5, 1.3]),
        ],
    };
    let mut inc = IncrementalCover3::new(&room.scene().unwrap(), &options()).unwrap();
    let total = inc.cover().stats.points;
    let steps = [
        Edit::Move(0.9, [0.35, 0.6, 0.2]),
        Edit::Remove(0.0),
        Edit::Add(1, [0.3, 0.3, 0.3]),
    ];
    for (serial, e) in steps.iter().enumerate() {
        room = apply(&room, e, serial).unwrap();
        let scene = room.scene().unwrap();
        let stats = update_and_compare(&mut inc, &scene, &options())
            .unwrap()
            .expect("the rebuild succeeds");
        if serial == 0 {
            assert_eq!(stats.changed, vec![ObstacleId(3)]);
            assert!(
                stats.reach_widenings > 0 && stats.balls_beyond_reach > 0,
                "{stats:?}"
            );
            assert!(
                stats.points_removed + stats.points_inserted < total / 2,
                "a move changed {} + {} of {total} points",
                stats.points_removed,
                stats.points_inserted
            );
        }
    }
}

/// Obstacles listed in another order (their ids permuted) with one of them moved, then a
/// box touching another one moved along it: each equal to a rebuild (owner lists stay
/// sorted; regions whose cells stay but whose adjacency set changes are not taken over).
#[test]
fn reordered_and_touching_edits_give_the_rebuilt_cover() {
    let mut room = Room {
        size: [5.0, 4.0, 3.0],
        walls: "split",
        boxes: vec![
            ("a".into(), [0.5, 0.5, 0.0], [1.5, 1.5, 1.0]),
            ("b".into(), [1.5, 0.5, 0.0], [2.5, 1.2, 0.8]),
            ("c".into(), [3.0, 2.0, 0.5], [4.0, 3.0, 1.5]),
        ],
    };
    let mut inc = IncrementalCover3::new(&room.scene().unwrap(), &options()).unwrap();
    // "c" (now first) moves; the contact of "a" and "b", far from it, swaps its owners' ids.
    room.boxes.reverse();
    room = apply(&room, &Edit::Move(0.0, [0.0, 0.1, 0.0]), 0).unwrap();
    let stats = update_and_compare(&mut inc, &room.scene().unwrap(), &options())
        .unwrap()
        .expect("the rebuild succeeds");
    assert!(!stats.changed.is_empty());
    // "a" (now last) slides along "b", still touching it.
    room = apply(&room, &Edit::Move(0.99, [0.0, 0.0, 0.1]), 1).unwrap();
    update_and_compare(&mut inc, &room.scene().unwrap(), &options())
        .unwrap()
        .expect("the rebuild succeeds");
}

#[test]
fn an_edit_of_the_room_itself_is_refused_and_changes_nothing() {
    let room = Room {
        size: [4.0, 4.0, 3.0],
        walls: "split",
        boxes: vec![("b".into(), [1.0, 1.0, 0.0], [2.0, 2.0, 1.0])],
    };
    let mut inc = IncrementalCover3::new(&room.scene().unwrap(), &options()).unwrap();
    let before = inc.cover().mesh.cells.clone();
    let mut bigger = room.clone();
    bigger.size = [5.0, 4.0, 3.0];
    assert!(matches!(
        inc.update(&bigger.scene().unwrap()),
        Err(UpdateError::Rejected(_))
    ));
    let mut other_walls = room.clone();
    other_walls.walls = "single";
    assert!(matches!(
        inc.update(&other_walls.scene().unwrap()),
        Err(UpdateError::Rejected(_))
    ));
    assert_eq!(inc.cover().mesh.cells, before);
    let planar = Scene::from_json_str(
        r#"{"format": "finer-scene/1", "dim": 2, "bounds": {"min": [0, 0], "max": [4, 4]},
            "walls": "split", "obstacles": [{"name": "p", "box": {"min": [1, 1], "max": [2, 2]}}]}"#,
        None,
    )
    .unwrap();
    assert!(matches!(inc.update(&planar), Err(UpdateError::NotSpatial)));
    assert!(matches!(
        IncrementalCover3::new(&planar, &options()),
        Err(UpdateError::NotSpatial)
    ));
}

/// A room large against the edit (sixteen boxes on a 4 × 4 grid): the refinement is replayed
/// on a tetrahedralization of part of the room only for a move, and moves and a removal give
/// the rebuilt cover.
#[test]
fn edits_in_a_large_room_are_replayed_locally() {
    let mut boxes = Vec::new();
    for i in 0..4 {
        for j in 0..4 {
            let (x, y) = (1.5 * i as f64, 1.5 * j as f64);
            boxes.push((
                format!("box-{i}-{j}"),
                [x + 0.35, y + 0.3, 0.0],
                [x + 1.1 + 0.02 * i as f64, y + 1.15, 0.9 + 0.05 * j as f64],
            ));
        }
    }
    let mut room = Room {
        size: [6.0, 6.0, 1.5],
        walls: "split",
        boxes,
    };
    let fine = DecomposeOptions {
        resolution: Some(0.15),
    };
    let mut inc = IncrementalCover3::new(&room.scene().unwrap(), &fine).unwrap();
    let total = inc.cover().stats.points;
    let steps = [
        Edit::Move(0.3, [0.1, -0.1, 0.2]),
        Edit::Remove(0.6),
        Edit::Move(0.0, [0.0, 0.15, 0.0]),
    ];
    for (serial, e) in steps.iter().enumerate() {
        room = apply(&room, e, serial).unwrap();
        let scene = room.scene().unwrap();
        let stats = update_and_compare(&mut inc, &scene, &fine)
            .unwrap()
            .expect("the rebuild succeeds");
        // A move stays local (summed over attempts, below the room's point count: no attempt
        // took the whole room); a removal leaves a hole whose big empty balls may need it all.
        assert!(
            matches!(e, Edit::Remove(_)) || stats.local_points < total,
            "step {serial} tetrahedralized {} points again, of {total}",
            stats.local_points
        );
    }
}

/// Obstacles that are not boxes (a concave prism, an octahedron given as a mesh) moved, removed
/// and added back: each update equals a rebuild.
#[test]
fn edits_of_prisms_and_meshes_give_the_rebuilt_cover() {
    let scene = |prism_dx: f64, with_mesh: bool| {
        let prism = format!(
            r#"{{"name": "ell", "prism": {{"polygon": [[{a}, 0.5], [{b}, 0.5], [{b}, 1.2], [{c}, 1.2], [{c}, 2.5], [{a}, 2.5]], "z": [0.0, 1.4]}}}}"#,
            a = 0.6 + prism_dx,
            b = 2.0 + prism_dx,
            c = 1.2 + prism_dx
        );
        let mesh = r#"{"name": "gem", "mesh": {"vertices": [[3.0, 2.0, 1.0], [3.6, 2.0, 1.0], [3.3, 2.6, 1.0], [3.3, 1.4, 1.0], [3.3, 2.0, 1.6], [3.3, 2.0, 0.4]],
            "triangles": [[0, 3, 4], [3, 1, 4], [1, 2, 4], [2, 0, 4], [3, 0, 5], [1, 3, 5], [2, 1, 5], [0, 2, 5]]}}"#;
        let obstacles = if with_mesh {
            format!("{prism},\n{mesh}")
        } else {
            prism
        };
        Scene::from_json_str(
            &format!(
                r#"{{"format": "finer-scene/1", "dim": 3, "bounds": {{"min": [0, 0, 0], "max": [4.5, 3.5, 2.0]}},
                   "walls": "split", "obstacles": [{obstacles}]}}"#
            ),
            None,
        )
        .unwrap()
    };
    let opts = DecomposeOptions {
        resolution: Some(0.25),
    };
    let mut inc = IncrementalCover3::new(&scene(0.0, true), &opts).unwrap();
    for (dx, with_mesh) in [(0.15, true), (0.15, false), (-0.1, true)] {
        let edited = scene(dx, with_mesh);
        let stats = update_and_compare(&mut inc, &edited, &opts)
            .unwrap()
            .expect("the rebuild succeeds");
        assert!(stats.points_removed + stats.points_inserted > 0);
    }
}

/// An update to a scene a rebuild cannot refine (a step of 1e-6 between two stacked boxes'
/// sides at `h = 0.6`) fails like the rebuild and leaves the cover as it was; the next update
/// rebuilds and equals a rebuild. (19 s in release, most of it the failing update's replay of
/// 64 rounds; boxes half as wide as the random scenes' case, which took 51 s.)
#[test]
fn a_failed_update_keeps_the_cover_and_the_next_one_rebuilds() {
    let room = |upper_y: f64| Room {
        size: [4.0, 4.0, 3.0],
        walls: "split",
        boxes: vec![
            ("upper".into(), [0.0, upper_y, 1.5], [1.0, 3.75, 3.0]),
            (
                "lower".into(),
                [0.0, 2.404_855_747_440_141_7, 0.0],
                [0.9, 4.0, 1.5],
            ),
        ],
    };
    let opts = DecomposeOptions {
        resolution: Some(0.6),
    };
    let mut inc = IncrementalCover3::new(&room(2.2).scene().unwrap(), &opts).unwrap();
    let before = report_without_time(inc.cover());
    let failing = room(2.404_854_747_440_141_7).scene().unwrap();
    match inc.update(&failing) {
        Err(UpdateError::Cover(CoverError::RefinementIncomplete { .. })) => {}
        other => panic!("expected RefinementIncomplete, got {other:?}"),
    }
    assert_eq!(before, report_without_time(inc.cover()));
    let good = room(2.0).scene().unwrap();
    inc.update(&good).unwrap();
    assert!(
        inc.last_update().rebuilt,
        "the update after a failure rebuilds"
    );
    identical(inc.cover(), &decompose(&good, &opts).unwrap()).unwrap();
}
