//! The `finer-robot/1` JSON description of a robot's `S_B` (SPEC section 5).

use serde::Serialize;

use crate::error::Result;
use crate::robot::Robot;

/// One key point in the report.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ReportKeyPoint {
    /// Key-point name.
    pub name: String,
    /// Position (`dim()` coordinates).
    pub position: Vec<f64>,
}

/// One chain in the report.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ReportChain {
    /// Key-point indices along the chain.
    pub key_points: Vec<usize>,
    /// Whether the chain is a cycle.
    pub closed: bool,
}

/// `{"format": "finer-robot/1", "key_points", "bonds", "chains"}`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RobotReport {
    /// Always `"finer-robot/1"`.
    pub format: &'static str,
    /// Key points with positions at the reported configuration.
    pub key_points: Vec<ReportKeyPoint>,
    /// Bonds as key-point index pairs.
    pub bonds: Vec<[usize; 2]>,
    /// The maximal chains.
    pub chains: Vec<ReportChain>,
}

/// The report of `robot` at configuration `q` (the CLI uses the reference configuration: zero,
/// clamped into the joint limits).
///
/// # Errors
/// A bad configuration.
pub fn robot_report(robot: &Robot, q: &[f64]) -> Result<RobotReport> {
    let pos = robot.positions_vec(q)?;
    let dim = robot.dim();
    Ok(RobotReport {
        format: "finer-robot/1",
        key_points: robot
            .key_points()
            .iter()
            .zip(&pos)
            .map(|(k, p)| ReportKeyPoint {
                name: k.name.clone(),
                position: p[..dim].iter().map(|v| clean(*v)).collect(),
            })
            .collect(),
        bonds: robot.bonds().iter().map(|b| [b.a, b.b]).collect(),
        chains: robot
            .chains()
            .iter()
            .map(|c| ReportChain {
                key_points: c.key_points.clone(),
                closed: c.closed,
            })
            .collect(),
    })
}

/// Rounds away floating-point dust (1e-17 → 0) so outputs are stable and readable.
fn clean(v: f64) -> f64 {
    let r = (v * 1e12).round() / 1e12;
    if r == 0.0 { 0.0 } else { r }
}
