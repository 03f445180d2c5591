//! The real robots of `tests/data/` (example-robot-data 6.0.0): chain structure, hand-computed
//! forward kinematics, warnings.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a failure should panic

use std::collections::BTreeSet;
use std::f64::consts::FRAC_PI_2;
use std::path::PathBuf;

use finer_robot_topology::{Robot, TopologyOptions, urdf_from_file, urdf_from_str};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn load(name: &str) -> Robot {
    urdf_from_file(&data(name), None, &TopologyOptions::default()).unwrap()
}

fn name(r: &Robot, i: usize) -> &str {
    &r.key_points()[i].name
}

/// (first, last) key-point names of every chain.
fn chain_ends(r: &Robot) -> Vec<(String, String)> {
    r.chains()
        .iter()
        .map(|c| {
            (
                name(r, c.key_points[0]).to_string(),
                name(r, *c.key_points.last().unwrap()).to_string(),
            )
        })
        .collect()
}

fn junction_names(r: &Robot) -> BTreeSet<String> {
    r.topology()
        .junctions()
        .into_iter()
        .map(|i| name(r, i).to_string())
        .collect()
}

// Hand-written rotations (independent of the crate's nalgebra code).
type V = [f64; 3];
fn rx(a: f64, v: V) -> V {
    [
        v[0],
        a.cos() * v[1] - a.sin() * v[2],
        a.sin() * v[1] + a.cos() * v[2],
    ]
}
fn ry(a: f64, v: V) -> V {
    [
        a.cos() * v[0] + a.sin() * v[2],
        v[1],
        -a.sin() * v[0] + a.cos() * v[2],
    ]
}
fn rz(a: f64, v: V) -> V {
    [
        a.cos() * v[0] - a.sin() * v[1],
        a.sin() * v[0] + a.cos() * v[1],
        v[2],
    ]
}
fn add(a: V, b: V) -> V {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn assert_close(got: [f64; 3], want: V, what: &str) {
    let d = ((got[0] - want[0]).powi(2) + (got[1] - want[1]).powi(2) + (got[2] - want[2]).powi(2))
        .sqrt();
    assert!(d < 1e-9, "{what}: got {got:?}, want {want:?}");
}

#[test]
fn panda_is_one_open_chain() {
    let r = load("panda.urdf");
    assert_eq!(r.dim(), 3);
    // 7 arm joints + 1 finger (the second finger mimics the first).
    assert_eq!(r.dof(), 8);
    assert_eq!(r.chains().len(), 1, "{:?}", chain_ends(&r));
    let c = &r.chains()[0];
    assert!(!c.closed);
    assert_eq!(c.key_points[0], r.root());
    assert_eq!(name(&r, r.root()), "panda_link0");
    assert!(r.topology().junctions().is_empty());
    // Every bond is in that chain.
    assert_eq!(c.bonds.len(), r.bonds().len());
    // The gripper fingers are folded into the hand; the chain ends on the flange axis, where
    // the hand's collision geometry stops (0.03 m beyond the flange, panda_joint8).
    let p = r.positions_vec(r.reference_configuration()).unwrap();
    let (j7, j8, end) = (
        p[r.key_point("panda_joint7").unwrap()],
        p[r.key_point("panda_joint8").unwrap()],
        p[r.key_point("panda_hand:end").unwrap()],
    );
    let d1: Vec<f64> = (0..3).map(|i| j8[i] - j7[i]).collect();
    let d2: Vec<f64> = (0..3).map(|i| end[i] - j8[i]).collect();
    let n = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let cos = d1.iter().zip(&d2).map(|(a, b)| a * b).sum::<f64>() / (n(&d1) * n(&d2));
    assert!((cos - 1.0).abs() < 1e-9, "cos {cos}");
    // (0.03006: the hand cylinder is turned by rpy 1.57, not exactly pi/2, so its end reaches
    // 0.075 * sin(0.0008) further.)
    assert!((n(&d2) - 0.03).abs() < 1e-4, "{}", n(&d2));
    assert_eq!(
        *c.key_points.last().unwrap(),
        r.key_point("panda_hand:end").unwrap()
    );
}

#[test]
fn ur5_is_one_open_chain() {
    let r = load("ur5.urdf");
    assert_eq!(r.dof(), 6);
    assert_eq!(r.chains().len(), 1, "{:?}", chain_ends(&r));
    assert!(!r.chains()[0].closed);
    assert!(r.topology().junctions().is_empty());
    // Every mesh is a package:// path: each link got a fallback capsule and a warning naming it.
    for link in [
        "base_link",
        "shoulder_link",
        "upper_arm_link",
        "forearm_link",
    ] {
        assert!(
            r.warnings()
                .iter()
                .any(|w| w.contains(&format!("link '{link}'"))),
            "no warning for {link}: {:?}",
            r.warnings()
        );
    }
}

#[test]
fn simple_humanoid_has_two_legs_two_arms_meeting_at_the_torso() {
    let r = load("simple_humanoid.urdf");
    assert_eq!(r.dof(), 29);
    // This URDF has no head link: legs meet at the pelvis (base_link), arms at the chest,
    // and the waist chain joins the two junctions.
    assert_eq!(
        junction_names(&r),
        ["CHEST", "base_link"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    );
    let ends = chain_ends(&r);
    let expect = [
        ("base_link", "RLEG_ANKLE_P"),
        ("base_link", "LLEG_ANKLE_P"),
        ("base_link", "CHEST"),
        ("CHEST", "RARM_WRIST_Y"),
        ("CHEST", "LARM_WRIST_Y"),
    ];
    assert_eq!(ends.len(), expect.len(), "{ends:?}");
    for (a, b) in expect {
        assert!(
            ends.contains(&(a.into(), b.into())),
            "missing chain {a} -> {b}: {ends:?}"
        );
    }
    assert!(r.chains().iter().all(|c| !c.closed));
}

#[test]
fn talos_has_legs_arms_and_head_meeting_at_the_torso() {
    let r = load("talos_reduced_box.urdf");
    assert_eq!(r.dof(), 32);
    assert_eq!(
        junction_names(&r),
        ["base_link", "torso_1_joint"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    );
    let ends = chain_ends(&r);
    let expect = [
        ("base_link", "torso_1_joint"),
        ("base_link", "leg_left_6_link:end"),
        ("base_link", "leg_right_6_link:end"),
        ("torso_1_joint", "rgbd_joint"),
        ("torso_1_joint", "gripper_left_base_link_joint"),
        ("torso_1_joint", "gripper_right_base_link_joint"),
    ];
    assert_eq!(ends.len(), expect.len(), "{ends:?}");
    for (a, b) in expect {
        assert!(
            ends.contains(&(a.into(), b.into())),
            "missing chain {a} -> {b}: {ends:?}"
        );
    }
    // The head chain passes the head joint; the arm chains pass the elbows.
    let through = |joint: &str| {
        let k = r.key_point(joint).unwrap();
        r.chains()
            .iter()
            .position(|c| c.key_points.contains(&k))
            .unwrap()
    };
    assert_eq!(through("head_1_joint"), through("head_2_joint"));
    assert_eq!(
        through("arm_left_4_joint"),
        through("gripper_left_base_link_joint")
    );
    assert_eq!(through("leg_left_4_joint"), through("leg_left_6_link:end"));
    // torso_2_joint has zero offset from torso_1_joint: one key point with an alias.
    assert_eq!(
        r.key_point("torso_2_joint").unwrap(),
        r.key_point("torso_1_joint").unwrap()
    );
}

#[test]
fn solo12_has_four_legs_meeting_at_the_base() {
    let r = load("solo12.urdf");
    assert_eq!(r.dof(), 12);
    assert_eq!(
        junction_names(&r),
        ["base_link"].iter().map(|s| s.to_string()).collect()
    );
    let deg = r.topology().degrees();
    assert_eq!(deg[r.root()], 4);
    let ends: BTreeSet<(String, String)> = chain_ends(&r).into_iter().collect();
    let expect: BTreeSet<(String, String)> = ["FL", "FR", "HL", "HR"]
        .iter()
        .map(|l| ("base_link".to_string(), format!("{l}_ANKLE")))
        .collect();
    assert_eq!(ends, expect);
}

#[test]
fn talos_loads_and_its_malformed_mesh_scale_warns_naming_the_link() {
    // In the shipped file the two `${reflect*1}` scales sit inside XML comments, so the file
    // loads as is.
    let text = std::fs::read_to_string(data("talos_reduced_box.urdf")).unwrap();
    assert!(text.contains("${reflect*1}"));
    let plain = urdf_from_str(&text, None, None, &TopologyOptions::default()).unwrap();
    assert!(!plain.warnings().iter().any(|w| w.contains("scale")));
    // Un-comment those two <collision> blocks: the malformed attribute is now live.
    let mut live = String::new();
    let mut rest = text.as_str();
    let mut uncommented = 0;
    while let Some(start) = rest.find("<!--") {
        let end = start + rest[start..].find("-->").unwrap() + 3;
        let comment = &rest[start..end];
        live.push_str(&rest[..start]);
        if comment.contains("${reflect*1}") {
            live.push_str(&comment[4..comment.len() - 3]);
            uncommented += 1;
        } else {
            live.push_str(comment);
        }
        rest = &rest[end..];
    }
    live.push_str(rest);
    assert_eq!(uncommented, 2);
    let r = urdf_from_str(&live, None, None, &TopologyOptions::default()).unwrap();
    let scale_warnings: Vec<&String> = r
        .warnings()
        .iter()
        .filter(|w| w.contains("${reflect*1}"))
        .collect();
    assert_eq!(scale_warnings.len(), 2, "{:?}", r.warnings());
    assert!(
        scale_warnings[0].contains("link 'leg_left_6_link'"),
        "{}",
        scale_warnings[0]
    );
    assert!(
        scale_warnings[1].contains("link 'leg_right_6_link'"),
        "{}",
        scale_warnings[1]
    );
    // Same structure as before.
    assert_eq!(chain_ends(&r), chain_ends(&plain));
}

#[test]
fn panda_key_points_match_hand_computed_kinematics() {
    let r = load("panda.urdf");
    let j3 = r.key_point("panda_joint3").unwrap();
    let j4 = r.key_point("panda_joint4").unwrap();
    for (a1, a2, a3) in [(0.0, 0.0, 0.0), (0.3, -0.7, 1.1), (-2.0, 1.2, -0.4)] {
        let mut q = vec![0.0; 8];
        q[0] = a1;
        q[1] = a2;
        q[2] = a3;
        let p = r.positions_vec(&q).unwrap();
        // link1 = Trans(0,0,0.333) Rz(a1); link2 = link1 Rx(-pi/2) Rz(a2);
        // joint3 origin = link2 * (0,-0.316,0); link3 = ... Rx(pi/2) Rz(a3);
        // joint4 origin = link3 * (0.0825, 0, 0).
        let link2 = |v: V| add([0.0, 0.0, 0.333], rz(a1, rx(-FRAC_PI_2, rz(a2, v))));
        assert_close(p[j3], link2([0.0, -0.316, 0.0]), "panda_joint3");
        let in_link2 = add(
            [0.0, -0.316, 0.0],
            rx(FRAC_PI_2, rz(a3, [0.0825, 0.0, 0.0])),
        );
        assert_close(p[j4], link2(in_link2), "panda_joint4");
    }
}

#[test]
#[allow(clippy::approx_constant)] // 1.57079632679 is the URDF's literal, not pi/2
fn ur5_key_points_match_hand_computed_kinematics_with_a_base_pose() {
    // Base moved to (1, 2, 0.5) and turned 90 degrees about z.
    let h = std::f64::consts::FRAC_PI_4;
    let pose = [1.0, 2.0, 0.5, h.cos(), 0.0, 0.0, h.sin()];
    let r = urdf_from_file(&data("ur5.urdf"), Some(pose), &TopologyOptions::default()).unwrap();
    let elbow = r.key_point("elbow_joint").unwrap();
    for (a, b) in [(0.0, 0.0), (0.5, -1.0), (-1.3, 2.2)] {
        let q = [a, b, 0.0, 0.0, 0.0, 0.0];
        let p = r.positions_vec(&q).unwrap();
        let local = add(
            [0.0, 0.0, 0.089159],
            rz(
                a,
                add(
                    [0.0, 0.13585, 0.0],
                    ry(1.57079632679, ry(b, [0.0, -0.1197, 0.425])),
                ),
            ),
        );
        let want = add([1.0, 2.0, 0.5], rz(FRAC_PI_2, local));
        assert_close(p[elbow], want, "elbow_joint");
    }
}

#[test]
fn solo12_knee_matches_hand_computed_kinematics() {
    let r = load("solo12.urdf");
    let knee = r.key_point("FL_KFE").unwrap();
    for (a, b) in [(0.0, 0.0), (0.4, 0.9), (-0.6, -1.5)] {
        let mut q = vec![0.0; 12];
        q[0] = a; // FL_HAA, about x
        q[1] = b; // FL_HFE, about y
        let p = r.positions_vec(&q).unwrap();
        let want = add(
            [0.1946, 0.0875, 0.0],
            rx(a, add([0.0, 0.014, 0.0], ry(b, [0.0, 0.03745, -0.16]))),
        );
        assert_close(p[knee], want, "FL_KFE");
    }
}

#[test]
fn zero_configuration_is_clamped_into_limits() {
    let r = load("panda.urdf");
    // panda_joint4 is limited to [-3.0718, -0.0698].
    let q = r.reference_configuration();
    assert!((q[3] + 0.0698).abs() < 1e-12, "{q:?}");
    assert!(r.within_limits(q));
    assert_eq!(q[0], 0.0);
}

#[test]
fn bodies_have_radii_from_collision_geometry() {
    let r = load("panda.urdf");
    // The base key point sits inside link0's 0.09-radius collision geometry... at most.
    let k = &r.key_points()[r.root()];
    assert!(k.radius > 0.0 && k.radius <= 0.09 + 1e-9, "{}", k.radius);
    assert!(r.bonds().iter().all(|b| b.radius >= 0.0 && b.radius <= 0.1));
}

#[test]
fn prismatic_and_mimic_joints() {
    // base -> slider (prismatic along x from 0.5) -> follower (revolute about z, mimicking the
    // slider with multiplier 2) -> a tip 0.3 along x.
    let text = r#"<robot name="s">
      <link name="base"/>
      <link name="slider"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
      <link name="follower"><collision><origin xyz="0.15 0 0"/><geometry><box size="0.3 0.02 0.02"/></geometry></collision></link>
      <joint name="slide" type="prismatic"><parent link="base"/><child link="slider"/>
        <origin xyz="0.5 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="2" effort="1" velocity="1"/></joint>
      <joint name="turn" type="revolute"><parent link="slider"/><child link="follower"/>
        <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
        <mimic joint="slide" multiplier="2" offset="0.1"/></joint>
    </robot>"#;
    let r = urdf_from_str(text, None, None, &TopologyOptions::default()).unwrap();
    assert_eq!(r.dof(), 1, "the mimic joint is not a configuration value");
    assert_eq!(r.joint_names(), ["slide"]);
    let slide = r.key_point("slide").unwrap();
    let sliding: Vec<_> = r
        .bonds()
        .iter()
        .filter(|b| b.kind == finer_robot_topology::BondKind::Sliding)
        .collect();
    assert_eq!(sliding.len(), 1);
    assert!(sliding[0].a == slide || sliding[0].b == slide);
    let end = r.key_point("follower:end").unwrap();
    for s in [0.0, 0.7, 1.9] {
        let p = r.positions_vec(&[s]).unwrap();
        assert_close(p[slide], [0.5 + s, 0.0, 0.0], "slide");
        // The follower turns by 2 s + 0.1; its geometry reaches 0.3 along its x axis.
        let a = 2.0 * s + 0.1;
        assert_close(
            p[end],
            add([0.5 + s, 0.0, 0.1], rz(a, [0.3, 0.0, 0.0])),
            "follower end",
        );
        // d end / d s = x-axis + 2 * (z x (end - joint)).
        let mut jac = vec![[0.0; 3]];
        r.jacobian(&[s], end, &mut jac).unwrap();
        let want = [1.0 - 2.0 * 0.3 * a.sin(), 2.0 * 0.3 * a.cos(), 0.0];
        assert_close(jac[0], want, "jacobian");
    }
}
