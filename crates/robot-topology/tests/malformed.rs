//! Malformed URDFs and robot descriptions: one clear error each, never a panic.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a failure should panic

use std::path::Path;

use finer_robot_topology::{
    RobotErrorKind, TopologyOptions, robot_from_value, urdf_from_file, urdf_from_str,
};
use serde_json::json;

fn urdf(joints: &str) -> String {
    format!(
        r#"<robot name="r">
  <link name="a"/><link name="b"/><link name="c"/>
  {joints}
</robot>"#
    )
}

const OK_JOINT_AB: &str = r#"<joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0 0 1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#;

fn err(text: &str) -> finer_robot_topology::RobotError {
    urdf_from_str(text, None, None, &TopologyOptions::default()).expect_err("should fail")
}

fn one_line(e: &finer_robot_topology::RobotError) -> String {
    let s = e.to_string();
    assert!(!s.contains('\n'), "error is not one line: {s}");
    assert!(!s.is_empty());
    s
}

#[test]
fn missing_parent_link() {
    let e = err(&urdf(&format!(
        r#"{OK_JOINT_AB}<joint name="j2" type="fixed"><parent link="nowhere"/><child link="c"/></joint>"#
    )));
    assert_eq!(
        e.kind,
        RobotErrorKind::MissingLink {
            role: "parent",
            link: "nowhere".into()
        }
    );
    let s = one_line(&e);
    assert!(s.contains("joint 'j2'") && s.contains("'nowhere'"), "{s}");
}

#[test]
fn cycle() {
    // a -> b -> c -> a: every link has a parent.
    let e = err(&urdf(
        r#"<joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
           <joint name="j2" type="fixed"><parent link="b"/><child link="c"/></joint>
           <joint name="j3" type="fixed"><parent link="c"/><child link="a"/></joint>"#,
    ));
    assert!(matches!(e.kind, RobotErrorKind::Cycle(_)), "{e}");
    assert!(one_line(&e).contains("cycle"));
}

#[test]
fn cycle_beside_a_tree() {
    // Root a -> b; c and a fourth link d form a cycle of their own.
    let text = r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/><link name="d"/>
        <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
        <joint name="j2" type="fixed"><parent link="c"/><child link="d"/></joint>
        <joint name="j3" type="fixed"><parent link="d"/><child link="c"/></joint></robot>"#;
    let e = err(text);
    assert!(matches!(e.kind, RobotErrorKind::Cycle(_)), "{e}");
}

#[test]
fn unknown_joint_type() {
    let e = err(&urdf(
        r#"<joint name="wobble" type="ball"><parent link="a"/><child link="b"/></joint>"#,
    ));
    assert_eq!(e.kind, RobotErrorKind::UnknownJointType("ball".into()));
    let s = one_line(&e);
    assert!(s.contains("joint 'wobble'") && s.contains("'ball'"), "{s}");
}

#[test]
fn unsupported_joint_type() {
    let e = err(&urdf(
        r#"<joint name="float" type="floating"><parent link="a"/><child link="b"/></joint>"#,
    ));
    assert_eq!(
        e.kind,
        RobotErrorKind::UnsupportedJointType("floating".into())
    );
}

#[test]
fn nan_origin() {
    let e = err(&urdf(
        r#"<joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
           <origin xyz="0 NaN 1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#,
    ));
    assert!(matches!(e.kind, RobotErrorKind::NotFinite(_)), "{e}");
    let s = one_line(&e);
    assert!(s.contains("joint 'j1'") && s.contains("origin xyz"), "{s}");
}

#[test]
fn two_parents_zero_axis_bad_limits_duplicates() {
    let e = err(&urdf(&format!(
        r#"{OK_JOINT_AB}<joint name="j2" type="fixed"><parent link="c"/><child link="b"/></joint>"#
    )));
    assert!(matches!(e.kind, RobotErrorKind::TwoParents(_, _)), "{e}");
    let e = err(&urdf(
        r#"<joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/>
           <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#,
    ));
    assert_eq!(e.kind, RobotErrorKind::ZeroAxis);
    let e = err(&urdf(
        r#"<joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
           <limit lower="1" upper="-1" effort="1" velocity="1"/></joint>"#,
    ));
    assert!(one_line(&e).contains("lower"), "{e}");
    let e = err(r#"<robot name="r"><link name="a"/><link name="a"/></robot>"#);
    assert_eq!(e.kind, RobotErrorKind::DuplicateName);
}

#[test]
fn several_roots_and_bad_xml() {
    let e = err(&urdf(OK_JOINT_AB));
    assert!(matches!(e.kind, RobotErrorKind::SeveralRoots(_)), "{e}");
    let e = err("<robot name=\"r\"><link name=\"a\">");
    assert!(matches!(e.kind, RobotErrorKind::Syntax(_)), "{e}");
    one_line(&e);
    let e = err("not xml at all <<<");
    one_line(&e);
}

#[test]
fn missing_file_names_the_file() {
    let e = urdf_from_file(
        Path::new("/nonexistent/robot.urdf"),
        None,
        &TopologyOptions::default(),
    )
    .err()
    .unwrap();
    assert!(matches!(e.kind, RobotErrorKind::Io(_)));
    assert!(one_line(&e).starts_with("/nonexistent/robot.urdf: "));
}

#[test]
fn robot_json_errors() {
    let opts = TopologyOptions::default();
    let cases = [
        (
            json!({"kind": "point", "colour": "red"}),
            2,
            "unknown field",
        ),
        (json!({"kind": "teleporter"}), 2, "unknown variant"),
        (json!({"kind": "disc"}), 2, "missing field"),
        (json!({"kind": "disc", "radius": -1.0}), 2, "positive"),
        (
            json!({"kind": "planar-chain", "link_lengths": [1.0, 1.0], "link_radius": 0.1}),
            3,
            "2D",
        ),
        (
            json!({"kind": "planar-chain", "link_lengths": [1.0, 0.0], "link_radius": 0.1}),
            2,
            "link_lengths[1]",
        ),
        (
            json!({"kind": "planar-chain", "link_lengths": [1.0, 1.0], "joint_limits": [[0, 1], [0, 1]]}),
            2,
            "relative joints",
        ),
        (
            json!({"kind": "planar-chain", "base": "free", "base_pose": [0, 0, 0], "link_lengths": [1.0]}),
            2,
            "base_pose",
        ),
        (json!({"kind": "urdf", "file": "x.urdf"}), 2, "3D"),
        (
            json!({"kind": "urdf", "file": "missing.urdf"}),
            3,
            "missing.urdf",
        ),
        (json!({"kind": "point"}), 4, "2 or 3"),
    ];
    for (value, dim, needle) in cases {
        let e = robot_from_value(&value, dim, None, &opts)
            .err()
            .unwrap_or_else(|| {
                panic!("{value} should fail");
            });
        let s = one_line(&e);
        assert!(s.contains(needle), "{value}: '{s}' lacks '{needle}'");
    }
}

#[test]
fn bad_configurations_are_errors() {
    let r = urdf_from_str(
        &format!(r#"<robot name="r"><link name="a"/><link name="b"/>{OK_JOINT_AB}</robot>"#),
        None,
        None,
        &TopologyOptions::default(),
    )
    .unwrap();
    let mut out = vec![[0.0; 3]; r.key_points().len()];
    assert!(matches!(
        r.positions(&[0.0, 1.0], &mut out).err().unwrap().kind,
        RobotErrorKind::WrongDof {
            expected: 1,
            got: 2
        }
    ));
    assert!(matches!(
        r.positions(&[f64::NAN], &mut out).err().unwrap().kind,
        RobotErrorKind::NotFinite(_)
    ));
    let mut short = vec![[0.0; 3]; 0];
    assert!(r.positions(&[0.0], &mut short).is_err());
    let mut jac = vec![[0.0; 3]; 1];
    assert!(r.jacobian(&[0.0], 99, &mut jac).is_err());
}
