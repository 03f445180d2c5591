//! Helpers shared by the CLI tests: run the `finer` binary, find bundled scenes.
#![allow(dead_code)] // each test file uses its own subset

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the `finer` binary built for these tests.
pub fn finer(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_finer"))
        .args(args)
        .output()
        .expect("run finer")
}

/// The path of a bundled scene, by name.
pub fn scene_file(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../jointcover/scenes")
        .join(format!("{name}.scene.json"))
        .to_string_lossy()
        .into_owned()
}

/// A path as a `&str` argument.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}
