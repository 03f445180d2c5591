//! The scenes shipped with finer, embedded in the binary (for `finer demo` and tests).
//!
//! Each is a small hand-written `finer-scene/1` file in the crate's `scenes/` folder, with a
//! point or disc robot, at least one query and a `meta.description`.

/// `(name, JSON text)` of every bundled scene, in a fixed order.
pub const SCENES: &[(&str, &str)] = &[];

/// The JSON text of the bundled scene with this name.
pub fn get(name: &str) -> Option<&'static str> {
    SCENES.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}
