//! Editing a validated 2D scene one obstacle at a time: move, add or remove a polygon, with the
//! same checks the scene loader makes (simple, inside the bounds, not overlapping another
//! obstacle) and the touching relation brought up to date.
//!
//! Obstacle ids follow file order, so adding an obstacle appends it (the walls' ids move up by
//! one) and removing one shifts every later id down by one. Both renumberings keep the order of
//! ids, so sorted adjacency sets stay sorted and keep their relative order.

use std::collections::BTreeSet;

use super::build::{outside, simple_polygon, touches_side};
use super::poly2::polygon_relation;
use super::sweep::Aabb;
use super::{ObstacleId, PairRelation, Planar, Polygon, ShapeKind};

/// One edit of a 2D scene.
#[derive(Debug, Clone)]
pub(crate) enum PolygonEdit {
    /// Translate polygon `index` (0-based, so id `index + 1`) by `delta`.
    Move {
        /// The polygon's index.
        index: usize,
        /// The translation.
        delta: [f64; 2],
    },
    /// Append a polygon obstacle.
    Add {
        /// Its name (must be new).
        name: String,
        /// Its vertices, either orientation.
        vertices: Vec<[f64; 2]>,
    },
    /// Remove polygon `index`.
    Remove {
        /// The polygon's index.
        index: usize,
    },
}

impl PolygonEdit {
    /// The id an obstacle of the scene before the edit has after it (`None`: removed).
    /// `polygons` is the number of polygons before the edit.
    pub(crate) fn renumber(&self, id: ObstacleId, polygons: usize) -> Option<ObstacleId> {
        match *self {
            PolygonEdit::Move { .. } => Some(id),
            PolygonEdit::Add { .. } => Some(if id.0 as usize > polygons {
                ObstacleId(id.0 + 1)
            } else {
                id
            }),
            PolygonEdit::Remove { index } => {
                let removed = index as u32 + 1;
                match id.0.cmp(&removed) {
                    std::cmp::Ordering::Less => Some(id),
                    std::cmp::Ordering::Equal => None,
                    std::cmp::Ordering::Greater => Some(ObstacleId(id.0 - 1)),
                }
            }
        }
    }

    /// The inverse of [`Self::renumber`]: the id before the edit of obstacle `id` after it
    /// (`None` for an added obstacle).
    pub(crate) fn original_id(&self, id: ObstacleId, polygons: usize) -> Option<ObstacleId> {
        match *self {
            PolygonEdit::Move { .. } => Some(id),
            PolygonEdit::Add { .. } => match (id.0 as usize).cmp(&(polygons + 1)) {
                std::cmp::Ordering::Less => Some(id),
                std::cmp::Ordering::Equal => None,
                std::cmp::Ordering::Greater => Some(ObstacleId(id.0 - 1)),
            },
            PolygonEdit::Remove { index } => Some(if id.0 > index as u32 {
                ObstacleId(id.0 + 1)
            } else {
                id
            }),
        }
    }
}

/// The scene after `edit`, or why the edit is refused (a message naming the obstacle and the
/// problem). Also returns the id of the obstacle the edit placed (move and add).
pub(crate) fn apply_edit(
    plane: &Planar,
    edit: &PolygonEdit,
) -> Result<(Planar, Option<ObstacleId>), String> {
    let n = plane.polygons.len();
    let mut polygons = plane.polygons.clone();
    let placed_index = match edit {
        PolygonEdit::Move { index, delta } => {
            let p = polygons
                .get_mut(*index)
                .ok_or_else(|| format!("there is no obstacle with index {index}"))?;
            if !delta.iter().all(|x| x.is_finite()) {
                return Err(format!(
                    "obstacle \"{}\": the translation ({}, {}) is not finite",
                    p.name, delta[0], delta[1]
                ));
            }
            for v in &mut p.vertices {
                *v = [v[0] + delta[0], v[1] + delta[1]];
            }
            Some(*index)
        }
        PolygonEdit::Add { name, vertices } => {
            if plane.polygons.iter().any(|p| &p.name == name)
                || plane.walls.iter().any(|w| &w.name == name)
            {
                return Err(format!("obstacle \"{name}\": the name is already used"));
            }
            polygons.push(Polygon {
                id: ObstacleId(n as u32 + 1),
                name: name.clone(),
                shape: ShapeKind::Polygon,
                vertices: vertices.clone(),
            });
            Some(n)
        }
        PolygonEdit::Remove { index } => {
            if *index >= n {
                return Err(format!("there is no obstacle with index {index}"));
            }
            polygons.remove(*index);
            None
        }
    };
    for (i, p) in polygons.iter_mut().enumerate() {
        p.id = ObstacleId(i as u32 + 1);
    }
    if let Some(i) = placed_index {
        check_polygon(&mut polygons[i], &plane.bounds)?;
    }
    let walls: Vec<_> = plane
        .walls
        .iter()
        .map(|w| {
            let mut w = w.clone();
            w.id = edit.renumber(w.id, n).unwrap_or(w.id);
            w
        })
        .collect();
    // Old contacts not involving the edited obstacle, renumbered; then the placed one's.
    let edited_old = match edit {
        PolygonEdit::Move { index, .. } | PolygonEdit::Remove { index } => {
            Some(ObstacleId(*index as u32 + 1))
        }
        PolygonEdit::Add { .. } => None,
    };
    let mut touching: BTreeSet<[ObstacleId; 2]> = plane
        .touching
        .iter()
        .filter(|pair| Some(pair[0]) != edited_old && Some(pair[1]) != edited_old)
        .filter_map(|&[a, b]| Some([edit.renumber(a, n)?, edit.renumber(b, n)?]))
        .collect();
    let placed = placed_index.map(|i| polygons[i].id);
    if let Some(i) = placed_index {
        let p = &polygons[i];
        let bp = Aabb::of_points(&p.vertices);
        for (j, q) in polygons.iter().enumerate() {
            if j == i || !bp.intersects(&Aabb::of_points(&q.vertices)) {
                continue;
            }
            match polygon_relation(&p.vertices, &q.vertices) {
                PairRelation::Disjoint => {}
                PairRelation::Touching => {
                    touching.insert([p.id.min(q.id), p.id.max(q.id)]);
                }
                PairRelation::Overlapping => {
                    return Err(format!(
                        "obstacle \"{}\" would overlap obstacle \"{}\"",
                        p.name, q.name
                    ));
                }
            }
        }
        for w in &walls {
            if touches_side(&p.vertices, &plane.bounds, w.side) {
                touching.insert([p.id.min(w.id), p.id.max(w.id)]);
            }
        }
    }
    Ok((
        Planar::new(
            plane.bounds,
            polygons,
            walls,
            touching.into_iter().collect(),
        ),
        placed,
    ))
}

/// [`apply_edit`] of a move, in place: the same checks and the same resulting scene, without
/// copying the other obstacles or rebuilding the grid. Returns the moved obstacle's id; a
/// refused move leaves `plane` unchanged.
pub(crate) fn move_in_place(
    plane: &mut Planar,
    index: usize,
    delta: [f64; 2],
) -> Result<ObstacleId, String> {
    let Some(old) = plane.polygons.get(index) else {
        return Err(format!("there is no obstacle with index {index}"));
    };
    if !delta.iter().all(|x| x.is_finite()) {
        return Err(format!(
            "obstacle \"{}\": the translation ({}, {}) is not finite",
            old.name, delta[0], delta[1]
        ));
    }
    let mut p = Polygon {
        id: old.id,
        name: old.name.clone(),
        shape: old.shape,
        vertices: old
            .vertices
            .iter()
            .map(|v| [v[0] + delta[0], v[1] + delta[1]])
            .collect(),
    };
    check_polygon(&mut p, &plane.bounds)?;
    let bp = Aabb::of_points(&p.vertices);
    let mut contacts: Vec<[ObstacleId; 2]> = Vec::new();
    for j in plane.grid.in_box(&bp) {
        let (j, q) = (j as usize, &plane.polygons[j as usize]);
        if j == index || !bp.intersects(&plane.boxes[j]) {
            continue;
        }
        match polygon_relation(&p.vertices, &q.vertices) {
            PairRelation::Disjoint => {}
            PairRelation::Touching => contacts.push([p.id.min(q.id), p.id.max(q.id)]),
            PairRelation::Overlapping => {
                return Err(format!(
                    "obstacle \"{}\" would overlap obstacle \"{}\"",
                    p.name, q.name
                ));
            }
        }
    }
    for w in &plane.walls {
        if touches_side(&p.vertices, &plane.bounds, w.side) {
            contacts.push([p.id.min(w.id), p.id.max(w.id)]);
        }
    }
    let id = p.id;
    plane.touching.retain(|pair| pair[0] != id && pair[1] != id);
    plane.touching.extend(contacts);
    plane.touching.sort_unstable();
    plane.touching.dedup();
    let from = plane.boxes[index];
    plane.grid.reposition(index as u32, &from, &bp);
    plane.boxes[index] = bp;
    plane.polygons[index] = p;
    Ok(id)
}

/// The loader's checks for one polygon (finite, simple, inside the bounds), with its
/// messages; made counter-clockwise.
fn check_polygon(p: &mut Polygon, bounds: &Aabb<2>) -> Result<(), String> {
    let what = format!("obstacle \"{}\"", p.name);
    p.vertices = simple_polygon(&p.vertices, &what).map_err(|(_, message)| message)?;
    match outside(&p.vertices, bounds) {
        Some(problem) => Err(format!("{what}: {problem}")),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Geometry, Scene};

    fn plane() -> Planar {
        let text = r#"{"format": "finer-scene/1", "dim": 2, "bounds": {"min": [0, 0], "max": [10, 6]},
            "walls": "split", "obstacles": [
              {"name": "a", "box": {"min": [1, 1], "max": [2, 2]}},
              {"name": "b", "box": {"min": [2, 1], "max": [3, 2]}},
              {"name": "c", "polygon": [[5, 1], [7, 1], [6, 3]]},
              {"name": "d", "box": {"min": [8, 0], "max": [9, 1]}}],
            "robot": {"kind": "point"}}"#;
        match Scene::from_json_str(text, None).map(|s| s.geometry) {
            Ok(Geometry::Planar(p)) => p,
            other => panic!("{other:?}"),
        }
    }

    /// Moving in place gives the scene `apply_edit` gives, grid included, and refuses the
    /// same moves with the same messages.
    #[test]
    fn move_in_place_matches_apply_edit() {
        for (index, delta) in [
            (0, [0.0, 2.0]),   // a leaves b
            (0, [-1.0, 0.0]),  // a touches the wall x = 0 and leaves b
            (2, [-2.0, -1.0]), // c touches b's corner and the floor
            (3, [0.5, 4.0]),   // d leaves the floor
            (1, [-0.5, 0.0]),  // b overlaps a
            (2, [6.0, 0.0]),   // c leaves the box
            (0, [f64::NAN, 0.0]),
        ] {
            let old = plane();
            let expected = apply_edit(&old, &PolygonEdit::Move { index, delta });
            let mut moved = plane();
            let got = move_in_place(&mut moved, index, delta);
            match (expected, got) {
                (Ok((p, placed)), Ok(id)) => {
                    assert_eq!(placed, Some(id));
                    assert_eq!(p.polygons, moved.polygons);
                    assert_eq!(p.touching, moved.touching, "{index} {delta:?}");
                    assert_eq!(p.boxes, moved.boxes);
                    assert_eq!(p.grid, moved.grid);
                }
                (Err(a), Err(b)) => {
                    assert_eq!(a, b);
                    assert_eq!(moved.polygons, old.polygons, "refused moves change nothing");
                    assert_eq!(moved.grid, old.grid);
                }
                (a, b) => panic!("{index} {delta:?}: {:?} vs {:?}", a.map(|x| x.1), b),
            }
        }
    }
}
