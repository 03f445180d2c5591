//! Shared oracles for the joint-cover tests: random scene generators and independent checks of
//! a [`JointCover`] computed from the cells and the scene's own shapes, never from the
//! library's derived data (adjacency sets, regions, Euler characteristics) it is checking.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

use std::collections::{BTreeMap, BTreeSet};

use finer_jointcover::mesh::{CellKind, NONE};
use finer_jointcover::scene::{ObstacleId, Scene};
use finer_jointcover::{DecompositionReport, JointCover, WalkStep};
use finer_triangulate::predicates::{orient2d, orient3d};
use num_rational::BigRational;
use num_traits::{Signed, Zero};
use proptest::prelude::*;

/// Property-test cases: `PROPTEST_CASES` if set, else `default` (small, so the default run is
/// fast).
pub fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// A proptest configuration with [`cases`] and bounded shrinking (decompositions are slow).
pub fn config(default_cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases: cases(default_cases),
        max_shrink_time: 120_000,
        ..ProptestConfig::default()
    }
}

// ---------------------------------------------------------------------------------------------
// Random 2D scenes
// ---------------------------------------------------------------------------------------------

/// Side of one grid cell of the random 2D layouts.
pub const CELL2: f64 = 2.0;

/// A 2D obstacle of a generated scene.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape2 {
    /// An axis-aligned box.
    Box { min: [f64; 2], max: [f64; 2] },
    /// A simple polygon, as written to the file (either orientation).
    Polygon(Vec<[f64; 2]>),
}

impl Shape2 {
    /// Its vertices, counter-clockwise.
    pub fn ccw(&self) -> Vec<[f64; 2]> {
        match self {
            Shape2::Box { min, max } => vec![
                [min[0], min[1]],
                [max[0], min[1]],
                [max[0], max[1]],
                [min[0], max[1]],
            ],
            Shape2::Polygon(v) => {
                let mut v = v.clone();
                if signed_area2(&v) < 0.0 {
                    v.reverse();
                }
                v
            }
        }
    }

    fn json(&self) -> String {
        match self {
            Shape2::Box { min, max } => format!(
                r#""box": {{"min": [{:?}, {:?}], "max": [{:?}, {:?}]}}"#,
                min[0], min[1], max[0], max[1]
            ),
            Shape2::Polygon(v) => {
                let pts: Vec<String> = v
                    .iter()
                    .map(|p| format!("[{:?}, {:?}]", p[0], p[1]))
                    .collect();
                format!(r#""polygon": [{}]"#, pts.join(", "))
            }
        }
    }

    fn translated(&self, d: [f64; 2]) -> Shape2 {
        match self {
            Shape2::Box { min, max } => Shape2::Box {
                min: [min[0] + d[0], min[1] + d[1]],
                max: [max[0] + d[0], max[1] + d[1]],
            },
            Shape2::Polygon(v) => {
                Shape2::Polygon(v.iter().map(|p| [p[0] + d[0], p[1] + d[1]]).collect())
            }
        }
    }
}

/// A generated 2D scene: obstacles in the cells of a grid of `CELL2`-sized cells.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene2 {
    /// Width and height of the box (its lower corner is the origin).
    pub size: [f64; 2],
    /// `split`, `single` or `none`.
    pub walls: &'static str,
    /// Obstacles in id order.
    pub obstacles: Vec<Shape2>,
}

impl Scene2 {
    /// The `finer-scene/1` text.
    pub fn json(&self) -> String {
        let obstacles: Vec<String> = self
            .obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| format!(r#"{{"name": "o{}", {}}}"#, i + 1, o.json()))
            .collect();
        format!(
            r#"{{"format": "finer-scene/1", "dim": 2, "bounds": {{"min": [0, 0], "max": [{:?}, {:?}]}},
               "walls": "{}", "obstacles": [{}], "robot": {{"kind": "point"}}}}"#,
            self.size[0],
            self.size[1],
            self.walls,
            obstacles.join(",\n")
        )
    }

    /// Loads it (it is valid by construction).
    pub fn scene(&self) -> Scene {
        Scene::from_json_str(&self.json(), None)
            .unwrap_or_else(|e| panic!("generated scene invalid: {e}\n{}", self.json()))
    }

    /// The same scene with obstacle `i` (0-based) moved by `d`.
    pub fn moved(&self, i: usize, d: [f64; 2]) -> Scene2 {
        let mut s = self.clone();
        s.obstacles[i] = s.obstacles[i].translated(d);
        s
    }

    /// Counter-clockwise vertex lists, by id - 1.
    pub fn polygons(&self) -> Vec<Vec<[f64; 2]>> {
        self.obstacles.iter().map(Shape2::ccw).collect()
    }

    /// The box's area minus the obstacles' (shoelace), computed here.
    pub fn free_area(&self) -> f64 {
        self.size[0] * self.size[1] - self.polygons().iter().map(|p| signed_area2(p)).sum::<f64>()
    }
}

/// A loaded 2D scene (lower corner at the origin) as a [`Scene2`], for the geometric checks:
/// its polygons as stored (rectangles with axis-parallel sides become boxes).
pub fn scene2_of(scene: &Scene) -> Scene2 {
    let finer_jointcover::scene::Geometry::Planar(plane) = &scene.geometry else {
        panic!("not a 2D scene");
    };
    assert_eq!(plane.bounds.min, [0.0, 0.0]);
    let obstacles = plane
        .polygons
        .iter()
        .map(|p| {
            let v = &p.vertices;
            let xs: BTreeSet<u64> = v.iter().map(|q| q[0].to_bits()).collect();
            let ys: BTreeSet<u64> = v.iter().map(|q| q[1].to_bits()).collect();
            if v.len() == 4 && xs.len() == 2 && ys.len() == 2 {
                let lo = [
                    v.iter().map(|q| q[0]).fold(f64::INFINITY, f64::min),
                    v.iter().map(|q| q[1]).fold(f64::INFINITY, f64::min),
                ];
                let hi = [
                    v.iter().map(|q| q[0]).fold(f64::NEG_INFINITY, f64::max),
                    v.iter().map(|q| q[1]).fold(f64::NEG_INFINITY, f64::max),
                ];
                Shape2::Box { min: lo, max: hi }
            } else {
                Shape2::Polygon(v.clone())
            }
        })
        .collect();
    let walls = match scene.walls {
        finer_jointcover::scene::WallsMode::Split => "split",
        finer_jointcover::scene::WallsMode::Single => "single",
        finer_jointcover::scene::WallsMode::None => "none",
    };
    Scene2 {
        size: plane.bounds.max,
        walls,
        obstacles,
    }
}

/// The signed area of a polygon (positive counter-clockwise).
pub fn signed_area2(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    0.5 * (0..n)
        .map(|i| p[i][0] * p[(i + 1) % n][1] - p[(i + 1) % n][0] * p[i][1])
        .sum::<f64>()
}

/// What one grid cell holds.
#[derive(Debug, Clone)]
enum Cell2 {
    Empty,
    /// A box with margins to the cell's sides (left, right, bottom, top); 0 touches the side.
    Box([f64; 4]),
    /// A star-shaped polygon: `k` vertices at jittered angles and given radii (fractions of
    /// the half cell), optionally one vertex exactly on the cell's right side (`touch_right`)
    /// and one on its left side, and written clockwise when `clockwise`.
    Star {
        jitter: Vec<f64>,
        radii: Vec<f64>,
        touch_right: bool,
        touch_left: bool,
        clockwise: bool,
    },
}

fn margin() -> impl Strategy<Value = f64> {
    prop_oneof![1 => Just(0.0), 3 => 0.15..0.6f64]
}

fn cell2(convex: bool) -> impl Strategy<Value = Cell2> {
    prop_oneof![
        1 => Just(Cell2::Empty),
        2 => [margin(), margin(), margin(), margin()].prop_map(Cell2::Box),
        2 => (3..=8usize).prop_flat_map(|k| (
            proptest::collection::vec(0.15..0.85f64, k),
            proptest::collection::vec(0.3..0.95f64, k),
            any::<bool>(), any::<bool>(), any::<bool>(),
        )).prop_map(move |(jitter, mut radii, touch_right, touch_left, clockwise)| {
            if convex {
                // All vertices on one circle: a convex polygon; no pinned vertices.
                let r = radii[0];
                radii.iter_mut().for_each(|x| *x = r);
            }
            Cell2::Star {
                jitter,
                radii,
                touch_right: touch_right && !convex,
                touch_left: touch_left && !convex,
                clockwise,
            }
        }),
    ]
}

fn realise2(i: usize, j: usize, cell: &Cell2) -> Option<Shape2> {
    let (x0, y0) = (i as f64 * CELL2, j as f64 * CELL2);
    match cell {
        Cell2::Empty => None,
        Cell2::Box([l, r, b, t]) => Some(Shape2::Box {
            min: [x0 + l, y0 + b],
            max: [x0 + CELL2 - r, y0 + CELL2 - t],
        }),
        Cell2::Star {
            jitter,
            radii,
            touch_right,
            touch_left,
            clockwise,
        } => {
            let k = jitter.len();
            let half = CELL2 / 2.0;
            let (cx, cy) = (x0 + half, y0 + half);
            let mut v: Vec<[f64; 2]> = Vec::with_capacity(k + 2);
            // Angles in k sectors; vertex 0 may be pinned to angle 0 on the right side, and
            // the vertex nearest angle pi to the left side.
            for s in 0..k {
                let a = (s as f64 + jitter[s]) * std::f64::consts::TAU / k as f64;
                let r = radii[s] * half;
                v.push([cx + r * a.cos(), cy + r * a.sin()]);
            }
            if *touch_right {
                // A vertex exactly on x = x0 + CELL2, before sector 0's vertex (angle 0).
                v.insert(0, [x0 + CELL2, cy]);
            }
            if *touch_left {
                // Exactly on x = x0 at angle pi: insert after the last vertex with angle < pi.
                let at = (0..v.len())
                    .filter(|&s| {
                        let a = (v[s][1] - cy).atan2(v[s][0] - cx);
                        a > 0.0 && a < std::f64::consts::PI
                    })
                    .max()
                    .map_or(0, |s| s + 1);
                v.insert(at, [x0, cy]);
            }
            if *clockwise {
                v.reverse();
            }
            Some(Shape2::Polygon(v))
        }
    }
}

/// Random 2D scenes: 2–4 by 2–3 cells of side [`CELL2`], each empty, a box (possibly touching
/// its cell's sides, so touching neighbours or walls) or a star-shaped, usually concave polygon
/// (possibly with a vertex exactly on its cell's left or right side); walls split, single or
/// none.
pub fn scene2() -> impl Strategy<Value = Scene2> {
    scene2_with(false)
}

/// [`scene2`] with only convex obstacles (boxes and polygons with their vertices on a circle),
/// when `convex`.
pub fn scene2_with(convex: bool) -> impl Strategy<Value = Scene2> {
    (2..=4usize, 2..=3usize)
        .prop_flat_map(move |(cols, rows)| {
            (
                Just((cols, rows)),
                proptest::collection::vec(cell2(convex), cols * rows),
                prop_oneof![Just("split"), Just("single"), Just("none")],
            )
        })
        .prop_map(|((cols, rows), cells, walls)| {
            let mut obstacles: Vec<Shape2> = Vec::new();
            for (n, c) in cells.iter().enumerate() {
                if let Some(s) = realise2(n % cols, n / cols, c) {
                    obstacles.push(s);
                }
            }
            if obstacles.is_empty() {
                obstacles.push(Shape2::Box {
                    min: [0.5, 0.5],
                    max: [1.5, 1.2],
                });
            }
            Scene2 {
                size: [cols as f64 * CELL2, rows as f64 * CELL2],
                walls,
                obstacles,
            }
        })
}

/// Width of the brick layouts' box.
pub const BRICK_WIDTH: f64 = 8.0;

/// Random parameters of one row of bricks.
#[derive(Debug, Clone)]
struct BrickRow {
    height: f64,
    corridor_below: f64,
    left_end: f64,
    /// Per wanted gap: its width and where to put it (0..1 of the free stretch).
    gaps: Vec<(f64, f64)>,
    chamfers: Vec<f64>,
}

/// Random "masonry" scenes for the stability properties: two or three rows of bricks separated
/// by horizontal corridors, each row one to four bricks separated by vertical gaps, with walls
/// split. A row may stand on the floor, the top row may touch the ceiling and a row's end
/// bricks may touch the side walls; bricks are boxes or octagons (boxes with chamfered
/// corners, so edges in general directions). Every gap and corridor is 0.3–0.8 wide, every
/// brick at least 1 long, and every vertical gap at least 0.6 away (horizontally) from every
/// vertical gap of the neighbouring rows, so corridors meet only at T-junctions: the
/// obstacles' Voronoi diagram has no vertex where four obstacles are (nearly) equidistant, and
/// its edges are long compared to the gaps. That is the condition under which a sampled joint
/// cover can be stable at all: near such a vertex an arbitrarily small change flips which
/// triple of obstacles shares a region.
pub fn brick_scene2() -> impl Strategy<Value = Scene2> {
    let gap = || 0.3..0.8f64;
    let end = || prop_oneof![1 => Just(0.0), 2 => 0.3..0.8f64];
    let chamfer = || prop_oneof![1 => Just(0.0), 1 => 0.1..0.3f64];
    let row = move || {
        (
            0.8..1.2f64,
            gap(),
            end(),
            proptest::collection::vec((gap(), 0.0..1.0f64), 1..=3),
            proptest::collection::vec(chamfer(), 4),
        )
            .prop_map(
                |(height, corridor_below, left_end, gaps, chamfers)| BrickRow {
                    height,
                    corridor_below,
                    left_end,
                    gaps,
                    chamfers,
                },
            )
    };
    (
        proptest::collection::vec(row(), 2..=3),
        any::<bool>(),
        end(),
        end(),
    )
        .prop_map(|(rows, on_floor, top, right_end)| {
            let right = BRICK_WIDTH - right_end;
            let mut obstacles = Vec::new();
            let mut previous_gaps: Vec<(f64, f64)> = Vec::new();
            let mut y = 0.0;
            for (r, row) in rows.iter().enumerate() {
                y += if r == 0 && on_floor {
                    0.0
                } else {
                    row.corridor_below
                };
                // Place the gaps left to right: each after a brick of at least 1, pushed past
                // the zones within 0.6 of the previous row's gaps, leaving room for a last
                // brick of at least 1.
                let mut gaps: Vec<(f64, f64)> = Vec::new();
                let mut x = row.left_end;
                for &(w, u) in &row.gaps {
                    let mut a = x + 1.0 + u * 1.5;
                    for &(p0, p1) in &previous_gaps {
                        if a - 0.6 < p1 && p0 < a + w + 0.6 {
                            a = p1 + 0.6;
                        }
                    }
                    // Zones are sorted, so one pass may leave `a` in a later zone: re-check.
                    if previous_gaps
                        .iter()
                        .any(|&(p0, p1)| a - 0.6 < p1 && p0 < a + w + 0.6)
                    {
                        break;
                    }
                    if a + w + 1.0 > right {
                        break;
                    }
                    gaps.push((a, a + w));
                    x = a + w;
                }
                let mut x0 = row.left_end;
                for (i, g) in gaps
                    .iter()
                    .chain(std::iter::once(&(right, right)))
                    .enumerate()
                {
                    obstacles.push(brick(x0, y, g.0, y + row.height, row.chamfers[i]));
                    x0 = g.1;
                }
                y += row.height;
                previous_gaps = gaps;
            }
            Scene2 {
                size: [BRICK_WIDTH, y + top],
                walls: "split",
                obstacles,
            }
        })
}

/// A box, or with `c > 0` the octagon cutting its corners by `c`.
fn brick(x0: f64, y0: f64, x1: f64, y1: f64, c: f64) -> Shape2 {
    if c == 0.0 {
        return Shape2::Box {
            min: [x0, y0],
            max: [x1, y1],
        };
    }
    Shape2::Polygon(vec![
        [x0 + c, y0],
        [x1 - c, y0],
        [x1, y0 + c],
        [x1, y1 - c],
        [x1 - c, y1],
        [x0 + c, y1],
        [x0, y1 - c],
        [x0, y0 + c],
    ])
}

// ---------------------------------------------------------------------------------------------
// Random 3D scenes
// ---------------------------------------------------------------------------------------------

/// A generated 3D scene of boxes.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene3 {
    /// The box's extent (lower corner at the origin).
    pub size: [f64; 3],
    /// `split`, `single` or `none`.
    pub walls: &'static str,
    /// Boxes as (min, max), in id order.
    pub boxes: Vec<([f64; 3], [f64; 3])>,
}

impl Scene3 {
    /// The `finer-scene/1` text.
    pub fn json(&self) -> String {
        let obstacles: Vec<String> = self
            .boxes
            .iter()
            .enumerate()
            .map(|(i, (lo, hi))| {
                format!(
                    r#"{{"name": "b{}", "box": {{"min": [{:?}, {:?}, {:?}], "max": [{:?}, {:?}, {:?}]}}}}"#,
                    i + 1,
                    lo[0],
                    lo[1],
                    lo[2],
                    hi[0],
                    hi[1],
                    hi[2]
                )
            })
            .collect();
        format!(
            r#"{{"format": "finer-scene/1", "dim": 3, "bounds": {{"min": [0, 0, 0], "max": [{:?}, {:?}, {:?}]}},
               "walls": "{}", "obstacles": [{}], "robot": {{"kind": "point"}}}}"#,
            self.size[0],
            self.size[1],
            self.size[2],
            self.walls,
            obstacles.join(",\n")
        )
    }

    /// Loads it (valid by construction).
    pub fn scene(&self) -> Scene {
        Scene::from_json_str(&self.json(), None)
            .unwrap_or_else(|e| panic!("generated scene invalid: {e}\n{}", self.json()))
    }

    /// The box's volume minus the obstacles', computed here.
    pub fn free_volume(&self) -> f64 {
        let vol = |lo: &[f64; 3], hi: &[f64; 3]| (0..3).map(|k| hi[k] - lo[k]).product::<f64>();
        vol(&[0.0; 3], &self.size) - self.boxes.iter().map(|(l, h)| vol(l, h)).sum::<f64>()
    }
}

/// Side of the random 3D layouts' cells.
pub const CELL3: [f64; 3] = [2.0, 2.0, 1.5];

/// Random 3D scenes: up to four boxes in distinct cells of a 2×2×2 grid (box 4 × 4 × 3), each
/// with margins to its cell's sides that may be 0 (touching a wall or another box, often with
/// crossing or shared edges; a bottom box with a zero lower margin stands on the floor).
pub fn scene3() -> impl Strategy<Value = Scene3> {
    scene3_with(true)
}

/// [`scene3`], with boxes touching each other (not only walls) when `touching`.
pub fn scene3_with(touching: bool) -> impl Strategy<Value = Scene3> {
    let m = || prop_oneof![1 => Just(0.0), 3 => 0.25..0.6f64];
    let one = (0..8usize, [m(), m(), m(), m(), m(), m()]);
    (
        proptest::collection::vec(one, 1..=4),
        prop_oneof![Just("split"), Just("single"), Just("none")],
    )
        .prop_map(move |(specs, walls)| {
            let mut used = BTreeSet::new();
            let mut boxes = Vec::new();
            for (cell, ms) in specs {
                if !used.insert(cell) {
                    continue;
                }
                let c = [cell % 2, (cell / 2) % 2, cell / 4];
                // A zero margin on a side shared with another cell would make boxes touch;
                // unless `touching` is on, such margins are replaced by 0.25.
                let inner = |k: usize, upper: bool| (c[k] == 0) == upper;
                let m = |k: usize, upper: bool| {
                    let x = ms[2 * k + usize::from(upper)];
                    if x == 0.0 && inner(k, upper) && !touching {
                        0.25
                    } else {
                        x
                    }
                };
                let lo: Vec<f64> = (0..3)
                    .map(|k| c[k] as f64 * CELL3[k] + m(k, false))
                    .collect();
                let hi: Vec<f64> = (0..3)
                    .map(|k| (c[k] + 1) as f64 * CELL3[k] - m(k, true))
                    .collect();
                boxes.push(([lo[0], lo[1], lo[2]], [hi[0], hi[1], hi[2]]));
            }
            Scene3 {
                size: [2.0 * CELL3[0], 2.0 * CELL3[1], 2.0 * CELL3[2]],
                walls,
                boxes,
            }
        })
}

// ---------------------------------------------------------------------------------------------
// Structural checks, the same in 2D and 3D
// ---------------------------------------------------------------------------------------------

/// Sorted vertex tuple of a sub-simplex (unused slots `NONE`).
type Key = [u32; 3];

fn key_of(vs: &[u32]) -> Key {
    let mut k = [NONE; 3];
    k[..vs.len()].copy_from_slice(vs);
    k[..vs.len()].sort_unstable();
    k
}

/// Every proper face (sub-simplex) of every cell, with the cells around it, computed from the
/// cell list alone.
pub struct Stars {
    /// (sub-simplex, number of its vertices, cells containing it), sorted by sub-simplex.
    pub groups: Vec<(Key, usize, Vec<u32>)>,
    /// Sub-simplices lying on the triangulation's hull, sorted.
    pub hull: Vec<Key>,
}

impl Stars {
    pub fn new(cover: &JointCover) -> Stars {
        let mesh = &cover.mesh;
        let n = mesh.arity();
        let mut all: Vec<(Key, u8, u32)> = Vec::new();
        for c in 0..mesh.cells.len() as u32 {
            let v = mesh.vertices(c);
            for mask in 1u32..(1 << n) - 1 {
                let vs: Vec<u32> = (0..n)
                    .filter(|&i| mask & (1 << i) != 0)
                    .map(|i| v[i])
                    .collect();
                all.push((key_of(&vs), vs.len() as u8, c));
            }
        }
        all.sort_unstable();
        let mut groups: Vec<(Key, usize, Vec<u32>)> = Vec::new();
        for chunk in all.chunk_by(|a, b| a.0 == b.0) {
            groups.push((
                chunk[0].0,
                chunk[0].1 as usize,
                chunk.iter().map(|x| x.2).collect(),
            ));
        }
        let mut hull = Vec::new();
        for (k, size, cells) in &groups {
            if *size == n - 1 && cells.len() == 1 {
                let vs = &k[..*size];
                for mask in 1u32..(1 << vs.len()) {
                    let sub: Vec<u32> = (0..vs.len())
                        .filter(|&i| mask & (1 << i) != 0)
                        .map(|i| vs[i])
                        .collect();
                    hull.push(key_of(&sub));
                }
            }
        }
        hull.sort_unstable();
        hull.dedup();
        Stars { groups, hull }
    }

    fn on_hull(&self, k: &Key) -> bool {
        self.hull.binary_search(k).is_ok()
    }
}

/// Euler characteristic of each region's open set (its cells and the faces, edges and vertices
/// whose whole star lies in it, away from the hull), by counting: `Σ (-1)^(n - dim σ)`, which
/// for an open `n`-manifold is its Euler characteristic.
pub fn euler_characteristics(cover: &JointCover, stars: &Stars) -> Vec<i64> {
    let n = cover.dim();
    // Cells: +1 each (dim n), counted from `region_of` rather than trusting `Region::cells`.
    let mut chi = vec![0i64; cover.regions.len()];
    for &r in &cover.region_of {
        if r != NONE {
            chi[r as usize] += 1;
        }
    }
    for (k, size, cells) in &stars.groups {
        if stars.on_hull(k) {
            continue;
        }
        let r = cover.region_of[cells[0] as usize];
        if r == NONE || cells.iter().any(|&c| cover.region_of[c as usize] != r) {
            continue;
        }
        let dim = size - 1;
        chi[r as usize] += if (n - dim).is_multiple_of(2) { 1 } else { -1 };
    }
    chi
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        parent[x as usize] = parent[parent[x as usize] as usize];
        x = parent[x as usize];
    }
    x
}

fn union(parent: &mut [u32], a: u32, b: u32) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        parent[ra.max(rb) as usize] = ra.min(rb);
    }
}

/// The adjacency set of a cell from its vertices' owners.
fn cell_set(cover: &JointCover, c: u32) -> Vec<ObstacleId> {
    let mut s: Vec<ObstacleId> = cover
        .mesh
        .vertices(c)
        .iter()
        .flat_map(|&v| cover.mesh.owners(v).iter().copied())
        .collect();
    s.sort_unstable();
    s.dedup();
    s
}

/// Checks everything that does not need the scene's shapes: the mesh is a triangulation of the
/// box with consistent neighbours; measures sum to the free measure (relative `rel`); regions
/// are face-connected, maximal unless split, have their label's adjacency set and the Euler
/// characteristic their `contractible` flag claims (and all are contractible); portals join
/// exactly their two regions and are the components of the shared boundary; labels are unique
/// and numbered per set; `S_W`'s edges are the portals and its 2-cells close up; `G_A` is the
/// nerve of the regions' sets and `without(a)` removes exactly `a`.
pub fn check_structure(cover: &JointCover, rel: f64) {
    let mesh = &cover.mesh;
    let n = mesh.arity();
    let ncell = mesh.cells.len();
    assert_eq!(mesh.kind.len(), ncell);
    assert_eq!(mesh.neighbors.len(), ncell);
    assert_eq!(cover.region_of.len(), ncell);
    let (lo, hi) = cover.bounds;

    // The cells: positively oriented, tiling the box.
    let mut total = 0.0;
    for c in 0..ncell as u32 {
        let v = mesh.vertices(c);
        let p = |i: usize| mesh.points[v[i] as usize];
        let o = if cover.dim() == 2 {
            orient2d(
                &[p(0)[0], p(0)[1]],
                &[p(1)[0], p(1)[1]],
                &[p(2)[0], p(2)[1]],
            )
        } else {
            orient3d(&p(0), &p(1), &p(2), &p(3))
        };
        assert!(o > 0.0, "cell {c} is not positively oriented");
        total += mesh.measure(c);
    }
    let box_measure: f64 = (0..cover.dim()).map(|k| hi[k] - lo[k]).product();
    assert!(
        (total - box_measure).abs() <= 1e-9 * box_measure,
        "cells cover {total}, the box is {box_measure}"
    );

    // Neighbours agree with the faces found from the cell list.
    let stars = Stars::new(cover);
    for (k, size, cells) in &stars.groups {
        if *size != n - 1 {
            continue;
        }
        assert!(cells.len() <= 2, "face {k:?} is in {} cells", cells.len());
        let face_index = |c: u32| {
            (0..n)
                .find(|&i| !k[..*size].contains(&mesh.vertices(c)[i]))
                .unwrap()
        };
        if cells.len() == 2 {
            let (a, b) = (cells[0], cells[1]);
            assert_eq!(mesh.neighbors[a as usize][face_index(a)], b);
            assert_eq!(mesh.neighbors[b as usize][face_index(b)], a);
        } else {
            let a = cells[0];
            assert_eq!(mesh.neighbors[a as usize][face_index(a)], NONE);
        }
    }

    // Region cells: assignment, count, measure.
    let nreg = cover.regions.len();
    let mut members: Vec<Vec<u32>> = vec![Vec::new(); nreg];
    for c in 0..ncell as u32 {
        let r = cover.region_of[c as usize];
        match mesh.kind[c as usize] {
            CellKind::Free => {
                assert_ne!(r, NONE, "free cell {c} has no region");
                members[r as usize].push(c);
            }
            CellKind::Obstacle(_) => assert_eq!(r, NONE, "obstacle cell {c} has a region"),
        }
    }
    let mut sum = 0.0;
    for (i, region) in cover.regions.iter().enumerate() {
        assert_eq!(region.id.0 as usize, i);
        assert!(!members[i].is_empty(), "region {} is empty", region.label);
        assert_eq!(region.cells, members[i].len());
        let m: f64 = members[i].iter().map(|&c| mesh.measure(c)).sum();
        assert!((m - region.measure).abs() <= 1e-9 * m.max(1e-300));
        sum += region.measure;
        // Every cell has the region's adjacency set; in 3D, a cell of an absorbed sampling
        // fragment may have a smaller one, which is then the set of another region (the one
        // the fragment was cut from).
        // `absorbed` counts exactly those cells, and the region's own set is on some cell.
        let mut other = 0;
        for &c in &members[i] {
            let own = cell_set(cover, c);
            if own != region.label.obstacles {
                other += 1;
                assert!(
                    cover.dim() == 3
                        && own.iter().all(|o| region.label.obstacles.contains(o))
                        && cover.regions.iter().any(|r| r.label.obstacles == own),
                    "cell {c} of region {} has another adjacency set {own:?}",
                    region.label
                );
            }
        }
        assert_eq!(
            region.absorbed, other,
            "region {}: absorbed count against cells with another set",
            region.label
        );
        assert!(
            other < members[i].len(),
            "region {} has no cell of its own set",
            region.label
        );
    }
    assert!(
        (sum - cover.free_measure).abs() <= rel * cover.free_measure,
        "regions sum to {sum}, free measure {}",
        cover.free_measure
    );

    // Face-connected, and maximal unless split (Algorithm 1).
    let mut parent: Vec<u32> = (0..ncell as u32).collect();
    for (_, size, cells) in &stars.groups {
        if *size != n - 1 || cells.len() != 2 {
            continue;
        }
        let (a, b) = (cells[0], cells[1]);
        let (ra, rb) = (cover.region_of[a as usize], cover.region_of[b as usize]);
        if ra == NONE || rb == NONE {
            continue;
        }
        if ra == rb {
            union(&mut parent, a, b);
        } else {
            let (x, y) = (&cover.regions[ra as usize], &cover.regions[rb as usize]);
            if x.label.obstacles == y.label.obstacles {
                assert!(
                    x.split || y.split,
                    "regions {} and {} share a face and a set but neither was split",
                    x.label,
                    y.label
                );
            }
            // The face is on a portal of exactly these two regions.
            let ka = (0..n)
                .find(|&i| mesh.neighbors[a as usize][i] == b)
                .unwrap();
            let p = cover.face_portal[a as usize][ka];
            assert_ne!(
                p, NONE,
                "face between regions {ra} and {rb} is on no portal"
            );
            let portal = &cover.portals[p as usize];
            assert_eq!(
                portal.regions,
                [ra.min(rb), ra.max(rb)].map(finer_jointcover::RegionId)
            );
        }
    }
    for (i, cells) in members.iter().enumerate() {
        let root = find(&mut parent, cells[0]);
        for &c in cells {
            assert_eq!(
                find(&mut parent, c),
                root,
                "region {} is not face-connected",
                cover.regions[i].label
            );
        }
    }

    // Euler characteristics, counted independently.
    let chi = euler_characteristics(cover, &stars);
    for (i, region) in cover.regions.iter().enumerate() {
        assert_eq!(
            region.contractible,
            chi[i] == 1,
            "region {}: chi = {}, contractible = {}",
            region.label,
            chi[i],
            region.contractible
        );
        assert!(
            region.contractible,
            "region {} (chi {}) is not contractible",
            region.label, chi[i]
        );
    }

    // Labels: unique, numbered 0.. within each set, regions ordered by label.
    let labels: BTreeSet<_> = cover.regions.iter().map(|r| r.label.clone()).collect();
    assert_eq!(labels.len(), nreg, "labels are not unique");
    let mut per_set: BTreeMap<Vec<ObstacleId>, Vec<u32>> = BTreeMap::new();
    for r in &cover.regions {
        // An empty set only where the box is no obstacle (walls "none"): cells with all their
        // vertices on the bare box boundary.
        if r.label.obstacles.is_empty() {
            assert!(
                cover.obstacles.iter().all(|o| !o.name.starts_with("wall")),
                "region {} touches nothing although there are walls",
                r.label
            );
        }
        assert!(r.label.obstacles.windows(2).all(|w| w[0] < w[1]));
        per_set
            .entry(r.label.obstacles.clone())
            .or_default()
            .push(r.label.index);
    }
    for (set, mut idx) in per_set {
        idx.sort_unstable();
        assert_eq!(
            idx,
            (0..idx.len() as u32).collect::<Vec<_>>(),
            "indices of {set:?}"
        );
    }
    assert!(cover.regions.windows(2).all(|w| w[0].label < w[1].label));

    // Portals.
    check_portals(cover, &stars);

    // S_W.
    assert_eq!(cover.complex.region_count, nreg);
    assert_eq!(
        cover.complex.edges,
        cover.portals.iter().map(|p| p.regions).collect::<Vec<_>>()
    );
    if cover.dim() == 2 {
        assert!(cover.complex.cells.is_empty());
    }
    for cycle in &cover.complex.cells {
        assert!(cycle.len() >= 2, "2-cell {cycle:?} is too short");
        let ends = |x: &finer_jointcover::Crossing| {
            let [a, b] = cover.portals[x.portal.0 as usize].regions;
            if x.forward { (a, b) } else { (b, a) }
        };
        for i in 0..cycle.len() {
            let (_, to) = ends(&cycle[i]);
            let (from, _) = ends(&cycle[(i + 1) % cycle.len()]);
            assert_eq!(to, from, "2-cell {cycle:?} does not close up");
        }
    }

    check_obstacle_graph(cover);
}

/// Portals join exactly their two regions, each is connected in free space (2D: one edge, as
/// every vertex is on an obstacle; 3D: faces sharing an edge inside free space, one whose cells
/// are all free and which is not on the hull), and two portals of the same pair never touch
/// through such an edge (they are whole components).
fn check_portals(cover: &JointCover, stars: &Stars) {
    let mesh = &cover.mesh;
    // Edges inside free space, from the stars alone.
    let free_edges: BTreeSet<Key> = stars
        .groups
        .iter()
        .filter(|(key, n, cells)| {
            *n == 2 && cells.iter().all(|&c| mesh.is_free(c)) && !stars.on_hull(key)
        })
        .map(|(key, _, _)| *key)
        .collect();
    let mut of_region: Vec<Vec<u32>> = vec![Vec::new(); cover.regions.len()];
    // Sub-simplex -> portals whose faces contain it (vertex in 2D, edge in 3D).
    let mut touches: BTreeMap<Key, BTreeSet<u32>> = BTreeMap::new();
    for (i, p) in cover.portals.iter().enumerate() {
        assert_eq!(p.id.0 as usize, i);
        let [a, b] = p.regions;
        assert!(a < b);
        of_region[a.0 as usize].push(i as u32);
        of_region[b.0 as usize].push(i as u32);
        assert!(!p.faces.is_empty());
        let mut parent: Vec<u32> = (0..p.faces.len() as u32).collect();
        let mut first: BTreeMap<Key, u32> = BTreeMap::new();
        let mut width: f64 = 0.0;
        for (fi, &(c, k)) in p.faces.iter().enumerate() {
            let nb = mesh.neighbors[c as usize][k as usize];
            assert_ne!(nb, NONE);
            assert_eq!(
                cover.region_of[c as usize], a.0,
                "portal {i} face on the wrong side"
            );
            assert_eq!(
                cover.region_of[nb as usize], b.0,
                "portal {i} face on the wrong side"
            );
            assert_eq!(cover.face_portal[c as usize][k as usize], i as u32);
            let back = (0..mesh.arity())
                .find(|&j| mesh.neighbors[nb as usize][j] == c)
                .unwrap();
            assert_eq!(cover.face_portal[nb as usize][back], i as u32);
            let f = mesh.face(c, k as usize);
            for x in 0..f.len() {
                for y in x + 1..f.len() {
                    let (u, v) = (mesh.points[f[x] as usize], mesh.points[f[y] as usize]);
                    let d = ((u[0] - v[0]).powi(2) + (u[1] - v[1]).powi(2) + (u[2] - v[2]).powi(2))
                        .sqrt();
                    width = width.max(d);
                }
            }
            // 2D: every vertex is on an obstacle, so a portal is one edge (no sub-faces join
            // edges); 3D: faces sharing an edge inside free space are joined through it.
            let subs: Vec<Key> = if cover.dim() == 2 {
                assert_eq!(p.faces.len(), 1, "2D portal {i} has several edges");
                Vec::new()
            } else {
                [
                    key_of(&[f[0], f[1]]),
                    key_of(&[f[1], f[2]]),
                    key_of(&[f[0], f[2]]),
                ]
                .into_iter()
                .filter(|key| free_edges.contains(key))
                .collect()
            };
            for s in subs {
                touches.entry(s).or_default().insert(i as u32);
                match first.get(&s) {
                    Some(&j) => union(&mut parent, fi as u32, j),
                    None => {
                        first.insert(s, fi as u32);
                    }
                }
            }
        }
        let root = find(&mut parent, 0);
        for fi in 0..p.faces.len() as u32 {
            assert_eq!(find(&mut parent, fi), root, "portal {i} is not connected");
        }
        assert!((width - p.width).abs() <= 1e-12 * width, "portal {i} width");
    }
    for set in touches.values() {
        let v: Vec<u32> = set.iter().copied().collect();
        for x in 0..v.len() {
            for y in x + 1..v.len() {
                assert_ne!(
                    cover.portals[v[x] as usize].regions, cover.portals[v[y] as usize].regions,
                    "portals {} and {} of one region pair touch",
                    v[x], v[y]
                );
            }
        }
    }
    for (r, list) in of_region.iter().enumerate() {
        let ids: Vec<u32> = cover.regions[r].portals.iter().map(|p| p.0).collect();
        assert_eq!(&ids, list, "portal list of region {r}");
    }
    let _ = stars;
}

/// `G_A`'s edges and triangles are exactly the pairs and triples inside some region's set, and
/// `without(a)` leaves exactly the faces not containing `a`.
fn check_obstacle_graph(cover: &JointCover) {
    let g = &cover.obstacle_graph;
    let all: Vec<ObstacleId> = cover.obstacles.iter().map(|o| o.id).collect();
    assert_eq!(g.vertices, all);
    let mut pairs = BTreeSet::new();
    let mut triples = BTreeSet::new();
    for r in &cover.regions {
        let s = &r.label.obstacles;
        for i in 0..s.len() {
            for j in i + 1..s.len() {
                pairs.insert([s[i], s[j]]);
                for k in j + 1..s.len() {
                    triples.insert([s[i], s[j], s[k]]);
                }
            }
        }
    }
    assert_eq!(g.edges(), pairs.iter().copied().collect::<Vec<_>>());
    assert_eq!(g.triangles(), triples.iter().copied().collect::<Vec<_>>());
    for &a in &all {
        let h = g.without(a);
        assert_eq!(
            h.vertices,
            all.iter().copied().filter(|&v| v != a).collect::<Vec<_>>()
        );
        let want_e: Vec<_> = pairs.iter().copied().filter(|e| !e.contains(&a)).collect();
        let want_t: Vec<_> = triples
            .iter()
            .copied()
            .filter(|t| !t.contains(&a))
            .collect();
        assert_eq!(h.edges(), want_e, "without({a}) edges");
        assert_eq!(h.triangles(), want_t, "without({a}) triangles");
        for e in &want_e {
            assert!(h.adjacent(e[0], e[1]));
        }
    }
    // Components: two obstacles are in one component iff joined by a path of edges.
    let mut parent: Vec<u32> = (0..=all.len() as u32).collect();
    for e in &pairs {
        union(&mut parent, e[0].0, e[1].0);
    }
    let mut groups: BTreeMap<u32, Vec<ObstacleId>> = BTreeMap::new();
    for &v in &all {
        groups.entry(find(&mut parent, v.0)).or_default().push(v);
    }
    let mut want: Vec<Vec<ObstacleId>> = groups.into_values().collect();
    want.sort();
    let mut got = g.components();
    got.sort();
    assert_eq!(got, want);
}

// ---------------------------------------------------------------------------------------------
// Geometric checks: 2D, exact
// ---------------------------------------------------------------------------------------------

type Q = BigRational;

fn q(x: f64) -> Q {
    Q::from_float(x).unwrap()
}

fn orient_q(a: &[Q; 2], b: &[Q; 2], c: &[Q; 2]) -> Q {
    (&b[0] - &a[0]) * (&c[1] - &a[1]) - (&b[1] - &a[1]) * (&c[0] - &a[0])
}

/// Area of `tri ∩ poly` exactly: `poly` (counter-clockwise, simple) clipped by the three
/// half-planes of the counter-clockwise triangle (Sutherland–Hodgman). The clipped polygon may
/// have degenerate bridges where `poly` is concave, but its signed area is the integral of the
/// winding number over the triangle, i.e. the area of the intersection.
fn clipped_area(tri: &[[Q; 2]; 3], poly: &[[Q; 2]]) -> Q {
    let mut cur: Vec<[Q; 2]> = poly.to_vec();
    for i in 0..3 {
        let (a, b) = (&tri[i], &tri[(i + 1) % 3]);
        let sides: Vec<Q> = cur.iter().map(|p| orient_q(a, b, p)).collect();
        let mut next = Vec::with_capacity(cur.len() + 2);
        for j in 0..cur.len() {
            let k = (j + 1) % cur.len();
            let (sp, sr) = (&sides[j], &sides[k]);
            if !sp.is_negative() {
                next.push(cur[j].clone());
            }
            if (sp.is_positive() && sr.is_negative()) || (sp.is_negative() && sr.is_positive()) {
                let t = sp / (sp - sr);
                next.push([
                    &cur[j][0] + (&cur[k][0] - &cur[j][0]) * &t,
                    &cur[j][1] + (&cur[k][1] - &cur[j][1]) * &t,
                ]);
            }
        }
        cur = next;
        if cur.len() < 3 {
            return Q::zero();
        }
    }
    let mut twice = Q::zero();
    for j in 0..cur.len() {
        let k = (j + 1) % cur.len();
        twice += &cur[j][0] * &cur[k][1] - &cur[k][0] * &cur[j][1];
    }
    twice / Q::from_integer(2.into())
}

/// Where `p` is relative to a simple polygon, exactly: 1 inside, 0 on the boundary, -1 outside.
fn point_in_polygon_q(poly: &[[Q; 2]], p: &[Q; 2]) -> i8 {
    let n = poly.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (&poly[i], &poly[(i + 1) % n]);
        let o = orient_q(a, b, p);
        let within =
            |k: usize| std::cmp::min(&a[k], &b[k]) <= &p[k] && &p[k] <= std::cmp::max(&a[k], &b[k]);
        if o.is_zero() && within(0) && within(1) {
            return 0;
        }
        // Crossing number with the ray to +x.
        if (a[1] > p[1]) != (b[1] > p[1]) {
            // x of the edge at p's height, compared without division.
            let lhs = (&p[0] - &a[0]) * (&b[1] - &a[1]);
            let rhs = (&b[0] - &a[0]) * (&p[1] - &a[1]);
            let left = if b[1] > a[1] { lhs < rhs } else { lhs > rhs };
            if left {
                inside = !inside;
            }
        }
    }
    if inside { 1 } else { -1 }
}

/// Half a unit in the last place of the largest coordinate: how far a computed sample may lie
/// off the obstacle edge it was interpolated on (times a safety factor of 8).
fn rounding(size: &[f64]) -> f64 {
    8.0 * size.iter().fold(1.0f64, |a, &b| a.max(b)) * f64::EPSILON
}

/// Exact geometric checks of a 2D cover against the generated shapes:
/// * no free triangle's interior meets an obstacle's: the exact area of their intersection is
///   0 for boxes, and at most the sliver that rounded samples allow (triangle perimeter ×
///   [`rounding`]) for polygons, whose interpolated samples cannot lie exactly on their edges;
///   a free triangle's exact centroid is never strictly inside an obstacle;
/// * every obstacle triangle lies in its obstacle (same tolerance), and the obstacle triangles
///   of each obstacle add up to its area;
/// * vertex owners: every obstacle whose boundary passes exactly through a vertex owns it, and
///   every owner's boundary is within rounding of it;
/// * the free measure is the box minus the shapes' areas.
pub fn check_geometry2(s: &Scene2, scene: &Scene, cover: &JointCover) {
    let mesh = &cover.mesh;
    let polys = s.polygons();
    let is_box: Vec<bool> = s
        .obstacles
        .iter()
        .map(|o| matches!(o, Shape2::Box { .. }))
        .collect();
    let qpolys: Vec<Vec<[Q; 2]>> = polys
        .iter()
        .map(|p| p.iter().map(|v| [q(v[0]), q(v[1])]).collect())
        .collect();
    let bbox: Vec<([f64; 2], [f64; 2])> = polys
        .iter()
        .map(|p| {
            let mut lo = [f64::INFINITY; 2];
            let mut hi = [f64::NEG_INFINITY; 2];
            for v in p {
                for k in 0..2 {
                    lo[k] = lo[k].min(v[k]);
                    hi[k] = hi[k].max(v[k]);
                }
            }
            (lo, hi)
        })
        .collect();
    let eps = rounding(&s.size);
    let qpoints: Vec<[Q; 2]> = mesh.points.iter().map(|p| [q(p[0]), q(p[1])]).collect();
    let mut obstacle_area = vec![0.0; polys.len()];
    for c in 0..mesh.cells.len() as u32 {
        let v = mesh.vertices(c);
        let tri = [
            qpoints[v[0] as usize].clone(),
            qpoints[v[1] as usize].clone(),
            qpoints[v[2] as usize].clone(),
        ];
        let pts: Vec<[f64; 2]> = v
            .iter()
            .map(|&i| [mesh.points[i as usize][0], mesh.points[i as usize][1]])
            .collect();
        let mut tlo = [f64::INFINITY; 2];
        let mut thi = [f64::NEG_INFINITY; 2];
        for p in &pts {
            for k in 0..2 {
                tlo[k] = tlo[k].min(p[k]);
                thi[k] = thi[k].max(p[k]);
            }
        }
        let perimeter: f64 = (0..3)
            .map(|i| {
                let (a, b) = (pts[i], pts[(i + 1) % 3]);
                ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
            })
            .sum();
        let slack = q(perimeter * eps);
        let three = Q::from_integer(3.into());
        let centroid = [
            (&tri[0][0] + &tri[1][0] + &tri[2][0]) / &three,
            (&tri[0][1] + &tri[1][1] + &tri[2][1]) / &three,
        ];
        let area_t = orient_q(&tri[0], &tri[1], &tri[2]) / Q::from_integer(2.into());
        match mesh.kind[c as usize] {
            CellKind::Free => {
                for (i, p) in qpolys.iter().enumerate() {
                    let (lo, hi) = bbox[i];
                    if thi[0] <= lo[0] || hi[0] <= tlo[0] || thi[1] <= lo[1] || hi[1] <= tlo[1] {
                        continue;
                    }
                    let overlap = clipped_area(&tri, p);
                    if is_box[i] {
                        assert!(
                            overlap.is_zero(),
                            "free cell {c} {pts:?} overlaps box obstacle {} by {}",
                            i + 1,
                            f64_of(&overlap)
                        );
                    } else {
                        assert!(
                            overlap <= slack,
                            "free cell {c} {pts:?} overlaps polygon obstacle {} by {}",
                            i + 1,
                            f64_of(&overlap)
                        );
                    }
                    assert_ne!(
                        point_in_polygon_q(p, &centroid),
                        1,
                        "free cell {c} {pts:?} has its centroid inside obstacle {}",
                        i + 1
                    );
                }
            }
            CellKind::Obstacle(id) => {
                let i = id.0 as usize - 1;
                assert!(i < polys.len(), "cell {c} is inside wall {id}");
                let inside = clipped_area(&tri, &qpolys[i]);
                let missing = &area_t - &inside;
                if is_box[i] {
                    assert!(
                        missing.is_zero(),
                        "obstacle cell {c} {pts:?} leaves box {id}"
                    );
                } else {
                    assert!(
                        missing <= slack,
                        "obstacle cell {c} {pts:?} leaves polygon {id}"
                    );
                }
                assert_eq!(point_in_polygon_q(&qpolys[i], &centroid), 1);
                obstacle_area[i] += mesh.measure(c);
            }
        }
    }
    for (i, p) in polys.iter().enumerate() {
        let a = signed_area2(p);
        assert!(
            (obstacle_area[i] - a).abs() <= 1e-9 * a,
            "obstacle {} has cells of area {} for area {a}",
            i + 1,
            obstacle_area[i]
        );
    }
    let free = s.free_area();
    assert!((cover.free_measure - free).abs() <= 1e-12 * free);

    // Owners.
    let wall_ids = wall_ids2(s, scene);
    let tol = 1e-9 * (s.size[0].hypot(s.size[1]));
    for v in 0..mesh.points.len() as u32 {
        let p = [mesh.points[v as usize][0], mesh.points[v as usize][1]];
        let owners: BTreeSet<ObstacleId> = mesh.owners(v).iter().copied().collect();
        let mut exact = BTreeSet::new();
        let mut near = BTreeSet::new();
        for (i, poly) in polys.iter().enumerate() {
            let n = poly.len();
            let mut d = f64::INFINITY;
            for e in 0..n {
                let (a, b) = (poly[e], poly[(e + 1) % n]);
                if orient2d(&a, &b, &p) == 0.0
                    && a[0].min(b[0]) <= p[0]
                    && p[0] <= a[0].max(b[0])
                    && a[1].min(b[1]) <= p[1]
                    && p[1] <= a[1].max(b[1])
                {
                    exact.insert(ObstacleId(i as u32 + 1));
                }
                d = d.min(point_segment(&p, &a, &b));
            }
            if d <= tol {
                near.insert(ObstacleId(i as u32 + 1));
            }
        }
        for (side, id) in &wall_ids {
            let (axis, at) = *side;
            if p[axis] == at {
                exact.insert(*id);
            }
            if (p[axis] - at).abs() <= tol {
                near.insert(*id);
            }
        }
        assert!(
            exact.is_subset(&owners),
            "vertex {v} {p:?} lies on {exact:?} but is owned by {owners:?}"
        );
        assert!(
            owners.is_subset(&near),
            "vertex {v} {p:?} is owned by {owners:?} but only near {near:?}"
        );
    }
}

fn f64_of(x: &Q) -> f64 {
    use num_traits::ToPrimitive;
    x.to_f64().unwrap_or(f64::NAN)
}

fn point_segment(p: &[f64; 2], a: &[f64; 2], b: &[f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((p[0] - a[0] - t * d[0]).powi(2) + (p[1] - a[1] - t * d[1]).powi(2)).sqrt()
}

/// The walls of a generated 2D scene as ((axis, coordinate), id), by the names the format
/// gives them.
fn wall_ids2(s: &Scene2, scene: &Scene) -> Vec<((usize, f64), ObstacleId)> {
    let sides = [
        ("x-min", (0, 0.0)),
        ("x-max", (0, s.size[0])),
        ("y-min", (1, 0.0)),
        ("y-max", (1, s.size[1])),
    ];
    match s.walls {
        "split" => sides
            .iter()
            .map(|(n, side)| (*side, scene.id_of(&format!("wall-{n}")).unwrap()))
            .collect(),
        "single" => {
            let id = scene.id_of("walls").unwrap();
            sides.iter().map(|(_, side)| (*side, id)).collect()
        }
        _ => Vec::new(),
    }
}

// ---------------------------------------------------------------------------------------------
// Geometric checks: 3D boxes, with a rounding tolerance
// ---------------------------------------------------------------------------------------------

/// Geometric checks of a 3D cover of boxes: for every free tetrahedron, its centroid, face
/// centroids and edge midpoints are not inside any box by more than `1e-9` of the diagonal
/// (the tolerance build3.rs uses for rounded probes); for an obstacle tetrahedron they are not
/// outside its box by more; vertex owners are the boxes and walls within that tolerance; the
/// free measure is the box minus the boxes' volumes.
pub fn check_geometry3(s: &Scene3, scene: &Scene, cover: &JointCover) {
    let mesh = &cover.mesh;
    let diag = (s.size[0].powi(2) + s.size[1].powi(2) + s.size[2].powi(2)).sqrt();
    let tol = 1e-9 * diag;
    // Signed depth of p inside box (lo, hi): positive inside, negative outside (per axis min).
    let depth = |p: &[f64; 3], lo: &[f64; 3], hi: &[f64; 3]| {
        (0..3)
            .map(|k| (p[k] - lo[k]).min(hi[k] - p[k]))
            .fold(f64::INFINITY, f64::min)
    };
    for c in 0..mesh.cells.len() as u32 {
        let v = mesh.vertices(c);
        let pts: Vec<[f64; 3]> = v.iter().map(|&i| mesh.points[i as usize]).collect();
        let mean = |ix: &[usize]| {
            let mut m = [0.0; 3];
            for &i in ix {
                for k in 0..3 {
                    m[k] += pts[i][k];
                }
            }
            m.map(|x| x / ix.len() as f64)
        };
        let mut probes = vec![mean(&[0, 1, 2, 3])];
        for skip in 0..4 {
            let ix: Vec<usize> = (0..4).filter(|&k| k != skip).collect();
            probes.push(mean(&ix));
        }
        for i in 0..4 {
            for j in i + 1..4 {
                probes.push(mean(&[i, j]));
            }
        }
        match mesh.kind[c as usize] {
            CellKind::Free => {
                for (b, (lo, hi)) in s.boxes.iter().enumerate() {
                    for p in &probes {
                        assert!(
                            depth(p, lo, hi) <= tol,
                            "free tetrahedron {c} {pts:?}: probe {p:?} is inside box {}",
                            b + 1
                        );
                    }
                }
            }
            CellKind::Obstacle(id) => {
                let i = id.0 as usize - 1;
                assert!(i < s.boxes.len(), "cell {c} inside wall {id}");
                let (lo, hi) = &s.boxes[i];
                for p in &probes {
                    assert!(
                        depth(p, lo, hi) >= -tol,
                        "obstacle tetrahedron {c} {pts:?}: probe {p:?} is outside box {id}"
                    );
                }
            }
        }
    }
    let free = s.free_volume();
    assert!((cover.free_measure - free).abs() <= 1e-12 * free);
    // Owners: within tolerance (a little slack either way for the distance computations).
    let walls: Vec<((usize, f64), ObstacleId)> = {
        let mut sides = Vec::new();
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            sides.push(((k, 0.0), format!("wall-{axis}-min")));
            sides.push(((k, s.size[k]), format!("wall-{axis}-max")));
        }
        match s.walls {
            "split" => sides
                .into_iter()
                .map(|(side, n)| (side, scene.id_of(&n).unwrap()))
                .collect(),
            "single" => {
                let id = scene.id_of("walls").unwrap();
                sides.into_iter().map(|(side, _)| (side, id)).collect()
            }
            _ => Vec::new(),
        }
    };
    for v in 0..mesh.points.len() as u32 {
        let p = mesh.points[v as usize];
        let owners: BTreeSet<ObstacleId> = mesh.owners(v).iter().copied().collect();
        let mut must = BTreeSet::new();
        let mut may = BTreeSet::new();
        for (b, (lo, hi)) in s.boxes.iter().enumerate() {
            let d = depth(&p, lo, hi);
            // Distance to the surface: |depth| inside; outside, the distance to the box.
            let outside: f64 = (0..3)
                .map(|k| (lo[k] - p[k]).max(p[k] - hi[k]).max(0.0).powi(2))
                .sum::<f64>()
                .sqrt();
            let dist = if d >= 0.0 { d } else { outside };
            if dist <= 0.5 * tol {
                must.insert(ObstacleId(b as u32 + 1));
            }
            if dist <= 2.0 * tol {
                may.insert(ObstacleId(b as u32 + 1));
            }
        }
        for ((axis, at), id) in &walls {
            let d = (p[*axis] - at).abs();
            if d <= 0.5 * tol {
                must.insert(*id);
            }
            if d <= 2.0 * tol {
                may.insert(*id);
            }
        }
        assert!(
            must.is_subset(&owners),
            "vertex {v} {p:?} on {must:?}, owned by {owners:?}"
        );
        assert!(
            owners.is_subset(&may),
            "vertex {v} {p:?} owned by {owners:?}, near {may:?}"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Walks
// ---------------------------------------------------------------------------------------------

/// Whether `p` lies in the closed cell `c`, exactly.
pub fn cell_contains(cover: &JointCover, c: u32, p: &[f64]) -> bool {
    let mesh = &cover.mesh;
    let v = mesh.vertices(c);
    let pt = |i: usize| mesh.points[v[i] as usize];
    if cover.dim() == 2 {
        let p2 = [p[0], p[1]];
        (0..3).all(|k| {
            let a = pt((k + 1) % 3);
            let b = pt((k + 2) % 3);
            orient2d(&[a[0], a[1]], &[b[0], b[1]], &p2) >= 0.0
        })
    } else {
        let p3 = [p[0], p[1], p[2]];
        (0..4).all(|k| {
            let mut q4 = [pt(0), pt(1), pt(2), pt(3)];
            q4[k] = p3;
            orient3d(&q4[0], &q4[1], &q4[2], &q4[3]) >= 0.0
        })
    }
}

/// Checks a traced walk: it starts where `locate(p)` is, every portal crossing leaves the region
/// the walk is in and enters the next step's region, and it ends in `locate(q)`'s region (or
/// obstacle).
pub fn check_walk(cover: &JointCover, p: &[f64], q: &[f64], steps: &[WalkStep], end_cell: u32) {
    let start = cover.locate(p, 0).unwrap();
    let end = cover.locate(q, 0).unwrap();
    assert!(
        cell_contains(cover, end_cell, q),
        "trace ended in a cell not holding q"
    );
    assert!(!steps.is_empty());
    // The start: the located cell may differ when p is on a face, so compare by containment.
    match steps[0] {
        WalkStep::Region(r) => {
            let ok = start.region == Some(r) || point_in_region(cover, p, r.0);
            assert!(ok, "walk starts in region {r:?}, p is in {start:?}");
        }
        WalkStep::Obstacle(_) => {}
        WalkStep::Portal(_) => panic!("walk starts with a portal"),
    }
    let mut here: Option<u32> = match steps[0] {
        WalkStep::Region(r) => Some(r.0),
        _ => None,
    };
    let mut i = 1;
    while i < steps.len() {
        match steps[i] {
            WalkStep::Portal(x) => {
                let [a, b] = cover.portals[x.portal.0 as usize].regions;
                let (from, to) = if x.forward { (a, b) } else { (b, a) };
                assert_eq!(here, Some(from.0), "portal crossing from the wrong region");
                assert!(i + 1 < steps.len(), "walk ends on a portal");
                assert_eq!(
                    steps[i + 1],
                    WalkStep::Region(to),
                    "portal not followed by its region"
                );
                here = Some(to.0);
                i += 2;
            }
            WalkStep::Region(r) => {
                here = Some(r.0);
                i += 1;
            }
            WalkStep::Obstacle(_) => {
                here = None;
                i += 1;
            }
        }
    }
    let end_region = cover.cell_region(end_cell).map(|r| r.0);
    if end_region.is_some() {
        assert_eq!(
            here, end_region,
            "walk ends in another region than its end cell"
        );
    }
    let _ = end;
}

fn point_in_region(cover: &JointCover, p: &[f64], r: u32) -> bool {
    (0..cover.mesh.cells.len() as u32)
        .any(|c| cover.region_of[c as usize] == r && cell_contains(cover, c, p))
}

// ---------------------------------------------------------------------------------------------
// Signatures for stability and determinism
// ---------------------------------------------------------------------------------------------

/// Region labels, portal label pairs (as a multiset) and `G_A`'s simplices.
pub type Signature = (
    BTreeSet<String>,
    Vec<(String, String)>,
    Vec<Vec<ObstacleId>>,
);

/// The parts of a cover that must not change under small perturbations.
pub fn signature(cover: &JointCover) -> Signature {
    let labels = cover.regions.iter().map(|r| r.label.to_string()).collect();
    let mut portals: Vec<(String, String)> = cover
        .portals
        .iter()
        .map(|p| {
            let a = cover.regions[p.regions[0].0 as usize].label.to_string();
            let b = cover.regions[p.regions[1].0 as usize].label.to_string();
            if a <= b { (a, b) } else { (b, a) }
        })
        .collect();
    portals.sort();
    (labels, portals, cover.obstacle_graph.simplices.clone())
}

/// What differs between two signatures, for messages.
pub fn signature_diff(a: &Signature, b: &Signature) -> String {
    let labels: Vec<_> = a.0.symmetric_difference(&b.0).collect();
    let pa: BTreeSet<_> = a.1.iter().collect();
    let pb: BTreeSet<_> = b.1.iter().collect();
    let portals: Vec<_> = pa.symmetric_difference(&pb).collect();
    format!(
        "labels only in one: {labels:?}; portal pairs only in one: {portals:?}; portal counts {} vs {}; G_A equal: {}",
        a.1.len(),
        b.1.len(),
        a.2 == b.2
    )
}

/// The report JSON without `stats.seconds`.
pub fn report_without_time(cover: &JointCover) -> serde_json::Value {
    let mut v: serde_json::Value =
        serde_json::from_str(&DecompositionReport::new(cover).to_json()).unwrap();
    v["stats"].as_object_mut().unwrap().remove("seconds");
    v
}

// ---------------------------------------------------------------------------------------------
// Incremental updates
// ---------------------------------------------------------------------------------------------

/// An updated cover equals a rebuild bit for bit (both use the canonical numbering):
/// points, cells, neighbours, kinds, owners, the region of every cell, the portal of every
/// face, every region and portal with its id, `S_W` and `G_A`.
pub fn identical(inc: &JointCover, fresh: &JointCover) -> Result<(), TestCaseError> {
    let (m, f) = (&inc.mesh, &fresh.mesh);
    let bits =
        |p: &[[f64; 3]]| -> Vec<[u64; 3]> { p.iter().map(|x| x.map(f64::to_bits)).collect() };
    prop_assert!(bits(&m.points) == bits(&f.points), "points");
    prop_assert!(m.cells == f.cells, "cells");
    prop_assert!(m.neighbors == f.neighbors, "neighbours");
    prop_assert!(m.kind == f.kind, "cell kinds");
    prop_assert!(
        m.owner_start == f.owner_start && m.owner_ids == f.owner_ids,
        "owners"
    );
    prop_assert!(inc.region_of == fresh.region_of, "region of each cell");
    prop_assert!(inc.face_portal == fresh.face_portal, "portal of each face");
    prop_assert_eq!(inc.regions.len(), fresh.regions.len());
    for (x, y) in inc.regions.iter().zip(&fresh.regions) {
        let same = x.id == y.id
            && x.label == y.label
            && x.measure.to_bits() == y.measure.to_bits()
            && x.centroid.map(f64::to_bits) == y.centroid.map(f64::to_bits)
            && x.cells == y.cells
            && x.contractible == y.contractible
            && x.split == y.split
            && x.hole == y.hole
            && x.portals == y.portals;
        prop_assert!(same, "region {:?} vs {:?}", x, y);
    }
    prop_assert_eq!(inc.portals.len(), fresh.portals.len());
    for (x, y) in inc.portals.iter().zip(&fresh.portals) {
        let same = x.id == y.id
            && x.regions == y.regions
            && x.faces == y.faces
            && x.width.to_bits() == y.width.to_bits()
            && x.centroid.map(f64::to_bits) == y.centroid.map(f64::to_bits);
        prop_assert!(same, "portal {:?} vs {:?}", x, y);
    }
    prop_assert!(inc.complex == fresh.complex, "S_W");
    prop_assert!(inc.obstacle_graph == fresh.obstacle_graph, "G_A");
    // (Names differ: the generated scene files name obstacles by position.)
    let ids = |c: &JointCover| c.obstacles.iter().map(|o| o.id).collect::<Vec<_>>();
    prop_assert!(ids(inc) == ids(fresh), "obstacle ids");
    prop_assert!(
        inc.free_measure.to_bits() == fresh.free_measure.to_bits(),
        "free measure"
    );
    Ok(())
}
