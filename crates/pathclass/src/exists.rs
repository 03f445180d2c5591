//! Path existence with certificates (SPEC section 3; the paper's Section 5 procedure).
//!
//! A body of clearance radius `r` (a disc, or a chain of capsule links of radius `r`: its key
//! points are such discs) must keep every point of its centre's path at distance `r` from the
//! obstacles. Its centre moves from region to region across faces of the joint cover's cells,
//! and every cell vertex lies on an obstacle. Crossing a Delaunay edge `ab` at `x` puts the
//! centre within `|ab| / 2` of `a` or `b`, so edges shorter than `2r` cannot be crossed; a
//! region whose cells' circumradii are all below `r` has no point with clearance `r`. Linking
//! regions through every edge they share (in 3D also edges where regions meet without a common
//! face) that is at least `2r` long over-approximates where the centre can go, so when the
//! start's and the goal's regions are not linked no path exists: a sound "no". The certificate
//! is the cut — the impassable portals (and regions) around the start's reachable set.

use std::collections::{BTreeSet, VecDeque};

use finer_jointcover::mesh::NONE;
use finer_jointcover::{JointCover, PortalId, RegionId};
use serde::Serialize;

use crate::ClassError;
use crate::enumerate::region_clearance;

/// The answer of the existence test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Existence {
    /// Whether a path may exist (`false` is a proof that none does).
    pub possible: bool,
    /// The start's region.
    pub start_region: u32,
    /// The goal's region.
    pub goal_region: u32,
    /// The clearance radius tested.
    pub radius: f64,
    /// When no path exists: the impassable portals on the boundary of the start's reachable
    /// regions, with their widths.
    pub cut: Vec<CutPortal>,
    /// When no path exists: regions next to the reachable ones that are too tight to enter.
    pub tight_regions: Vec<u32>,
    /// Regions reachable from the start.
    pub reachable: Vec<u32>,
}

/// An impassable portal of a certificate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CutPortal {
    /// The portal.
    pub portal: u32,
    /// Its two regions.
    pub regions: [u32; 2],
    /// Its width (the longest Delaunay edge across it), below `2 * radius`.
    pub width: f64,
}

fn len(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Tests whether a body of clearance radius `radius` can possibly move its centre from `start`
/// to `goal` (workspace points).
///
/// # Errors
/// The start or goal is outside the workspace or inside an obstacle.
pub fn path_may_exist(
    cover: &JointCover,
    start: &[f64],
    goal: &[f64],
    radius: f64,
) -> Result<Existence, ClassError> {
    let region_at = |p: &[f64], index: usize| -> Result<RegionId, ClassError> {
        let at = cover.locate(p, 0).map_err(|e| ClassError::Waypoint {
            index,
            problem: e.to_string(),
        })?;
        match (at.region, at.obstacle) {
            (Some(r), _) => Ok(r),
            (None, Some(o)) => Err(ClassError::in_obstacle(cover, o).at_waypoint(index)),
            (None, None) => Err(ClassError::Configuration("no region".into())),
        }
    };
    let rs = region_at(start, 0)?;
    let rg = region_at(goal, 1)?;
    let n = cover.regions.len();
    let clearance = region_clearance(cover);
    let usable = |r: usize| r == rs.0 as usize || r == rg.0 as usize || clearance[r] >= radius;
    let links = region_links(cover, 2.0 * radius);
    let mut reached = vec![false; n];
    let mut queue = VecDeque::new();
    reached[rs.0 as usize] = true;
    queue.push_back(rs.0 as usize);
    while let Some(r) = queue.pop_front() {
        for &other in &links[r] {
            let o = other as usize;
            if !reached[o] && usable(o) {
                reached[o] = true;
                queue.push_back(o);
            }
        }
    }
    let possible = reached[rg.0 as usize];
    let mut cut = Vec::new();
    let mut tight = BTreeSet::new();
    if !possible {
        for p in &cover.portals {
            let [a, b] = p.regions.map(|r| r.0 as usize);
            if reached[a] != reached[b] {
                let outside = if reached[a] { b } else { a };
                if p.width < 2.0 * radius {
                    cut.push(CutPortal {
                        portal: p.id.0,
                        regions: [a as u32, b as u32],
                        width: p.width,
                    });
                } else if !usable(outside) {
                    tight.insert(outside as u32);
                }
            }
        }
    }
    Ok(Existence {
        possible,
        start_region: rs.0,
        goal_region: rg.0,
        radius,
        cut,
        tight_regions: tight.into_iter().collect(),
        reachable: (0..n as u32).filter(|&r| reached[r as usize]).collect(),
    })
}

/// Pairs of regions a centre can pass between: regions sharing a cell edge of length at least
/// `min_edge` (the face itself in 2D; in 3D any edge both regions have cells around).
fn region_links(cover: &JointCover, min_edge: f64) -> Vec<Vec<u32>> {
    let mesh = &cover.mesh;
    let n = cover.regions.len();
    let mut links: Vec<BTreeSet<u32>> = vec![BTreeSet::new(); n];
    let mut link = |a: u32, b: u32| {
        if a != b {
            links[a as usize].insert(b);
            links[b as usize].insert(a);
        }
    };
    if mesh.dim == 2 {
        for p in &cover.portals {
            let wide = p.faces.iter().any(|&(c, k)| {
                let (f, _) = mesh.face_array(c, k as usize);
                len(&mesh.points[f[0] as usize], &mesh.points[f[1] as usize]) >= min_edge
            });
            if wide {
                link(p.regions[0].0, p.regions[1].0);
            }
        }
    } else {
        // Every long edge links all free regions around it.
        let mut edges: Vec<((u32, u32), u32)> = Vec::new();
        for c in 0..mesh.cells.len() as u32 {
            let r = cover.region_of[c as usize];
            if r == NONE {
                continue;
            }
            let v = mesh.vertices(c);
            for i in 0..4 {
                for j in i + 1..4 {
                    let (a, b) = (v[i].min(v[j]), v[i].max(v[j]));
                    if len(&mesh.points[a as usize], &mesh.points[b as usize]) >= min_edge {
                        edges.push(((a, b), r));
                    }
                }
            }
        }
        edges.sort_unstable();
        for group in edges.chunk_by(|x, y| x.0 == y.0) {
            let mut regions: Vec<u32> = group.iter().map(|x| x.1).collect();
            regions.dedup();
            for i in 0..regions.len() {
                for j in i + 1..regions.len() {
                    link(regions[i], regions[j]);
                }
            }
        }
    }
    links.into_iter().map(|s| s.into_iter().collect()).collect()
}

/// The portals of a certificate, for drawing.
pub fn cut_portals(e: &Existence) -> Vec<PortalId> {
    e.cut.iter().map(|c| PortalId(c.portal)).collect()
}
