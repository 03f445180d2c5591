//! `finer exists SCENE [--query Q] [--svg F] [--json F]`: whether the scene's robot can possibly
//! get from a query's start to its goal. Exit code 1, with the cut of impassable portals as a
//! certificate, when no path exists.

use std::path::PathBuf;
use std::process::ExitCode;

use finer_pathclass::draw::{DrawnPath, svg_with_paths};
use finer_pathclass::exists::cut_portals;
use finer_pathclass::path_may_exist;
use serde::Serialize;

use crate::CliError;
use crate::classes::{clearance_radius, root_position};
use crate::context::Context;
use crate::output::{emit_json, write_file_atomic};

/// Arguments of `finer exists`.
#[derive(Debug, clap::Args)]
pub struct ExistsArgs {
    /// The scene file.
    pub scene: PathBuf,
    /// The query to use (default: the scene's first).
    #[arg(long, value_name = "Q")]
    pub query: Option<String>,
    /// Boundary sampling resolution of the joint cover.
    #[arg(long, value_name = "H")]
    pub resolution: Option<f64>,
    /// Draw the cover and, when there is no path, the cut (2D scenes).
    #[arg(long, value_name = "F")]
    pub svg: Option<PathBuf>,
    /// Write the JSON to this file instead of stdout.
    #[arg(long, value_name = "F")]
    pub json: Option<PathBuf>,
}

#[derive(Debug, Serialize)]
struct ExistenceReport<'a> {
    format: &'static str,
    query: &'a str,
    exists: bool,
    #[serde(flatten)]
    detail: &'a finer_pathclass::Existence,
}

/// Runs `finer exists`.
pub fn run(args: &ExistsArgs) -> Result<ExitCode, CliError> {
    let ctx = Context::load(&args.scene, args.resolution)?;
    let q = ctx.query(args.query.as_deref())?;
    ctx.check_query(q)?;
    let start = root_position(&ctx, &q.start)?;
    let goal = root_position(&ctx, &q.goal)?;
    let radius = clearance_radius(&ctx);
    let e = path_may_exist(&ctx.cover, &start, &goal, radius)
        .map_err(|e| CliError::in_file(&args.scene, format!("query \"{}\": {e}", q.name)))?;
    if let Some(svg_path) = &args.svg {
        let marks = vec![DrawnPath {
            points: vec![[start[0], start[1]], [goal[0], goal[1]]],
            label: format!("query {} (start to goal)", q.name),
            color: 9,
        }];
        let title = if e.possible {
            format!("{}: a path may exist (radius {radius})", q.name)
        } else {
            format!(
                "{}: no path for radius {radius}: the red portals are too narrow",
                q.name
            )
        };
        let svg = svg_with_paths(&ctx.scene, &ctx.cover, &marks, &cut_portals(&e), &title)
            .ok_or_else(|| CliError::in_file(&args.scene, "--svg draws 2D scenes"))?;
        write_file_atomic(svg_path, svg.as_bytes())?;
    }
    let report = ExistenceReport {
        format: "finer-existence/1",
        query: &q.name,
        exists: e.possible,
        detail: &e,
    };
    let json = serde_json::to_string_pretty(&report)
        .map_err(|err| CliError::input(format!("cannot serialise the answer: {err}")))?;
    emit_json(args.json.as_deref(), &json)?;
    Ok(if e.possible {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
