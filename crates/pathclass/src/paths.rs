//! `finer-paths/1` files: named polylines of configurations (SCENE_FORMAT.md, "Paths").

use std::path::Path;

use serde::Deserialize;

/// A named path: the polyline through its waypoints, each a configuration of the robot.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NamedPath {
    /// The path's name.
    pub name: String,
    /// Configurations in order.
    pub waypoints: Vec<Vec<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PathsFile {
    format: String,
    paths: Vec<NamedPath>,
}

/// Why a paths file could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PathsError {
    /// The file could not be read.
    #[error("{file}: {message}")]
    Io {
        /// The file.
        file: String,
        /// The system's message.
        message: String,
    },
    /// Not valid `finer-paths/1` JSON.
    #[error("{file}:{line}:{column}: {message}")]
    Json {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A problem with one path.
    #[error("{file}: path \"{path}\": {message}")]
    Path {
        /// The file.
        file: String,
        /// The path's name.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// A problem with the file as a whole.
    #[error("{file}: {message}")]
    File {
        /// The file.
        file: String,
        /// What is wrong.
        message: String,
    },
}

/// Parses `finer-paths/1` text. `file` names the source in messages; `dof` is the robot's
/// configuration length, checked for every waypoint.
///
/// # Errors
/// JSON syntax (with line and column), unknown fields, a wrong format string, duplicate path
/// names, empty paths, non-finite numbers or waypoints of the wrong length.
pub fn parse_paths(text: &str, file: &str, dof: usize) -> Result<Vec<NamedPath>, PathsError> {
    let parsed: PathsFile = serde_json::from_str(text).map_err(|e| PathsError::Json {
        file: file.to_string(),
        line: e.line(),
        column: e.column(),
        message: e
            .to_string()
            .split(" at line ")
            .next()
            .unwrap_or("")
            .to_string(),
    })?;
    if parsed.format != "finer-paths/1" {
        return Err(PathsError::File {
            file: file.to_string(),
            message: format!(
                "format is \"{}\", expected \"finer-paths/1\"",
                parsed.format
            ),
        });
    }
    let mut names = std::collections::BTreeSet::new();
    for p in &parsed.paths {
        let err = |message: String| PathsError::Path {
            file: file.to_string(),
            path: p.name.clone(),
            message,
        };
        if !names.insert(p.name.clone()) {
            return Err(err("the name is used by an earlier path".into()));
        }
        if p.waypoints.is_empty() {
            return Err(err("it has no waypoints".into()));
        }
        for (i, w) in p.waypoints.iter().enumerate() {
            if w.len() != dof {
                return Err(err(format!(
                    "waypoint {i} has {} numbers, the robot's configuration has {dof}",
                    w.len()
                )));
            }
            if let Some(x) = w.iter().find(|x| !x.is_finite()) {
                return Err(err(format!("waypoint {i} has the non-finite number {x}")));
            }
        }
    }
    Ok(parsed.paths)
}

/// Reads and parses a `finer-paths/1` file.
///
/// # Errors
/// As [`parse_paths`], or the file cannot be read.
pub fn load_paths(path: &Path, dof: usize) -> Result<Vec<NamedPath>, PathsError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| PathsError::Io {
        file: file.clone(),
        message: e.to_string(),
    })?;
    parse_paths(&text, &file, dof)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_checks() {
        let ok = r#"{"format": "finer-paths/1", "paths": [{"name": "a", "waypoints": [[0, 1], [2, 3]]}]}"#;
        let p = parse_paths(ok, "x.paths.json", 2).unwrap();
        assert_eq!(p[0].waypoints, vec![vec![0.0, 1.0], vec![2.0, 3.0]]);
        let e = parse_paths(ok, "x.paths.json", 3).unwrap_err();
        assert!(
            e.to_string()
                .contains("path \"a\": waypoint 0 has 2 numbers"),
            "{e}"
        );
        let e = parse_paths(
            r#"{"format": "finer-paths/1", "paths": [{"name": "a", "waypoint": []}]}"#,
            "f",
            2,
        )
        .unwrap_err();
        assert!(matches!(e, PathsError::Json { line: 1, .. }), "{e}");
        let e = parse_paths("{\n  \"format\": 3\n}", "f", 2).unwrap_err();
        assert!(matches!(e, PathsError::Json { line: 2, .. }), "{e}");
        let dup = r#"{"format": "finer-paths/1", "paths": [{"name": "a", "waypoints": [[0, 1]]}, {"name": "a", "waypoints": [[0, 1]]}]}"#;
        assert!(
            parse_paths(dup, "f", 2)
                .unwrap_err()
                .to_string()
                .contains("earlier path")
        );
        let inf =
            r#"{"format": "finer-paths/1", "paths": [{"name": "a", "waypoints": [[0, 1e999]]}]}"#;
        // serde_json refuses numbers beyond f64 while parsing, with the position.
        let e = parse_paths(inf, "f", 2).unwrap_err();
        assert!(
            matches!(&e, PathsError::Json { line: 1, .. })
                && e.to_string().contains("out of range"),
            "{e}"
        );
        let fmt = r#"{"format": "finer-paths/2", "paths": []}"#;
        assert!(
            parse_paths(fmt, "f", 2)
                .unwrap_err()
                .to_string()
                .contains("expected")
        );
    }
}
