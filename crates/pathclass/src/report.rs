//! The `finer-classes/1` JSON report (SPEC section 5).

use serde::Serialize;

use crate::{Classifier, PathClass};

/// The `finer-classes/1` document.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ClassesReport {
    /// Always `"finer-classes/1"`.
    pub format: &'static str,
    /// Every path with its class.
    pub paths: Vec<PathEntry>,
    /// Every class, in order of first appearance, with its paths.
    pub classes: Vec<ClassEntry>,
}

/// A classified path.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct PathEntry {
    /// The path's name.
    pub name: String,
    /// Its class key.
    pub class: String,
    /// Its homotopy key.
    pub homotopy: String,
    /// Its word: states and crossings as text.
    pub word: Vec<String>,
}

/// A class and the paths in it.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ClassEntry {
    /// The class key.
    pub class: String,
    /// The homotopy class it falls in.
    pub homotopy: String,
    /// Names of its paths, in input order.
    pub paths: Vec<String>,
}

impl ClassesReport {
    /// The report for named, classified paths.
    pub fn new(classifier: &Classifier<'_>, results: &[(String, PathClass)]) -> Self {
        let cover = classifier.cover();
        let paths: Vec<PathEntry> = results
            .iter()
            .map(|(name, c)| PathEntry {
                name: name.clone(),
                class: c.class.clone(),
                homotopy: c.homotopy_string.clone(),
                word: c.word.render(cover),
            })
            .collect();
        let mut classes: Vec<ClassEntry> = Vec::new();
        for p in &paths {
            match classes.iter_mut().find(|c| c.class == p.class) {
                Some(c) => c.paths.push(p.name.clone()),
                None => classes.push(ClassEntry {
                    class: p.class.clone(),
                    homotopy: p.homotopy.clone(),
                    paths: vec![p.name.clone()],
                }),
            }
        }
        ClassesReport {
            format: "finer-classes/1",
            paths,
            classes,
        }
    }

    /// Number of distinct homotopy classes among the classes.
    pub fn homotopy_count(&self) -> usize {
        let mut h: Vec<&str> = self.classes.iter().map(|c| c.homotopy.as_str()).collect();
        h.sort_unstable();
        h.dedup();
        h.len()
    }

    /// Pretty-printed JSON text.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}
