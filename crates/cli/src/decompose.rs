//! `finer decompose SCENE [--resolution H] [--svg F] [--glb F] [--json F]`: the joint cover of a
//! scene as `finer-decomposition/1` JSON, with pictures.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use finer_jointcover::scene::Scene;
use finer_jointcover::{DecomposeOptions, DecompositionReport, JointCover, decompose, draw};

use crate::CliError;
use crate::output::{emit_json, write_file_atomic};

/// Arguments of `finer decompose`.
#[derive(Debug, clap::Args)]
pub struct DecomposeArgs {
    /// The scene file (*.scene.json).
    pub scene: PathBuf,
    /// Boundary sampling resolution (default: from the scene's smallest gap and feature).
    // Negative numbers are taken as values, so that `--resolution -1` is reported as a bad
    // resolution rather than an unknown option.
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    pub resolution: Option<f64>,
    /// Write an SVG picture (2D scenes).
    #[arg(long, value_name = "F")]
    pub svg: Option<PathBuf>,
    /// Write a binary glTF picture (3D scenes).
    #[arg(long, value_name = "F")]
    pub glb: Option<PathBuf>,
    /// Write the JSON to this file instead of stdout.
    #[arg(long, value_name = "F")]
    pub json: Option<PathBuf>,
}

/// Loads a scene file, turning its error into the CLI's one-line message.
pub fn load_scene(path: &Path) -> Result<Scene, CliError> {
    Scene::load(path).map_err(|e| CliError::input(e.to_string()))
}

/// Decomposes a loaded scene, naming the file in errors.
pub fn cover_of(
    path: &Path,
    scene: &Scene,
    resolution: Option<f64>,
) -> Result<JointCover, CliError> {
    decompose(scene, &DecomposeOptions { resolution }).map_err(|e| CliError::in_file(path, e))
}

/// Writes the pictures asked for, refusing the wrong kind for the scene's dimension.
pub fn write_pictures(
    path: &Path,
    scene: &Scene,
    cover: &JointCover,
    svg: Option<&Path>,
    glb: Option<&Path>,
) -> Result<(), CliError> {
    let title = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    if let Some(svg_path) = svg {
        let text = draw::svg(scene, cover, &title).ok_or_else(|| {
            CliError::in_file(path, "--svg draws 2D scenes; use --glb for a 3D scene")
        })?;
        write_file_atomic(svg_path, text.as_bytes())?;
    }
    if let Some(glb_path) = glb {
        let bytes = draw::glb(cover).ok_or_else(|| {
            CliError::in_file(path, "--glb draws 3D scenes; use --svg for a 2D scene")
        })?;
        write_file_atomic(glb_path, &bytes)?;
    }
    Ok(())
}

/// Runs `finer decompose`.
pub fn run(args: &DecomposeArgs) -> Result<ExitCode, CliError> {
    let scene = load_scene(&args.scene)?;
    // Refuse a picture of the wrong kind before the (possibly long) decomposition, and before
    // any output is written.
    if args.svg.is_some() && scene.dim() != 2 {
        return Err(CliError::in_file(
            &args.scene,
            "--svg draws 2D scenes; use --glb for a 3D scene",
        ));
    }
    if args.glb.is_some() && scene.dim() != 3 {
        return Err(CliError::in_file(
            &args.scene,
            "--glb draws 3D scenes; use --svg for a 2D scene",
        ));
    }
    let cover = cover_of(&args.scene, &scene, args.resolution)?;
    write_pictures(
        &args.scene,
        &scene,
        &cover,
        args.svg.as_deref(),
        args.glb.as_deref(),
    )?;
    emit_json(
        args.json.as_deref(),
        &DecompositionReport::new(&cover).to_json(),
    )?;
    Ok(ExitCode::SUCCESS)
}
