//! `finer demo [--out DIR]`: decomposes every bundled scene and writes its pictures, its JSON and
//! a summary table into `./finer-demo/` (or DIR).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use finer_jointcover::draw::categorical_color;
use finer_jointcover::scene::Scene;
use finer_jointcover::{DecompositionReport, bundled, draw};
use finer_pathclass::EnumerateOptions;
use finer_pathclass::draw::svg_with_paths;

use crate::CliError;
use crate::classes::{QueryClasses, classes_for, clearance_radius, drawn_paths};
use crate::context::Context;
use crate::output::write_file_atomic;

/// Classes listed per query.
const CLASSES_PER_QUERY: usize = 5;

/// Arguments of `finer demo`.
#[derive(Debug, clap::Args)]
pub struct DemoArgs {
    /// Where to write the pictures and the summary.
    #[arg(long, value_name = "DIR", default_value = "finer-demo")]
    pub out: PathBuf,
}

/// Runs `finer demo`.
pub fn run(args: &DemoArgs) -> Result<ExitCode, CliError> {
    std::fs::create_dir_all(&args.out).map_err(|e| CliError::io(&args.out, &e))?;
    let mut table = String::new();
    let mut classes_table = String::new();
    let _ = writeln!(
        classes_table,
        "| scene | query | classes | homotopy classes | lengths | picture |"
    );
    let _ = writeln!(classes_table, "| --- | --- | --- | --- | --- | --- |");
    let _ = writeln!(
        table,
        "| scene | dim | resolution | points | cells | regions (by label size 1 / 2 / 3 / 4+) | portals | 2-cells | seconds | picture |"
    );
    let _ = writeln!(
        table,
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    for (name, text) in bundled::SCENES {
        let origin = PathBuf::from(format!("{name}.scene.json"));
        let scene = Scene::from_json_str(text, Some(&origin))
            .map_err(|e| CliError::input(format!("bundled scene {name}: {e}")))?;
        let ctx = Context::from_scene(&origin, scene, None)?;
        let (scene, cover) = (&ctx.scene, &ctx.cover);
        let options = EnumerateOptions {
            k: CLASSES_PER_QUERY,
            radius: clearance_radius(&ctx),
            ..EnumerateOptions::default()
        };
        let mut all_classes: Vec<QueryClasses> = Vec::new();
        for q in &scene.queries {
            let qc = classes_for(&ctx, Some(&q.name), &options)?;
            let lengths: Vec<String> = qc
                .classes
                .iter()
                .map(|c| format!("{:.2}", c.length))
                .collect();
            let picture = if cover.dim() == 2 {
                let file = format!("{name}-{}-classes.svg", q.name);
                let title = format!(
                    "{name}, query {}: {} classes, {} homotopy classes",
                    q.name,
                    qc.classes.len(),
                    qc.homotopy_classes
                );
                let svg = svg_with_paths(scene, cover, &drawn_paths(&qc.classes), &[], &title)
                    .unwrap_or_default();
                write_file_atomic(&args.out.join(&file), svg.as_bytes())?;
                file
            } else {
                format!("{name}.glb")
            };
            let _ = writeln!(
                classes_table,
                "| {name} | {} | {} | {} | {} | {picture} |",
                q.name,
                qc.classes.len(),
                qc.homotopy_classes,
                lengths.join(", ")
            );
            all_classes.push(qc);
        }
        let picture = if cover.dim() == 2 {
            let file = args.out.join(format!("{name}.svg"));
            let svg = draw::svg(scene, cover, name).unwrap_or_default();
            write_file_atomic(&file, svg.as_bytes())?;
            format!("{name}.svg")
        } else {
            let file = args.out.join(format!("{name}.glb"));
            let paths: Vec<(Vec<[f64; 3]>, draw::Rgb)> = all_classes
                .iter()
                .flat_map(|qc| qc.classes.iter().enumerate())
                .map(|(i, c)| {
                    let pts = c.waypoints.iter().map(|w| [w[0], w[1], w[2]]).collect();
                    (pts, categorical_color(i))
                })
                .collect();
            let glb = draw::glb_with_paths(cover, &paths).unwrap_or_default();
            write_file_atomic(&file, &glb)?;
            format!("{name}.glb")
        };
        let json = args.out.join(format!("{name}.decomposition.json"));
        write_file_atomic(&json, DecompositionReport::new(cover).to_json().as_bytes())?;
        let mut by_size: BTreeMap<usize, usize> = BTreeMap::new();
        for r in &cover.regions {
            *by_size.entry(r.label.obstacles.len().min(4)).or_insert(0) += 1;
        }
        let count = |k| by_size.get(&k).copied().unwrap_or(0);
        let _ = writeln!(
            table,
            "| {name} | {} | {:.3} | {} | {} | {} ({} / {} / {} / {}) | {} | {} | {:.3} | {picture} |",
            cover.dim(),
            cover.resolution,
            cover.stats.points,
            cover.stats.simplices,
            cover.regions.len(),
            count(1),
            count(2),
            count(3),
            count(4),
            cover.portals.len(),
            cover.complex.cells.len(),
            cover.stats.seconds,
        );
    }
    let summary = format!(
        "# finer demo\n\n## Joint covers\n\nThe joint cover of each bundled scene: free regions \
         labelled by the obstacles they touch, the portals between them and the 2-cells of S_W. \
         Pictures: SVG (2D) and binary glTF (3D, open in any glTF viewer).\n\n{table}\n\
         ## Path classes\n\nThe {CLASSES_PER_QUERY} shortest classes between each query's start \
         and goal (fewer where the scene has fewer), and how many homotopy classes they fall \
         into: in 3D, several classes of one homotopy class are the point of finer.\n\n\
         {classes_table}"
    );
    write_file_atomic(&args.out.join("summary.md"), summary.as_bytes())?;
    print!("{table}\n{classes_table}");
    println!(
        "\nwrote pictures, JSON and summary.md to {}",
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
