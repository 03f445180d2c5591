//! `finer robot` run as a binary: success, JSON shape, pictures, bad input (exit 2, one line).

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a failure should panic

mod common;

use common::finer;

use std::path::{Path, PathBuf};
use std::process::Output;

fn robot_data(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../robot-topology/tests/data")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

fn stderr_lines(o: &Output) -> Vec<String> {
    String::from_utf8_lossy(&o.stderr)
        .lines()
        .map(str::to_string)
        .collect()
}

fn assert_bad_input(o: &Output, needle: &str) {
    assert_eq!(
        o.status.code(),
        Some(2),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let lines = stderr_lines(o);
    assert_eq!(lines.len(), 1, "want one stderr line, got {lines:?}");
    assert!(lines[0].starts_with("finer: error: "), "{}", lines[0]);
    assert!(lines[0].contains(needle), "'{}' lacks '{needle}'", lines[0]);
    assert!(o.stdout.is_empty());
}

#[test]
fn panda_prints_finer_robot_json() {
    let o = finer(&["robot", &robot_data("panda.urdf")]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["format"], "finer-robot/1");
    let kps = v["key_points"].as_array().unwrap();
    assert!(kps.len() > 5);
    for k in kps {
        assert!(k["name"].is_string());
        let p = k["position"].as_array().unwrap();
        assert_eq!(p.len(), 3);
        assert!(p.iter().all(|x| x.as_f64().unwrap().is_finite()));
    }
    let n = kps.len() as u64;
    let bonds = v["bonds"].as_array().unwrap();
    assert_eq!(
        bonds.len() as u64,
        n - 1,
        "a tree: one bond fewer than key points"
    );
    for b in bonds {
        let b = b.as_array().unwrap();
        assert_eq!(b.len(), 2);
        assert!(b.iter().all(|i| i.as_u64().unwrap() < n));
    }
    let chains = v["chains"].as_array().unwrap();
    assert_eq!(chains.len(), 1);
    assert_eq!(chains[0]["closed"], false);
    assert_eq!(chains[0]["key_points"].as_array().unwrap().len() as u64, n);
    // The base sits at the origin.
    assert_eq!(kps[0]["name"], "panda_link0");
    assert_eq!(kps[0]["position"], serde_json::json!([0.0, 0.0, 0.0]));
}

#[test]
fn svg_and_json_files_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("talos.svg");
    let json = dir.path().join("talos.json");
    let o = finer(&[
        "robot",
        &robot_data("talos_reduced_box.urdf"),
        "--svg",
        svg.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(o.stdout.is_empty());
    // Missing meshes are warnings, not failures.
    assert!(
        stderr_lines(&o)
            .iter()
            .all(|l| l.starts_with("finer: warning: "))
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("chains"));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["chains"].as_array().unwrap().len(), 6);
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

#[test]
fn scene_and_robot_files() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write(
        dir.path(),
        "chain.scene.json",
        r#"{"format": "finer-scene/1", "dim": 2, "bounds": {"min": [0, 0], "max": [10, 6]},
            "obstacles": [],
            "robot": {"kind": "planar-chain", "base": "fixed", "base_pose": [1, 1, 0],
                      "link_lengths": [0.5, 0.5], "link_radius": 0.05}}"#,
    );
    let o = finer(&["robot", &scene]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let kps = v["key_points"].as_array().unwrap();
    // base, joint1, tip and one extra point per 0.5 m link; 2D positions.
    assert_eq!(kps.len(), 5);
    assert_eq!(kps[0]["position"], serde_json::json!([1.0, 1.0]));
    let robot = write(dir.path(), "p.robot.json", r#"{"kind": "point"}"#);
    let o = finer(&["robot", &robot]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["key_points"].as_array().unwrap().len(), 1);
    assert!(v["bonds"].as_array().unwrap().is_empty());
}

#[test]
fn bad_input_exits_2_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nope.urdf");
    assert_bad_input(&finer(&["robot", missing.to_str().unwrap()]), "nope.urdf");

    let cycle = write(
        dir.path(),
        "cycle.urdf",
        r#"<robot name="r"><link name="a"/><link name="b"/>
           <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
           <joint name="j2" type="fixed"><parent link="b"/><child link="a"/></joint></robot>"#,
    );
    assert_bad_input(&finer(&["robot", &cycle]), "cycle");

    let nan = write(
        dir.path(),
        "nan.urdf",
        r#"<robot name="r"><link name="a"/><link name="b"/>
           <joint name="elbow" type="revolute"><parent link="a"/><child link="b"/>
           <origin xyz="0 nan 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#,
    );
    assert_bad_input(&finer(&["robot", &nan]), "joint 'elbow'");

    let unknown = write(
        dir.path(),
        "x.robot.json",
        r#"{"kind": "disc", "radius": 0.1, "radiuss": 2}"#,
    );
    assert_bad_input(&finer(&["robot", &unknown]), "unknown field");

    let syntax = write(dir.path(), "s.scene.json", "{\"dim\": 2,\n  \"robot\": [}");
    assert_bad_input(&finer(&["robot", &syntax]), "line 2");

    let other = write(dir.path(), "robot.txt", "hello");
    assert_bad_input(&finer(&["robot", &other]), "robot.txt");

    // Usage errors exit 2 too.
    let o = finer(&["robot"]);
    assert_eq!(o.status.code(), Some(2));
}
