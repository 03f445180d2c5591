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
