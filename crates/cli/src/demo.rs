//! `finer demo [--out DIR]`: decomposes every bundled scene and writes its pictures, its JSON and
//! a summary table into `./finer-demo/` (or DIR).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use finer_jointcover::scene::Scene;
use finer_jointcover::{DecomposeOptions, DecompositionReport, bundled, decompose, draw};

use crate::CliError;
use crate::output::write_file_atomic;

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
        let cover = decompose(&scene, &DecomposeOptions::default())
            .map_err(|e| CliError::input(format!("bundled scene {name}: {e}")))?;
        let picture = if cover.dim() == 2 {
            let file = args.out.join(format!("{name}.svg"));
            let svg = draw::svg(&scene, &cover, name).unwrap_or_default();
            write_file_atomic(&file, svg.as_bytes())?;
            format!("{name}.svg")
        } else {
            let file = args.out.join(format!("{name}.glb"));
            write_file_atomic(&file, &draw::glb(&cover).unwrap_or_default())?;
            format!("{name}.glb")
        };
        let json = args.out.join(format!("{name}.decomposition.json"));
        write_file_atomic(&json, DecompositionReport::new(&cover).to_json().as_bytes())?;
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
        "# finer demo\n\nThe joint cover of each bundled scene: free regions labelled by the obstacles \
         they touch, the portals between them and the 2-cells of S_W. Pictures: SVG (2D) and binary \
         glTF (3D, open in any glTF viewer).\n\n{table}"
    );
    write_file_atomic(&args.out.join("summary.md"), summary.as_bytes())?;
    print!("{table}");
    println!(
        "\nwrote pictures, JSON and summary.md to {}",
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
