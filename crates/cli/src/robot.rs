//! `finer robot FILE [--svg F] [--json F]`: the robot's key points, bonds and chains (`S_B`) at its
//! reference configuration (all joints zero, clamped into the joint limits), as `finer-robot/1`
//! JSON, and optionally a picture of the key-point graph.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use finer_robot_topology::{
    RobotError, TopologyOptions, render_svg, robot_from_path, robot_report,
};

use crate::CliError;
use crate::output::{emit_json, write_file_atomic};

/// At most this many loading warnings are printed; the rest are counted.
const MAX_WARNINGS: usize = 8;

/// Arguments of `finer robot`.
#[derive(Debug, clap::Args)]
pub struct RobotArgs {
    /// The robot: a .urdf, a *.robot.json, or a *.scene.json (its "robot" is used).
    pub file: PathBuf,
    /// Also draw the key-point graph, chains coloured, as SVG to this file.
    #[arg(long, value_name = "F")]
    pub svg: Option<PathBuf>,
    /// Write the JSON to this file instead of stdout.
    #[arg(long, value_name = "F")]
    pub json: Option<PathBuf>,
}

fn cli_error(file: &Path, e: RobotError) -> CliError {
    if e.file.is_some() {
        CliError::input(e.to_string())
    } else {
        CliError::in_file(file, e)
    }
}

/// Runs `finer robot`.
pub fn run(args: &RobotArgs) -> Result<ExitCode, CliError> {
    let robot = robot_from_path(&args.file, &TopologyOptions::default())
        .map_err(|e| cli_error(&args.file, e))?;
    let warnings = robot.warnings();
    for w in warnings.iter().take(MAX_WARNINGS) {
        eprintln!("finer: warning: {w}");
    }
    if warnings.len() > MAX_WARNINGS {
        eprintln!(
            "finer: warning: ... and {} more warnings like these",
            warnings.len() - MAX_WARNINGS
        );
    }
    let q = robot.reference_configuration().to_vec();
    let report = robot_report(&robot, &q).map_err(|e| cli_error(&args.file, e))?;
    let json = serde_json::to_string_pretty(&report)
        .map_err(|e| CliError::in_file(&args.file, format!("cannot serialise the report: {e}")))?;
    if let Some(svg_path) = &args.svg {
        let title = args
            .file
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let svg = render_svg(&robot, &q, &title).map_err(|e| cli_error(&args.file, e))?;
        write_file_atomic(svg_path, svg.as_bytes())?;
    }
    emit_json(args.json.as_deref(), &json)?;
    Ok(ExitCode::SUCCESS)
}
