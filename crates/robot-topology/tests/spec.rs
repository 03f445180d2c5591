//! Reading robots from scene objects, `*.robot.json` and `*.scene.json` files; the report.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a failure should panic

use std::path::PathBuf;

use finer_robot_topology::{
    RobotModel, TopologyOptions, render_svg, robot_from_path, robot_from_value, robot_report,
};
use serde_json::json;

fn data_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data")
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("finer-robot-spec-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn scene_format_example_chain() {
    let v = json!({ "kind": "planar-chain", "base": "free", "link_lengths": [1.0, 1.0, 1.0, 1.0],
        "link_radius": 0.05, "joint_limits": [[-2.6, 2.6], [-2.6, 2.6], [-2.6, 2.6]] });
    let r = robot_from_value(&v, 2, None, &TopologyOptions::default()).unwrap();
    assert_eq!(r.dof(), 6);
    assert_eq!(r.joint_names(), ["x", "y", "theta", "q1", "q2", "q3"]);
    assert_eq!(r.joint_limits()[3], [-2.6, 2.6]);
    assert!(r.joint_limits()[0][0].is_infinite());
    // 5 joint key points + 3 extra per 1 m link at spacing 0.25.
    assert_eq!(r.key_points().len(), 5 + 4 * 3);
    assert_eq!(r.chains().len(), 1);
    assert!(matches!(
        r.model(),
        RobotModel::PlanarChain {
            free_base: true,
            ..
        }
    ));
    assert!(r.bonds().iter().all(|b| (b.radius - 0.05).abs() < 1e-12));
}

#[test]
fn fixed_base_chain_hand_computed() {
    let v = json!({ "kind": "planar-chain", "base": "fixed", "base_pose": [1.0, 2.0, 0.5],
        "link_lengths": [2.0, 1.0], "link_radius": 0.1 });
    let opts = TopologyOptions {
        spacing: 10.0,
        ..TopologyOptions::default()
    };
    let r = robot_from_value(&v, 2, None, &opts).unwrap();
    assert_eq!(r.dof(), 2);
    let (a, b) = (0.3, -1.1);
    let p = r.positions_vec(&[a, b]).unwrap();
    let t1 = 0.5 + a;
    let j1 = [1.0 + 2.0 * t1.cos(), 2.0 + 2.0 * t1.sin()];
    let t2 = t1 + b;
    let tip = [j1[0] + t2.cos(), j1[1] + t2.sin()];
    let k = r.key_point("joint1").unwrap();
    assert!((p[k][0] - j1[0]).abs() < 1e-12 && (p[k][1] - j1[1]).abs() < 1e-12);
    let k = r.key_point("tip").unwrap();
    assert!((p[k][0] - tip[0]).abs() < 1e-12 && (p[k][1] - tip[1]).abs() < 1e-12);
    assert_eq!(p[r.root()], [1.0, 2.0, 0.0]);
}

#[test]
fn point_and_disc_have_one_key_point() {
    for (v, dim) in [
        (json!({"kind": "point"}), 2),
        (json!({"kind": "point"}), 3),
        (json!({"kind": "disc", "radius": 0.2}), 2),
    ] {
        let r = robot_from_value(&v, dim, None, &TopologyOptions::default()).unwrap();
        assert_eq!(r.key_points().len(), 1);
        assert!(r.bonds().is_empty());
        assert!(r.chains().is_empty());
        assert_eq!(r.dof(), dim);
        let q: Vec<f64> = (0..dim).map(|i| i as f64 + 0.5).collect();
        let p = r.positions_vec(&q).unwrap();
        assert_eq!(&p[0][..dim], &q[..]);
    }
}

#[test]
fn urdf_in_a_scene_resolves_relative_to_the_scene() {
    let d = temp_dir("scene");
    std::fs::copy(data_dir().join("panda.urdf"), d.join("panda.urdf")).unwrap();
    let scene = json!({
        "format": "finer-scene/1", "dim": 3,
        "bounds": {"min": [-2, -2, 0], "max": [2, 2, 2]},
        "obstacles": [],
        "robot": {"kind": "urdf", "file": "panda.urdf", "base_pose": [0.5, 0, 0, 1, 0, 0, 0]}
    });
    let path = d.join("arm.scene.json");
    std::fs::write(&path, scene.to_string()).unwrap();
    let r = robot_from_path(&path, &TopologyOptions::default()).unwrap();
    assert_eq!(r.dof(), 8);
    let p = r.positions_vec(r.reference_configuration()).unwrap();
    assert_eq!(p[r.root()], [0.5, 0.0, 0.0]);
    // A robot file with a dim and meta.
    let rpath = d.join("disc.robot.json");
    std::fs::write(
        &rpath,
        r#"{"kind": "disc", "radius": 0.3, "dim": 3, "meta": {"by": "me"}}"#,
    )
    .unwrap();
    let r = robot_from_path(&rpath, &TopologyOptions::default()).unwrap();
    assert_eq!(r.dim(), 3);
    // JSON syntax errors carry the file, line and column.
    std::fs::write(&rpath, "{\"kind\": \"disc\",\n \"radius\": }").unwrap();
    let e = robot_from_path(&rpath, &TopologyOptions::default())
        .err()
        .unwrap();
    let s = e.to_string();
    assert!(s.contains("disc.robot.json") && s.contains("line 2"), "{s}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn report_has_the_finer_robot_shape() {
    let r = robot_from_path(&data_dir().join("solo12.urdf"), &TopologyOptions::default()).unwrap();
    let rep = robot_report(&r, r.reference_configuration()).unwrap();
    let v = serde_json::to_value(&rep).unwrap();
    assert_eq!(v["format"], "finer-robot/1");
    let kps = v["key_points"].as_array().unwrap();
    assert_eq!(kps.len(), r.key_points().len());
    assert_eq!(kps[0]["name"], "base_link");
    assert_eq!(kps[0]["position"].as_array().unwrap().len(), 3);
    assert_eq!(v["bonds"].as_array().unwrap().len(), r.bonds().len());
    assert_eq!(v["chains"].as_array().unwrap().len(), 4);
    assert_eq!(v["chains"][0]["closed"], false);
    let keys: Vec<&String> = v.as_object().unwrap().keys().collect();
    assert_eq!(keys.len(), 4);
    let svg = render_svg(&r, r.reference_configuration(), "solo").unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    // One legend entry per chain.
    assert_eq!(svg.matches("pts, open)").count(), 4);
}
