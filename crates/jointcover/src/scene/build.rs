//! From a parsed file to a validated [`Scene`]: shapes to uniform geometry, every check of
//! `SCENE_FORMAT.md`, walls, and the touching relation.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use finer_triangulate::predicates::{CoordinateProblem, check_coordinate};

use super::format::{self, ObstacleSpec, ParsedScene};
use super::mesh3::{self, MeshView, P3, triangle_boxes};
use super::meshfile::read_mesh_file;
use super::planar::{Planar, Polygon, WallSegment};
use super::poly2::{self, P2, PolygonProblem};
use super::shapes::{box_mesh, compact, counter_clockwise, merge_vertices, prism_mesh, rectangle};
use super::spatial::{Mesh, Spatial, WallRect};
use super::sweep::{Aabb, sweep_pairs};
use super::{
    Geometry, ObstacleId, PairRelation, ProblemKind, Query, Scene, SceneError, ShapeKind, Side,
    WallsMode,
};

/// An obstacle's shape in uniform form.
enum Shape {
    Polygon(Vec<P2>, ShapeKind),
    Mesh(Vec<P3>, Vec<[u32; 3]>, ShapeKind),
}

type Problem = (ProblemKind, String);

fn number_problem(x: f64) -> Option<String> {
    match check_coordinate(x) {
        Ok(()) => None,
        Err(CoordinateProblem::NotFinite) => Some(format!("{x} is not a finite number")),
        Err(CoordinateProblem::OutOfRange) => Some(format!(
            "{x} is outside the range the exact predicates handle (0, or magnitudes from 2^-140 to 2^140)"
        )),
    }
}

fn check_numbers<'a>(what: &str, values: impl IntoIterator<Item = &'a f64>) -> Result<(), Problem> {
    for x in values {
        if let Some(m) = number_problem(*x) {
            return Err((ProblemKind::BadNumber, format!("{what}: {m}")));
        }
    }
    Ok(())
}

fn fmt_point(p: &[f64]) -> String {
    let parts: Vec<String> = p.iter().map(|x| format!("{x}")).collect();
    format!("[{}]", parts.join(", "))
}

const AXES: [&str; 3] = ["x", "y", "z"];

pub(super) fn simple_polygon(vertices: &[[f64; 2]], what: &str) -> Result<Vec<P2>, Problem> {
    check_numbers(&format!("{what} coordinate"), vertices.iter().flatten())?;
    let n = vertices.len();
    match poly2::check_simple(vertices) {
        Ok(()) => Ok(counter_clockwise(vertices.to_vec())),
        Err(PolygonProblem::TooFew(n)) => Err((
            ProblemKind::TooFewVertices,
            format!("{what} needs at least 3 vertices, this one has {n}"),
        )),
        Err(PolygonProblem::Repeated(i, 0)) => Err((
            ProblemKind::RepeatedVertex,
            format!(
                "{what}: the last vertex ({}) repeats the first; do not close the polygon",
                i
            ),
        )),
        Err(PolygonProblem::Repeated(i, j)) => Err((
            ProblemKind::RepeatedVertex,
            format!(
                "{what}: vertices {i} and {j} are the same point {}",
                fmt_point(&vertices[i])
            ),
        )),
        Err(PolygonProblem::Crossing(i, j)) => Err((
            ProblemKind::SelfIntersecting,
            format!(
                "{what} is not simple: edge {i}-{} and edge {j}-{} meet (vertices counted from 0)",
                (i + 1) % n,
                (j + 1) % n
            ),
        )),
    }
}

fn box_corners(b: &format::BoxSpec, dim: usize) -> Result<(Vec<f64>, Vec<f64>), Problem> {
    for (label, v) in [("min", &b.min), ("max", &b.max)] {
        if v.len() != dim {
            return Err((
                ProblemKind::WrongLength,
                format!(
                    "box {label} has {} coordinates, the scene has dim {dim}",
                    v.len()
                ),
            ));
        }
    }
    check_numbers("box coordinate", b.min.iter().chain(&b.max))?;
    for (k, axis) in AXES.iter().enumerate().take(dim) {
        if b.min[k] >= b.max[k] {
            return Err((
                ProblemKind::EmptyBox,
                format!(
                    "box min {} is not below max {} in {}",
                    fmt_point(&b.min),
                    fmt_point(&b.max),
                    axis
                ),
            ));
        }
    }
    Ok((b.min.clone(), b.max.clone()))
}

fn mesh_shape(verts: &[P3], tris: &[[u32; 3]], kind: ShapeKind) -> Result<Shape, Problem> {
    check_numbers("mesh vertex coordinate", verts.iter().flatten())?;
    for (k, t) in tris.iter().enumerate() {
        if let Some(&i) = t.iter().find(|&&i| i as usize >= verts.len()) {
            return Err((
                ProblemKind::DegenerateTriangle,
                format!(
                    "triangle {k} uses vertex {i}, but there are {} vertices",
                    verts.len()
                ),
            ));
        }
    }
    let tris = merge_vertices(verts, tris);
    let tris = mesh3::check_mesh(verts, &tris)?;
    let (verts, tris) = compact(verts, &tris);
    Ok(Shape::Mesh(verts, tris, kind))
}

fn obstacle_shape(o: &ObstacleSpec, dim: usize, base_dir: &Path) -> Result<Shape, Problem> {
    let mut given: Vec<&str> = Vec::new();
    if o.polygon.is_some() {
        given.push("polygon");
    }
    if o.box_.is_some() {
        given.push("box");
    }
    if o.mesh.is_some() {
        given.push("mesh");
    }
    if o.mesh_file.is_some() {
        given.push("mesh_file");
    }
    if o.prism.is_some() {
        given.push("prism");
    }
    match given.len() {
        1 => {}
        0 => {
            return Err((
                ProblemKind::ShapeCount,
                "has no shape: give exactly one of polygon, box, mesh, mesh_file, prism".into(),
            ));
        }
        n => {
            return Err((
                ProblemKind::ShapeCount,
                format!("has {n} shapes ({}): give exactly one", given.join(", ")),
            ));
        }
    }
    let wrong_dim = |shape: &str, needs: usize| -> Problem {
        (
            ProblemKind::WrongDim,
            format!("a {shape} is a {needs}D shape, but the scene has dim {dim}"),
        )
    };
    if let Some(p) = &o.polygon {
        if dim != 2 {
            return Err(wrong_dim("polygon", 2));
        }
        return Ok(Shape::Polygon(
            simple_polygon(p, "polygon")?,
            ShapeKind::Polygon,
        ));
    }
    if let Some(b) = &o.box_ {
        let (lo, hi) = box_corners(b, dim)?;
        return Ok(if dim == 2 {
            Shape::Polygon(rectangle(&[lo[0], lo[1]], &[hi[0], hi[1]]), ShapeKind::Box)
        } else {
            let (v, t) = box_mesh(&[lo[0], lo[1], lo[2]], &[hi[0], hi[1], hi[2]]);
            Shape::Mesh(v, t, ShapeKind::Box)
        });
    }
    if let Some(p) = &o.prism {
        if dim != 3 {
            return Err(wrong_dim("prism", 3));
        }
        let poly = simple_polygon(&p.polygon, "prism polygon")?;
        check_numbers("prism z", p.z.iter())?;
        if p.z[0] >= p.z[1] {
            return Err((
                ProblemKind::EmptyBox,
                format!(
                    "prism z {}: the bottom must be below the top",
                    fmt_point(&p.z)
                ),
            ));
        }
        let (v, t) = prism_mesh(&poly, p.z[0], p.z[1]).ok_or((
            ProblemKind::SelfIntersecting,
            "prism polygon could not be triangulated".to_string(),
        ))?;
        return Ok(Shape::Mesh(v, t, ShapeKind::Prism));
    }
    if let Some(m) = &o.mesh {
        if dim != 3 {
            return Err(wrong_dim("mesh", 3));
        }
        return mesh_shape(&m.vertices, &m.triangles, ShapeKind::Mesh);
    }
    if let Some(f) = &o.mesh_file {
        if dim != 3 {
            return Err(wrong_dim("mesh_file", 3));
        }
        let path = base_dir.join(f);
        let (v, t) = read_mesh_file(&path).map_err(|m| (ProblemKind::MeshFile, m))?;
        return mesh_shape(&v, &t, ShapeKind::MeshFile);
    }
    Err((ProblemKind::ShapeCount, "has no shape".into()))
}

/// Ids and names of the walls, and which side each piece is.
fn wall_pieces(mode: WallsMode, dim: usize, n: usize) -> Vec<(ObstacleId, String, Side)> {
    let sides: Vec<Side> = (0..dim)
        .flat_map(|axis| [false, true].map(|upper| Side { axis, upper }))
        .collect();
    match mode {
        WallsMode::None => Vec::new(),
        WallsMode::Single => sides
            .into_iter()
            .map(|s| (ObstacleId(n as u32 + 1), "walls".to_string(), s))
            .collect(),
        WallsMode::Split => sides
            .into_iter()
            .enumerate()
            .map(|(k, s)| (ObstacleId((n + k) as u32 + 1), s.wall_name(), s))
            .collect(),
    }
}

/// Wall–wall contacts: in split mode, sides on different axes meet along an edge or corner.
fn wall_contacts(pieces: &[(ObstacleId, String, Side)]) -> Vec<[ObstacleId; 2]> {
    let mut out = Vec::new();
    for (i, a) in pieces.iter().enumerate() {
        for b in &pieces[i + 1..] {
            if a.0 != b.0 && a.2.axis != b.2.axis {
                out.push([a.0.min(b.0), a.0.max(b.0)]);
            }
        }
    }
    out
}

pub(super) fn touches_side<const D: usize>(
    verts: &[[f64; D]],
    bounds: &Aabb<D>,
    side: Side,
) -> bool {
    let bound = if side.upper {
        bounds.max[side.axis]
    } else {
        bounds.min[side.axis]
    };
    verts.iter().any(|v| v[side.axis] == bound)
}

pub(super) fn outside<const D: usize>(verts: &[[f64; D]], bounds: &Aabb<D>) -> Option<String> {
    verts
        .iter()
        .enumerate()
        .find(|(_, v)| !bounds.contains(v))
        .map(|(i, v)| {
            format!(
                "vertex {i} {} is outside the bounds {} to {}",
                fmt_point(&v[..]),
                fmt_point(&bounds.min[..]),
                fmt_point(&bounds.max[..])
            )
        })
}

/// Parses and validates; all problems found, in file order.
pub(crate) fn build(text: &str, origin: Option<&Path>) -> Result<Scene, Vec<SceneError>> {
    let file = origin.map_or_else(|| "<scene>".to_string(), |p| p.display().to_string());
    let parsed = format::parse(&file, text)?;
    let base_dir: PathBuf = origin
        .and_then(Path::parent)
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let mut errors = Vec::new();
    let scene_error = |message: String| SceneError::Scene {
        file: file.clone(),
        message,
    };
    if parsed.format != "finer-scene/1" {
        errors.push(scene_error(format!(
            "format is \"{}\", expected \"finer-scene/1\"",
            parsed.format
        )));
    }
    let dim = match parsed.dim {
        2 => 2usize,
        3 => 3,
        d => {
            errors.push(scene_error(format!("dim is {d}, expected 2 or 3")));
            return Err(errors);
        }
    };
    let b = &parsed.bounds;
    let mut bounds_ok = true;
    if b.min.len() != dim || b.max.len() != dim {
        errors.push(scene_error(format!(
            "bounds min and max need {dim} coordinates each (dim {dim}), found {} and {}",
            b.min.len(),
            b.max.len()
        )));
        bounds_ok = false;
    } else if let Some(m) = b.min.iter().chain(&b.max).find_map(|x| number_problem(*x)) {
        errors.push(scene_error(format!("bounds: {m}")));
        bounds_ok = false;
    } else if let Some(k) = (0..dim).find(|&k| b.min[k] >= b.max[k]) {
        errors.push(scene_error(format!(
            "bounds min {} is not below max {} in {}",
            fmt_point(&b.min),
            fmt_point(&b.max),
            AXES[k]
        )));
        bounds_ok = false;
    }
    if !bounds_ok {
        return Err(errors);
    }
    let obstacle_error = |name: &str, (kind, message): Problem| SceneError::Obstacle {
        file: file.clone(),
        obstacle: name.to_string(),
        kind,
        message,
    };
    let n = parsed.obstacles.len();
    if n == 0 && parsed.walls == WallsMode::None {
        errors.push(scene_error(
            "the scene is empty: it has no obstacles and walls \"none\"".into(),
        ));
    }
    // Shapes.
    let bounds2 = Aabb::<2> {
        min: [b.min[0], b.min[1]],
        max: [b.max[0], b.max[1]],
    };
    let bounds3 = Aabb::<3> {
        min: [b.min[0], b.min[1], *b.min.get(2).unwrap_or(&0.0)],
        max: [b.max[0], b.max[1], *b.max.get(2).unwrap_or(&0.0)],
    };
    let mut shapes: Vec<Option<Shape>> = Vec::with_capacity(n);
    for o in &parsed.obstacles {
        let shape = obstacle_shape(o, dim, &base_dir).and_then(|s| {
            let out = match &s {
                Shape::Polygon(v, _) => outside(v, &bounds2),
                Shape::Mesh(v, _, _) => outside(v, &bounds3),
            };
            match out {
                Some(m) => Err((ProblemKind::OutsideBounds, m)),
                None => Ok(s),
            }
        });
        match shape {
            Ok(s) => shapes.push(Some(s)),
            Err(p) => {
                errors.push(obstacle_error(&o.name, p));
                shapes.push(None);
            }
        }
    }
    // Names.
    let pieces = wall_pieces(parsed.walls, dim, n);
    let wall_names: BTreeSet<&str> = pieces.iter().map(|p| p.1.as_str()).collect();
    let mut seen: BTreeSet<&str> = BTreeSet::new();
    for o in &parsed.obstacles {
        if wall_names.contains(o.name.as_str()) {
            errors.push(SceneError::DuplicateName {
                file: file.clone(),
                name: o.name.clone(),
                note: ": it is the name of a wall (rename the obstacle, or use walls \"none\")"
                    .into(),
            });
        } else if !seen.insert(o.name.as_str()) {
            errors.push(SceneError::DuplicateName {
                file: file.clone(),
                name: o.name.clone(),
                note: String::new(),
            });
        }
    }
    // Overlaps and contacts between obstacles (only those whose shapes are valid).
    let mut touching: BTreeSet<[ObstacleId; 2]> = BTreeSet::new();
    let id = |i: usize| ObstacleId(i as u32 + 1);
    let mut overlap =
        |i: usize, j: usize, rel: PairRelation, errors: &mut Vec<SceneError>| match rel {
            PairRelation::Disjoint => {}
            PairRelation::Touching => {
                touching.insert([id(i), id(j)]);
            }
            PairRelation::Overlapping => errors.push(SceneError::Overlap {
                file: file.clone(),
                first: parsed.obstacles[i].name.clone(),
                second: parsed.obstacles[j].name.clone(),
            }),
        };
    let valid: Vec<usize> = (0..n).filter(|&i| shapes[i].is_some()).collect();
    if dim == 2 {
        let polys: Vec<&Vec<P2>> = valid
            .iter()
            .filter_map(|&i| match &shapes[i] {
                Some(Shape::Polygon(v, _)) => Some(v),
                _ => None,
            })
            .collect();
        let boxes: Vec<Aabb<2>> = polys.iter().map(|p| Aabb::of_points(p.iter())).collect();
        let mut found = Vec::new();
        sweep_pairs(&boxes, 0.0, |a, b| {
            found.push((a, b, poly2::polygon_relation(polys[a], polys[b])));
            Some(0.0)
        });
        found.sort_by_key(|&(a, b, _)| (a, b));
        for (a, b, rel) in found {
            overlap(valid[a], valid[b], rel, &mut errors);
        }
    } else {
        let meshes: Vec<(&Vec<P3>, &Vec<[u32; 3]>)> = valid
            .iter()
            .filter_map(|&i| match &shapes[i] {
                Some(Shape::Mesh(v, t, _)) => Some((v, t)),
                _ => None,
            })
            .collect();
        let tri_boxes: Vec<Vec<Aabb<3>>> =
            meshes.iter().map(|(v, t)| triangle_boxes(v, t)).collect();
        let boxes: Vec<Aabb<3>> = meshes
            .iter()
            .map(|(v, _)| Aabb::of_points(v.iter()))
            .collect();
        let view = |k: usize| MeshView {
            verts: meshes[k].0,
            tris: meshes[k].1,
            boxes: &tri_boxes[k],
            bbox: boxes[k],
        };
        let mut found = Vec::new();
        sweep_pairs(&boxes, 0.0, |a, b| {
            found.push((a, b, mesh3::mesh_relation(&view(a), &view(b))));
            Some(0.0)
        });
        found.sort_by_key(|&(a, b, _)| (a, b));
        for (a, b, rel) in found {
            overlap(valid[a], valid[b], rel, &mut errors);
        }
    }
    // Queries.
    let mut query_names = BTreeSet::new();
    for q in &parsed.queries {
        let query_error = |message: String| SceneError::Query {
            file: file.clone(),
            query: q.name.clone(),
            message,
        };
        if !query_names.insert(q.name.as_str()) {
            errors.push(query_error("the name is used more than once".into()));
        }
        for (label, v) in [("start", &q.start), ("goal", &q.goal)] {
            if let Some((k, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
                errors.push(query_error(format!(
                    "{label} coordinate {k} is {x}, not a finite number"
                )));
            }
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    // Contacts with walls.
    for (i, s) in shapes.iter().enumerate() {
        for (wid, _, side) in &pieces {
            let t = match s {
                Some(Shape::Polygon(v, _)) => touches_side(v, &bounds2, *side),
                Some(Shape::Mesh(v, _, _)) => touches_side(v, &bounds3, *side),
                None => false,
            };
            if t {
                touching.insert([id(i), *wid]);
            }
        }
    }
    touching.extend(wall_contacts(&pieces));
    let touching: Vec<[ObstacleId; 2]> = touching.into_iter().collect();
    let names: BTreeMap<usize, &str> = parsed
        .obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| (i, o.name.as_str()))
        .collect();
    let geometry = build_geometry(dim, shapes, &names, &pieces, bounds2, bounds3, touching);
    let ParsedScene {
        walls,
        robot,
        queries,
        meta,
        ..
    } = parsed;
    Ok(Scene {
        file,
        walls,
        geometry,
        robot,
        queries: queries
            .into_iter()
            .map(|q| Query {
                name: q.name,
                start: q.start,
                goal: q.goal,
            })
            .collect(),
        meta,
    })
}

fn build_geometry(
    dim: usize,
    shapes: Vec<Option<Shape>>,
    names: &BTreeMap<usize, &str>,
    pieces: &[(ObstacleId, String, Side)],
    bounds2: Aabb<2>,
    bounds3: Aabb<3>,
    touching: Vec<[ObstacleId; 2]>,
) -> Geometry {
    let name = |i: usize| names.get(&i).copied().unwrap_or_default().to_string();
    if dim == 2 {
        let polygons = shapes
            .into_iter()
            .enumerate()
            .filter_map(|(i, s)| match s {
                Some(Shape::Polygon(vertices, shape)) => Some(Polygon {
                    id: ObstacleId(i as u32 + 1),
                    name: name(i),
                    shape,
                    vertices,
                }),
                _ => None,
            })
            .collect();
        let (lo, hi) = (bounds2.min, bounds2.max);
        let walls = pieces
            .iter()
            .map(|(id, name, side)| {
                let (a, b) = match (side.axis, side.upper) {
                    (1, false) => ([lo[0], lo[1]], [hi[0], lo[1]]),
                    (0, true) => ([hi[0], lo[1]], [hi[0], hi[1]]),
                    (1, true) => ([hi[0], hi[1]], [lo[0], hi[1]]),
                    _ => ([lo[0], hi[1]], [lo[0], lo[1]]),
                };
                WallSegment {
                    id: *id,
                    name: name.clone(),
                    side: *side,
                    a,
                    b,
                }
            })
            .collect();
        Geometry::Planar(Planar::new(bounds2, polygons, walls, touching))
    } else {
        let meshes = shapes
            .into_iter()
            .enumerate()
            .filter_map(|(i, s)| match s {
                Some(Shape::Mesh(vertices, triangles, shape)) => Some(Mesh {
                    id: ObstacleId(i as u32 + 1),
                    name: name(i),
                    shape,
                    vertices,
                    triangles,
                }),
                _ => None,
            })
            .collect();
        let walls = pieces
            .iter()
            .map(|(id, name, side)| {
                let (mut min, mut max) = (bounds3.min, bounds3.max);
                if side.upper {
                    min[side.axis] = max[side.axis];
                } else {
                    max[side.axis] = min[side.axis];
                }
                WallRect {
                    id: *id,
                    name: name.clone(),
                    side: *side,
                    min,
                    max,
                }
            })
            .collect();
        Geometry::Spatial(Spatial::new(bounds3, meshes, walls, touching))
    }
}
