//! `finer classes SCENE [--query Q] [-k K] [--distinct-homotopy] [--svg F] [--json F]`: the `k`
//! shortest paths in distinct classes between a query's start and goal, each realised as a point
//! path, with how many homotopy classes they fall into.

use std::path::PathBuf;
use std::process::ExitCode;

use finer_pathclass::draw::{DrawnPath, svg_with_paths};
use finer_pathclass::{ClassPath, Classifier, EnumerateOptions, enumerate_classes};
use serde::Serialize;

use crate::CliError;
use crate::context::Context;
use crate::output::{emit_json, write_file_atomic};

/// Arguments of `finer classes`.
#[derive(Debug, clap::Args)]
pub struct ClassesArgs {
    /// The scene file.
    pub scene: PathBuf,
    /// The query to use (default: the scene's first).
    #[arg(long, value_name = "Q")]
    pub query: Option<String>,
    /// How many classes.
    #[arg(short = 'k', long, default_value_t = 5)]
    pub k: usize,
    /// Keep one class per homotopy class.
    #[arg(long)]
    pub distinct_homotopy: bool,
    /// Boundary sampling resolution of the joint cover.
    #[arg(long, value_name = "H")]
    pub resolution: Option<f64>,
    /// Draw the classes' paths over the cover (2D scenes).
    #[arg(long, value_name = "F")]
    pub svg: Option<PathBuf>,
    /// Write the JSON to this file instead of stdout.
    #[arg(long, value_name = "F")]
    pub json: Option<PathBuf>,
}

/// The `finer-class-list/1` document.
#[derive(Debug, Serialize)]
pub struct ClassList {
    format: &'static str,
    query: String,
    start: Vec<f64>,
    goal: Vec<f64>,
    homotopy_classes: usize,
    classes: Vec<ClassListEntry>,
}

#[derive(Debug, Serialize)]
struct ClassListEntry {
    class: String,
    homotopy: String,
    length: f64,
    waypoints: Vec<Vec<f64>>,
    word: Vec<String>,
}

/// The root key point's position for configuration `q` (the point itself for point robots).
pub fn root_position(ctx: &Context, q: &[f64]) -> Result<Vec<f64>, CliError> {
    let p = ctx
        .robot
        .positions_vec(q)
        .map_err(|e| CliError::in_file(&ctx.path, e))?;
    Ok(p[ctx.robot.root()][..ctx.scene.dim()].to_vec())
}

/// The clearance radius used for passability: a disc's radius, the root key point's body
/// radius for other robots, zero for a point.
pub fn clearance_radius(ctx: &Context) -> f64 {
    match ctx.robot.model() {
        finer_robot_topology::RobotModel::Point => 0.0,
        finer_robot_topology::RobotModel::Disc { radius } => *radius,
        _ => ctx
            .robot
            .key_points()
            .get(ctx.robot.root())
            .map(|k| k.radius)
            .unwrap_or(0.0),
    }
}

/// The classes of one query.
pub struct QueryClasses {
    /// The query's name.
    pub name: String,
    /// Its start and goal (workspace points of the root key point).
    pub start: Vec<f64>,
    /// The goal.
    pub goal: Vec<f64>,
    /// The classes, shortest first.
    pub classes: Vec<ClassPath>,
    /// How many homotopy classes they fall into.
    pub homotopy_classes: usize,
}

/// Enumerates classes for a query of a loaded context.
pub fn classes_for(
    ctx: &Context,
    query: Option<&str>,
    options: &EnumerateOptions,
) -> Result<QueryClasses, CliError> {
    let q = ctx.query(query)?;
    ctx.check_query(q)?;
    let start = root_position(ctx, &q.start)?;
    let goal = root_position(ctx, &q.goal)?;
    let classifier = Classifier::new(&ctx.cover, &ctx.robot);
    let classes = enumerate_classes(&classifier, &start, &goal, options)
        .map_err(|e| CliError::in_file(&ctx.path, format!("query \"{}\": {e}", q.name)))?;
    let mut h: Vec<&str> = classes.iter().map(|c| c.homotopy_string.as_str()).collect();
    h.sort_unstable();
    h.dedup();
    Ok(QueryClasses {
        name: q.name.clone(),
        start,
        goal,
        homotopy_classes: h.len(),
        classes,
    })
}

/// Runs `finer classes`.
pub fn run(args: &ClassesArgs) -> Result<ExitCode, CliError> {
    let ctx = Context::load(&args.scene, args.resolution)?;
    let options = EnumerateOptions {
        k: args.k,
        distinct_homotopy: args.distinct_homotopy,
        radius: clearance_radius(&ctx),
        ..EnumerateOptions::default()
    };
    let QueryClasses {
        name,
        start,
        goal,
        classes,
        homotopy_classes,
    } = classes_for(&ctx, args.query.as_deref(), &options)?;
    if let Some(svg_path) = &args.svg {
        let drawn = drawn_paths(&classes);
        let title = format!(
            "{}: {} classes, {homotopy_classes} homotopy classes",
            name,
            classes.len()
        );
        let svg = svg_with_paths(&ctx.scene, &ctx.cover, &drawn, &[], &title)
            .ok_or_else(|| CliError::in_file(&args.scene, "--svg draws 2D scenes"))?;
        write_file_atomic(svg_path, svg.as_bytes())?;
    }
    let list = ClassList {
        format: "finer-class-list/1",
        query: name,
        start,
        goal,
        homotopy_classes,
        classes: classes
            .iter()
            .map(|c| ClassListEntry {
                class: c.class.clone(),
                homotopy: c.homotopy_string.clone(),
                length: c.length,
                waypoints: c.waypoints.clone(),
                word: c.word.render(&ctx.cover),
            })
            .collect(),
    };
    let json = serde_json::to_string_pretty(&list)
        .map_err(|e| CliError::input(format!("cannot serialise the classes: {e}")))?;
    emit_json(args.json.as_deref(), &json)?;
    if list.classes.is_empty() {
        // A negative answer (SPEC: exit code 1): no path class joins start and goal; as with
        // `finer exists`, the (empty) list is still printed.
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

/// Paths to draw, one colour per homotopy class within each class's own line.
pub fn drawn_paths(classes: &[ClassPath]) -> Vec<DrawnPath> {
    classes
        .iter()
        .enumerate()
        .map(|(i, c)| DrawnPath {
            points: c.waypoints.iter().map(|w| [w[0], w[1]]).collect(),
            label: format!(
                "{}  length {:.2}  homotopy {}",
                c.class, c.length, c.homotopy_string
            ),
            color: i,
        })
        .collect()
}
