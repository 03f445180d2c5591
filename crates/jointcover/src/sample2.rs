//! Boundary sampling of a 2D scene: points on every obstacle and wall boundary no farther apart
//! than the resolution, and the boundary pieces between them as constraint segments.
//!
//! Touching obstacles share boundary: a vertex of one may lie on an edge of another, or two
//! edges may overlap. Sampling each obstacle on its own would put two slightly different rounded
//! point sequences on the shared part. So the boundary is first cut into *elementary pieces*
//! at every vertex lying exactly (exact orientation test) on another obstacle's edge; pieces
//! with the same end points are merged, keeping all their owners; only then is each piece
//! subdivided. Every sample therefore knows exactly which obstacles' boundaries it lies on, and
//! each constraint knows on which side each owner's interior is.

use std::collections::{BTreeMap, HashMap};

use smallvec::SmallVec;

use finer_triangulate::predicates::orient2d;

use crate::scene::{ObstacleId, Planar, WallsMode};

/// Which side of a directed boundary piece an owner's interior lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Interior {
    /// Left of the piece's direction.
    Left,
    /// Right of it.
    Right,
    /// Neither (a wall: its "interior" is outside the workspace).
    Outside,
}

/// A constraint segment between two consecutive samples of one elementary piece.
#[derive(Debug, Clone)]
pub(crate) struct BoundarySegment {
    /// Point indices, in the piece's direction.
    pub(crate) ends: [u32; 2],
    /// Owners whose boundary this is, with the side of their interior.
    pub(crate) owners: SmallVec<[(ObstacleId, Interior); 2]>,
}

/// The sampled boundary.
#[derive(Debug, Clone, Default)]
pub(crate) struct Samples2 {
    /// Sample points (distinct).
    pub(crate) points: Vec<[f64; 2]>,
    /// For each point, the obstacles (walls included) whose boundary it lies on, sorted.
    pub(crate) owners: Vec<SmallVec<[ObstacleId; 2]>>,
    /// Constraint segments.
    pub(crate) segments: Vec<BoundarySegment>,
}

/// A directed boundary edge with its owner.
struct Edge {
    a: [f64; 2],
    b: [f64; 2],
    owner: Option<ObstacleId>,
    interior: Interior,
}

pub(crate) fn key(p: &[f64; 2]) -> [u64; 2] {
    // +0.0 folds -0.0 into 0.0 so equal coordinates share a key.
    [(p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits()]
}

/// Samples every obstacle and wall boundary of `plane` at spacing at most `h`.
pub(crate) fn sample(plane: &Planar, walls: WallsMode, h: f64) -> Samples2 {
    let mut edges: Vec<Edge> = Vec::new();
    for poly in &plane.polygons {
        let n = poly.vertices.len();
        for i in 0..n {
            edges.push(Edge {
                a: poly.vertices[i],
                b: poly.vertices[(i + 1) % n],
                owner: Some(poly.id),
                interior: Interior::Left,
            });
        }
    }
    if walls == WallsMode::None {
        // The box only clips: its sides are sampled (so the triangulation covers it) but belong
        // to no obstacle.
        let [x0, y0] = plane.bounds.min;
        let [x1, y1] = plane.bounds.max;
        let corners = [[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
        for i in 0..4 {
            edges.push(Edge {
                a: corners[i],
                b: corners[(i + 1) % 4],
                owner: None,
                interior: Interior::Outside,
            });
        }
    } else {
        for w in &plane.walls {
            edges.push(Edge {
                a: w.a,
                b: w.b,
                owner: Some(w.id),
                interior: Interior::Outside,
            });
        }
    }
    // Break points: every edge end point, tested against every edge it could lie on.
    let mut vertices: Vec<[f64; 2]> = edges.iter().flat_map(|e| [e.a, e.b]).collect();
    vertices.sort_by_key(key);
    vertices.dedup_by(|p, q| key(p) == key(q));
    let grid = VertexGrid::new(&vertices);
    // Elementary pieces keyed by their (ordered) end points.
    let mut pieces: BTreeMap<([u64; 2], [u64; 2]), Piece> = BTreeMap::new();
    for e in &edges {
        let mut breaks: Vec<[f64; 2]> = grid
            .in_box(&e.a, &e.b)
            .filter(|p| {
                key(p) != key(&e.a)
                    && key(p) != key(&e.b)
                    && orient2d(&e.a, &e.b, p) == 0.0
                    && strictly_between(&e.a, &e.b, p)
            })
            .collect();
        let along = |p: &[f64; 2]| (p[0] - e.a[0]).abs() + (p[1] - e.a[1]).abs();
        breaks.sort_by(|p, q| along(p).total_cmp(&along(q)));
        let mut chain = vec![e.a];
        chain.extend(breaks);
        chain.push(e.b);
        for w in chain.windows(2) {
            let (p, q) = (w[0], w[1]);
            // Store each piece once, directed from the smaller key.
            let (lo, hi, flipped) = if key(&p) <= key(&q) {
                (p, q, false)
            } else {
                (q, p, true)
            };
            let piece = pieces.entry((key(&lo), key(&hi))).or_insert_with(|| Piece {
                a: lo,
                b: hi,
                owners: Vec::new(),
            });
            if let Some(owner) = e.owner {
                let side = match (e.interior, flipped) {
                    (Interior::Left, false) | (Interior::Right, true) => Interior::Left,
                    (Interior::Right, false) | (Interior::Left, true) => Interior::Right,
                    (Interior::Outside, _) => Interior::Outside,
                };
                piece.owners.push((owner, side));
            }
        }
    }
    let mut out = Samples2::default();
    // Looked up only; point order follows the (sorted) pieces.
    let mut index: HashMap<[u64; 2], u32> = HashMap::new();
    let mut add = |out: &mut Samples2, p: [f64; 2], owners: &[(ObstacleId, Interior)]| -> u32 {
        let i = *index.entry(key(&p)).or_insert_with(|| {
            out.points.push(p);
            out.owners.push(SmallVec::new());
            (out.points.len() - 1) as u32
        });
        let list = &mut out.owners[i as usize];
        for &(o, _) in owners {
            if !list.contains(&o) {
                list.push(o);
            }
        }
        i
    };
    for piece in pieces.values_mut() {
        piece.owners.sort_unstable();
        piece.owners.dedup();
        let len = ((piece.b[0] - piece.a[0]).powi(2) + (piece.b[1] - piece.a[1]).powi(2)).sqrt();
        let m = ((len / h).ceil() as usize).clamp(1, 1 << 20);
        let mut prev = add(&mut out, piece.a, &piece.owners);
        for k in 1..=m {
            let p = if k == m {
                piece.b
            } else {
                let t = k as f64 / m as f64;
                [
                    piece.a[0] + t * (piece.b[0] - piece.a[0]),
                    piece.a[1] + t * (piece.b[1] - piece.a[1]),
                ]
            };
            let next = add(&mut out, p, &piece.owners);
            if next != prev {
                out.segments.push(BoundarySegment {
                    ends: [prev, next],
                    owners: piece.owners.iter().copied().collect(),
                });
            }
            prev = next;
        }
    }
    for list in &mut out.owners {
        list.sort_unstable();
    }
    out
}

struct Piece {
    a: [f64; 2],
    b: [f64; 2],
    owners: Vec<(ObstacleId, Interior)>,
}

fn strictly_between(a: &[f64; 2], b: &[f64; 2], p: &[f64; 2]) -> bool {
    let inside = |lo: f64, hi: f64, x: f64| (lo < x && x < hi) || (hi < x && x < lo);
    if a[0] != b[0] {
        inside(a[0], b[0], p[0])
    } else {
        inside(a[1], b[1], p[1])
    }
}

/// Vertices bucketed on a uniform grid, to find those inside an edge's bounding box.
struct VertexGrid<'a> {
    vertices: &'a [[f64; 2]],
    lo: [f64; 2],
    cell: f64,
    dims: [usize; 2],
    buckets: Vec<Vec<u32>>,
}

impl<'a> VertexGrid<'a> {
    fn new(vertices: &'a [[f64; 2]]) -> Self {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for p in vertices {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(f64::MIN_POSITIVE);
        let per_side = ((vertices.len() as f64).sqrt().ceil() as usize).clamp(1, 4096);
        let cell = span / per_side as f64;
        let dims = [
            (((hi[0] - lo[0]) / cell) as usize + 1).min(per_side + 1),
            (((hi[1] - lo[1]) / cell) as usize + 1).min(per_side + 1),
        ];
        let mut grid = VertexGrid {
            vertices,
            lo,
            cell,
            dims,
            buckets: vec![Vec::new(); dims[0] * dims[1]],
        };
        for (i, p) in vertices.iter().enumerate() {
            let [cx, cy] = grid.cell_of(p);
            grid.buckets[cy * dims[0] + cx].push(i as u32);
        }
        grid
    }

    fn cell_of(&self, p: &[f64; 2]) -> [usize; 2] {
        let c = |k: usize| {
            let x = ((p[k] - self.lo[k]) / self.cell).floor();
            (x.max(0.0) as usize).min(self.dims[k] - 1)
        };
        [c(0), c(1)]
    }

    /// Vertices in the closed bounding box of `a` and `b`.
    fn in_box(&self, a: &[f64; 2], b: &[f64; 2]) -> impl Iterator<Item = [f64; 2]> + '_ {
        let lo = [a[0].min(b[0]), a[1].min(b[1])];
        let hi = [a[0].max(b[0]), a[1].max(b[1])];
        let [x0, y0] = self.cell_of(&lo);
        let [x1, y1] = self.cell_of(&hi);
        (y0..=y1)
            .flat_map(move |y| (x0..=x1).map(move |x| y * self.dims[0] + x))
            .flat_map(move |c| self.buckets[c].iter())
            .map(move |&i| self.vertices[i as usize])
            .filter(move |p| lo[0] <= p[0] && p[0] <= hi[0] && lo[1] <= p[1] && p[1] <= hi[1])
    }
}
