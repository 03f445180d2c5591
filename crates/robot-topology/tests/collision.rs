//! Collision, self-collision and clearance queries, with hand-computed expectations.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a failure should panic

use std::f64::consts::PI;
use std::path::PathBuf;

use finer_robot_topology::{
    Environment, PlanarBase, QueryCount, TopologyOptions, disc_robot, planar_chain, point_robot,
    urdf_from_file, urdf_from_str,
};

fn chain() -> finer_robot_topology::Robot {
    // Free base, three unit links, radius 0.1.
    planar_chain(
        PlanarBase::Free,
        &[1.0, 1.0, 1.0],
        0.1,
        None,
        &TopologyOptions::default(),
    )
    .unwrap()
}

#[test]
fn planar_chain_against_a_box() {
    let r = chain();
    let mut env = Environment::new(2).unwrap();
    env.add_box(&[4.0, -1.0], &[5.0, 1.0]).unwrap();
    let mut count = QueryCount::default();
    // Lying along +x from the origin: tip at x = 3, capsule reaches 3.1; box starts at 4.
    let q = [0.0, 0.0, 0.0, 0.0, 0.0];
    assert!(!r.env_collision(&q, &env, &mut count).unwrap());
    let c = r.clearance(&q, &env, &mut count).unwrap();
    assert!((c - 0.9).abs() < 1e-9, "clearance {c}");
    // Shift the base by 1: the tip capsule (x up to 4.1) enters the box.
    let q = [1.0, 0.0, 0.0, 0.0, 0.0];
    assert!(r.env_collision(&q, &env, &mut count).unwrap());
    assert_eq!(r.clearance(&q, &env, &mut count).unwrap(), 0.0);
    // Far above the box: free again, clearance = 3 - 1 - 0.1.
    let q = [3.0, 4.0, 0.0, 0.0, 0.0];
    assert!(!r.in_collision(&q, &env, &mut count).unwrap());
    let c = r.clearance(&q, &env, &mut count).unwrap();
    assert!((c - 2.9).abs() < 1e-9, "clearance {c}");
    assert_eq!(count.configurations, 6);
    assert!(count.shape_pairs > 0);
}

#[test]
fn robot_entirely_inside_an_obstacle_collides() {
    let mut env = Environment::new(2).unwrap();
    env.add_polygon(&[[-10.0, -10.0], [10.0, -10.0], [10.0, 10.0], [-10.0, 10.0]])
        .unwrap();
    let mut count = QueryCount::default();
    assert!(chain().env_collision(&[0.0; 5], &env, &mut count).unwrap());
    let p = point_robot(2).unwrap();
    assert!(p.env_collision(&[1.0, 2.0], &env, &mut count).unwrap());
    assert!(!p.env_collision(&[11.0, 2.0], &env, &mut count).unwrap());
    // Point exactly on the boundary counts as touching.
    assert!(p.env_collision(&[10.0, 2.0], &env, &mut count).unwrap());
}

#[test]
fn planar_chain_self_collision() {
    let r = chain();
    let mut count = QueryCount::default();
    assert!(!r.self_collision(&[0.0; 5], &mut count).unwrap());
    // Fold link 3 back onto link 1 (two half turns): links 1 and 3 overlap.
    assert!(
        r.self_collision(&[0.0, 0.0, 0.0, PI * 0.9, PI * 0.9], &mut count)
            .unwrap()
    );
    // Links 1 and 3 are the only non-adjacent pair of a 3-link chain.
    assert_eq!(
        r.self_collision_pairs(),
        vec![("link1".into(), "link3".into())]
    );
    assert_eq!(count.shape_pairs, 2);
}

#[test]
fn disc_and_ball_robots() {
    let disc = disc_robot(2, 0.5).unwrap();
    let mut env = Environment::new(2).unwrap();
    env.add_box(&[1.0, -1.0], &[2.0, 1.0]).unwrap();
    let mut count = QueryCount::default();
    assert!(!disc.env_collision(&[0.4, 0.0], &env, &mut count).unwrap());
    assert!(disc.env_collision(&[0.6, 0.0], &env, &mut count).unwrap());
    let c = disc.clearance(&[0.0, 0.0], &env, &mut count).unwrap();
    assert!((c - 0.5).abs() < 1e-9, "{c}");

    let ball = disc_robot(3, 0.5).unwrap();
    let mut env3 = Environment::new(3).unwrap();
    env3.add_box(&[1.0, -1.0, -1.0], &[2.0, 1.0, 1.0]).unwrap();
    assert!(
        !ball
            .env_collision(&[0.4, 0.0, 0.0], &env3, &mut count)
            .unwrap()
    );
    assert!(
        ball.env_collision(&[0.6, 0.0, 0.0], &env3, &mut count)
            .unwrap()
    );
    // Inside the box without touching its surface.
    let small = disc_robot(3, 0.1).unwrap();
    assert!(
        small
            .env_collision(&[1.5, 0.0, 0.0], &env3, &mut count)
            .unwrap()
    );
    let c = ball
        .clearance(&[-1.0, 0.0, 0.0], &env3, &mut count)
        .unwrap();
    assert!((c - 1.5).abs() < 1e-9, "{c}");
    // Dimension mismatch is an error.
    assert!(ball.env_collision(&[0.0; 3], &env, &mut count).is_err());
}

#[test]
fn panda_against_a_box_and_itself() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let r = urdf_from_file(&dir.join("panda.urdf"), None, &TopologyOptions::default()).unwrap();
    let q = r.reference_configuration().to_vec();
    let mut count = QueryCount::default();
    let mut env = Environment::new(3).unwrap();
    env.add_box(&[2.0, 2.0, 0.0], &[3.0, 3.0, 1.0]).unwrap();
    assert!(!r.in_collision(&q, &env, &mut count).unwrap());
    // A box around the elbow.
    let p = r.positions_vec(&q).unwrap();
    let e = p[r.key_point("panda_joint4").unwrap()];
    let mut env2 = Environment::new(3).unwrap();
    env2.add_box(
        &[e[0] - 0.05, e[1] - 0.05, e[2] - 0.05],
        &[e[0] + 0.05, e[1] + 0.05, e[2] + 0.05],
    )
    .unwrap();
    assert!(r.env_collision(&q, &env2, &mut count).unwrap());
    // Entirely inside a large box, touching no face: still a collision.
    let mut inside = Environment::new(3).unwrap();
    inside
        .add_box(&[-5.0, -5.0, -5.0], &[5.0, 5.0, 5.0])
        .unwrap();
    assert!(r.env_collision(&q, &inside, &mut count).unwrap());
    assert_eq!(r.clearance(&q, &inside, &mut count).unwrap(), 0.0);
    // Clearance from the far box is positive and below the distance from the base to it.
    let c = r.clearance(&q, &env, &mut count).unwrap();
    assert!(c > 1.0 && c < 2.0_f64.hypot(2.0), "{c}");
    // The reference configuration is free of self-collision; folding the elbow fully is not.
    assert!(!r.self_collision(&q, &mut count).unwrap());
    let mut folded = q.clone();
    folded[1] = 1.7;
    folded[3] = -3.0;
    assert!(r.self_collision(&folded, &mut count).unwrap());
    assert!(!r.self_collision_pairs().is_empty());
}

#[test]
fn a_loaded_mesh_is_used_without_warning() {
    // A 0.2 m cube as ASCII STL next to the URDF.
    let dir = std::env::temp_dir().join(format!("finer-robot-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let v = |i: usize| {
        [
            if i & 1 == 0 { -0.1 } else { 0.1 },
            if i & 2 == 0 { -0.1 } else { 0.1 },
            if i & 4 == 0 { -0.1 } else { 0.1 },
        ]
    };
    let tris = [
        [0, 2, 3],
        [0, 3, 1],
        [4, 5, 7],
        [4, 7, 6],
        [0, 1, 5],
        [0, 5, 4],
        [2, 6, 7],
        [2, 7, 3],
        [0, 4, 6],
        [0, 6, 2],
        [1, 3, 7],
        [1, 7, 5],
    ];
    let mut stl = String::from("solid cube\n");
    for t in tris {
        stl.push_str(" facet normal 0 0 0\n  outer loop\n");
        for i in t {
            let p = v(i);
            stl.push_str(&format!("   vertex {} {} {}\n", p[0], p[1], p[2]));
        }
        stl.push_str("  endloop\n endfacet\n");
    }
    stl.push_str("endsolid cube\n");
    std::fs::write(dir.join("cube.stl"), stl).unwrap();
    let urdf = r#"<robot name="m">
      <link name="base"/>
      <link name="tool"><collision><origin xyz="0 0 0.5"/>
        <geometry><mesh filename="cube.stl" scale="1 1 2"/></geometry></collision></link>
      <joint name="j" type="revolute"><parent link="base"/><child link="tool"/>
        <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
    </robot>"#;
    let r = urdf_from_str(urdf, Some(&dir), None, &TopologyOptions::default()).unwrap();
    assert!(r.warnings().is_empty(), "{:?}", r.warnings());
    // Scaled by 2 in z: the hull spans z in [0.3, 0.7] above the origin.
    let mut count = QueryCount::default();
    let mut env = Environment::new(3).unwrap();
    env.add_box(&[-0.05, -0.05, 0.65], &[0.05, 0.05, 0.9])
        .unwrap();
    assert!(r.env_collision(&[0.0], &env, &mut count).unwrap());
    let mut env_above = Environment::new(3).unwrap();
    env_above
        .add_box(&[-0.05, -0.05, 0.75], &[0.05, 0.05, 0.9])
        .unwrap();
    assert!(!r.env_collision(&[0.0], &env_above, &mut count).unwrap());
    let c = r.clearance(&[1.0], &env_above, &mut count).unwrap();
    assert!((c - 0.05).abs() < 1e-6, "{c}");
    // The link's end point is the centre of the mesh's bounding box.
    let end = r.key_point("tool:end").unwrap();
    let p = r.positions_vec(&[0.0]).unwrap();
    assert!((p[end][2] - 0.5).abs() < 1e-9, "{:?}", p[end]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn environment_rejects_bad_geometry() {
    let mut env2 = Environment::new(2).unwrap();
    assert!(env2.add_polygon(&[[0.0, 0.0], [1.0, 0.0]]).is_err());
    assert!(
        env2.add_polygon(&[[0.0, 0.0], [1.0, f64::NAN], [0.0, 1.0]])
            .is_err()
    );
    assert!(env2.add_mesh(&[[0.0; 3]], &[[0, 0, 0]]).is_err());
    let mut env3 = Environment::new(3).unwrap();
    assert!(
        env3.add_mesh(&[[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], &[[0, 1, 5]])
            .is_err()
    );
    assert!(env3.add_box(&[0.0, 0.0, 0.0], &[1.0, 0.0, 1.0]).is_err());
    assert!(Environment::new(4).is_err());
    let env = Environment::from_polygons(&[vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]]).unwrap();
    assert_eq!(env.len(), 1);
}

#[test]
fn odd_meshes_never_panic() {
    let v = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, -1.0, 0.0],
    ];
    let cases: Vec<Vec<[u32; 3]>> = vec![
        vec![[0, 0, 1]],                       // degenerate triangle
        vec![[0, 1, 2], [0, 1, 3], [0, 1, 4]], // three triangles on one edge (non-manifold)
        vec![[0, 1, 2], [0, 2, 1]],            // the same triangle both ways
        vec![[0, 1, 2]],                       // open surface
    ];
    let ball = disc_robot(3, 0.2).unwrap();
    for t in cases {
        let mut env = Environment::new(3).unwrap();
        if env.add_mesh(&v, &t).is_ok() {
            let mut count = QueryCount::default();
            let _ = ball
                .env_collision(&[0.1, 0.1, 0.1], &env, &mut count)
                .unwrap();
            let _ = ball.clearance(&[3.0, 3.0, 3.0], &env, &mut count).unwrap();
        }
    }
}
