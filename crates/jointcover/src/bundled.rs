//! The scenes shipped with finer, embedded in the binary (for `finer demo` and tests).
//!
//! Each is a small hand-written `finer-scene/1` file in the crate's `scenes/` folder, with a
//! point or disc robot, at least one query and a `meta.description`. All use walls `"split"`.
//!
//! | name | dim | what it shows |
//! |---|---|---|
//! | `box-room-3d` | 3 | a box on the floor: left, right and over are three classes |
//! | `box-room-2d` | 2 | the same seen from above: two classes |
//! | `two-pillars-3d` | 3 | the paper's Figure 1: pillars with platforms, one touching the ceiling |
//! | `three-boxes-3d` | 3 | a 0.15 gap between two boxes, too narrow for the ball robot |
//! | `random-polygons-2d` | 2 | eight fixed polygons, some concave, some clockwise |
//! | `maze-2d` | 2 | a maze of touching bars and stubs |

/// `(name, JSON text)` of every bundled scene, in a fixed order.
pub const SCENES: &[(&str, &str)] = &[
    (
        "box-room-3d",
        include_str!("../scenes/box-room-3d.scene.json"),
    ),
    (
        "box-room-2d",
        include_str!("../scenes/box-room-2d.scene.json"),
    ),
    (
        "two-pillars-3d",
        include_str!("../scenes/two-pillars-3d.scene.json"),
    ),
    (
        "three-boxes-3d",
        include_str!("../scenes/three-boxes-3d.scene.json"),
    ),
    (
        "random-polygons-2d",
        include_str!("../scenes/random-polygons-2d.scene.json"),
    ),
    ("maze-2d", include_str!("../scenes/maze-2d.scene.json")),
];

/// The JSON text of the bundled scene with this name.
pub fn get(name: &str) -> Option<&'static str> {
    SCENES.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The bundled scene with this name, loaded (its file is reported as `bundled:NAME`).
///
/// # Errors
/// Only if a bundled file were invalid, which the crate's tests rule out.
pub fn load(name: &str) -> Option<Result<crate::scene::Scene, crate::scene::SceneError>> {
    get(name).map(|text| {
        let label = format!("bundled:{name}");
        crate::scene::Scene::from_json_str(text, Some(std::path::Path::new(&label)))
    })
}
