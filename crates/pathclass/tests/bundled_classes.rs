//! Classes of hand-made paths on the bundled scenes.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use finer_jointcover::{DecomposeOptions, bundled, decompose};
use finer_pathclass::Classifier;
use finer_robot_topology::point_robot;

fn classes(scene: &str, paths: &[Vec<Vec<f64>>]) -> Vec<(String, String)> {
    let scene = bundled::load(scene).unwrap().unwrap();
    let cover = decompose(&scene, &DecomposeOptions::default()).unwrap();
    let robot = point_robot(scene.dim()).unwrap();
    let classifier = Classifier::new(&cover, &robot);
    paths
        .iter()
        .map(|p| {
            let c = classifier.classify(p).unwrap();
            (c.class, c.homotopy_string)
        })
        .collect()
}

/// Box in a room, 3D: left, right and over the box are three classes of one homotopy class.
#[test]
fn box_room_3d_left_right_over() {
    let s = vec![1.2, 3.1, 0.9];
    let g = vec![8.7, 2.9, 1.1];
    let left = vec![
        s.clone(),
        vec![2.5, 1.0, 0.9],
        vec![7.5, 1.0, 1.0],
        g.clone(),
    ];
    let right = vec![
        s.clone(),
        vec![2.5, 5.0, 0.9],
        vec![7.5, 5.0, 1.0],
        g.clone(),
    ];
    let over = vec![
        s.clone(),
        vec![4.0, 3.0, 2.8],
        vec![6.2, 3.0, 2.8],
        g.clone(),
    ];
    let c = classes("box-room-3d", &[left, right, over]);
    assert_ne!(c[0].0, c[1].0);
    assert_ne!(c[0].0, c[2].0);
    assert_ne!(c[1].0, c[2].0);
    assert_eq!(c[0].1, c[1].1, "left and right are homotopic");
    assert_eq!(c[0].1, c[2].1, "left and over are homotopic");
}

/// Box in a room, 2D: below and above the box differ in class and in homotopy; two different
/// paths below the box are the same class.
#[test]
fn box_room_2d_below_above() {
    let s = vec![1.2, 3.1];
    let g = vec![8.7, 2.9];
    let below = vec![s.clone(), vec![3.0, 1.0], vec![7.0, 1.2], g.clone()];
    let below2 = vec![
        s.clone(),
        vec![2.0, 0.5],
        vec![5.0, 1.6],
        vec![8.0, 0.7],
        g.clone(),
    ];
    let above = vec![s.clone(), vec![3.0, 5.0], vec![7.0, 4.8], g.clone()];
    let c = classes("box-room-2d", &[below, below2, above]);
    assert_eq!(c[0], c[1]);
    assert_ne!(c[0].0, c[2].0);
    assert_ne!(c[0].1, c[2].1);
}
