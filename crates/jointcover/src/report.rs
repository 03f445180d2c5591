//! The `finer-decomposition/1` JSON report of a joint cover (SPEC section 5).

use serde::Serialize;

use crate::cover::JointCover;

/// The `finer-decomposition/1` document.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct DecompositionReport {
    /// Always `"finer-decomposition/1"`.
    pub format: &'static str,
    /// 2 or 3.
    pub dim: usize,
    /// Sampling resolution used.
    pub resolution: f64,
    /// Obstacles and walls.
    pub obstacles: Vec<ObstacleEntry>,
    /// Regions in label order.
    pub regions: Vec<RegionEntry>,
    /// Portals.
    pub portals: Vec<PortalEntry>,
    /// `G_A`'s edges and triangles.
    pub obstacle_graph: ObstacleGraphEntry,
    /// The box's measure minus the obstacles'.
    pub free_measure: f64,
    /// Timing and sizes.
    pub stats: StatsEntry,
}

/// An obstacle in the report.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ObstacleEntry {
    /// Its id.
    pub id: u32,
    /// Its name.
    pub name: String,
}

/// A region in the report.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RegionEntry {
    /// Its id.
    pub id: u32,
    /// Its label, e.g. `"1,5#0"`.
    pub label: String,
    /// Its adjacency set.
    pub obstacles: Vec<u32>,
    /// Area (2D) or volume (3D).
    pub measure: f64,
    /// Whether its Euler characteristic is 1.
    pub contractible: bool,
    /// Number of cells.
    pub simplices: usize,
}

/// A portal in the report.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct PortalEntry {
    /// Its id.
    pub id: u32,
    /// Its two regions.
    pub regions: [u32; 2],
    /// The longest Delaunay edge across it.
    pub width: f64,
}

/// `G_A` in the report.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ObstacleGraphEntry {
    /// Pairs of obstacles sharing a region.
    pub edges: Vec<[u32; 2]>,
    /// Triples of obstacles sharing a region.
    pub triangles: Vec<[u32; 3]>,
}

/// Build figures in the report.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct StatsEntry {
    /// Seconds to decompose.
    pub seconds: f64,
    /// Triangulation vertices.
    pub points: usize,
    /// Cells.
    pub simplices: usize,
}

impl DecompositionReport {
    /// The report of a cover.
    pub fn new(cover: &JointCover) -> Self {
        DecompositionReport {
            format: "finer-decomposition/1",
            dim: cover.dim(),
            resolution: cover.resolution,
            obstacles: cover
                .obstacles
                .iter()
                .map(|o| ObstacleEntry {
                    id: o.id.0,
                    name: o.name.clone(),
                })
                .collect(),
            regions: cover
                .regions
                .iter()
                .map(|r| RegionEntry {
                    id: r.id.0,
                    label: r.label.to_string(),
                    obstacles: r.label.obstacles.iter().map(|o| o.0).collect(),
                    measure: r.measure,
                    contractible: r.contractible,
                    simplices: r.cells,
                })
                .collect(),
            portals: cover
                .portals
                .iter()
                .map(|p| PortalEntry {
                    id: p.id.0,
                    regions: [p.regions[0].0, p.regions[1].0],
                    width: p.width,
                })
                .collect(),
            obstacle_graph: ObstacleGraphEntry {
                edges: cover
                    .obstacle_graph
                    .edges()
                    .iter()
                    .map(|e| [e[0].0, e[1].0])
                    .collect(),
                triangles: cover
                    .obstacle_graph
                    .triangles()
                    .iter()
                    .map(|t| [t[0].0, t[1].0, t[2].0])
                    .collect(),
            },
            free_measure: cover.free_measure,
            stats: StatsEntry {
                seconds: cover.stats.seconds,
                points: cover.stats.points,
                simplices: cover.stats.simplices,
            },
        }
    }

    /// Pretty-printed JSON text.
    pub fn to_json(&self) -> String {
        // Serializing plain data with string keys cannot fail.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}
