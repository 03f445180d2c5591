//! `finer classify SCENE PATHS [--resolution H] [--json F]`: the class and homotopy class of every
//! path in a `finer-paths/1` file, as `finer-classes/1` JSON.

use std::path::PathBuf;
use std::process::ExitCode;

use finer_pathclass::paths::load_paths;
use finer_pathclass::{ClassesReport, Classifier};

use crate::CliError;
use crate::context::Context;
use crate::output::emit_json;

/// Arguments of `finer classify`.
#[derive(Debug, clap::Args)]
pub struct ClassifyArgs {
    /// The scene file.
    pub scene: PathBuf,
    /// The paths file (finer-paths/1).
    pub paths: PathBuf,
    /// Boundary sampling resolution of the joint cover.
    #[arg(long, value_name = "H")]
    pub resolution: Option<f64>,
    /// Write the JSON to this file instead of stdout.
    #[arg(long, value_name = "F")]
    pub json: Option<PathBuf>,
}

/// Runs `finer classify`.
pub fn run(args: &ClassifyArgs) -> Result<ExitCode, CliError> {
    let ctx = Context::load(&args.scene, args.resolution)?;
    let paths =
        load_paths(&args.paths, ctx.robot.dof()).map_err(|e| CliError::input(e.to_string()))?;
    let classifier = Classifier::new(&ctx.cover, &ctx.robot);
    let waypoints: Vec<Vec<Vec<f64>>> = paths.iter().map(|p| p.waypoints.clone()).collect();
    let results = classifier.classify_all(&waypoints);
    let mut named = Vec::with_capacity(paths.len());
    for (p, r) in paths.iter().zip(results) {
        let class =
            r.map_err(|e| CliError::in_file(&args.paths, format!("path \"{}\": {e}", p.name)))?;
        named.push((p.name.clone(), class));
    }
    let report = ClassesReport::new(&classifier, &named);
    emit_json(args.json.as_deref(), &report.to_json())?;
    Ok(ExitCode::SUCCESS)
}
