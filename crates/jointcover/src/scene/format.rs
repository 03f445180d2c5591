//! The `finer-scene/1` file format as serde types (unknown fields rejected everywhere except
//! under `meta`), and parsing with positions: every obstacle and query is parsed from its own
//! slice of the text so that a problem inside it names it and still has a line and column.

use serde::Deserialize;
use serde_json::Value;
use serde_json::value::RawValue;

use super::WallsMode;
use super::error::{SceneError, Within};

/// The top level of a scene file; obstacles and queries are kept raw to be parsed one by one.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile<'a> {
    format: String,
    dim: u64,
    bounds: BoundsSpec,
    #[serde(default)]
    walls: WallsMode,
    #[serde(borrow, default)]
    obstacles: Vec<&'a RawValue>,
    #[serde(default)]
    robot: Option<Value>,
    #[serde(borrow, default)]
    queries: Vec<&'a RawValue>,
    #[serde(default)]
    meta: Value,
}

/// `bounds`: the workspace box.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundsSpec {
    /// Smallest corner.
    pub min: Vec<f64>,
    /// Largest corner.
    pub max: Vec<f64>,
}

/// `box`: an axis-aligned box.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSpec {
    /// Smallest corner.
    pub min: Vec<f64>,
    /// Largest corner.
    pub max: Vec<f64>,
}

/// `mesh`: an inline triangle mesh.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshSpec {
    /// Vertex positions.
    pub vertices: Vec<[f64; 3]>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
}

/// `prism`: a vertical extrusion of a simple polygon.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrismSpec {
    /// The footprint.
    pub polygon: Vec<[f64; 2]>,
    /// Bottom and top height.
    pub z: [f64; 2],
}

/// One obstacle as written in the file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// Unique name.
    pub name: String,
    /// A 2D polygon.
    #[serde(default)]
    pub polygon: Option<Vec<[f64; 2]>>,
    /// A 2D or 3D box.
    #[serde(default, rename = "box")]
    pub box_: Option<BoxSpec>,
    /// An inline 3D mesh.
    #[serde(default)]
    pub mesh: Option<MeshSpec>,
    /// A 3D mesh file, relative to the scene file.
    #[serde(default)]
    pub mesh_file: Option<String>,
    /// A 3D prism.
    #[serde(default)]
    pub prism: Option<PrismSpec>,
}

/// One query as written in the file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuerySpec {
    /// Name.
    pub name: String,
    /// Start configuration.
    pub start: Vec<f64>,
    /// Goal configuration.
    pub goal: Vec<f64>,
}

/// A parsed scene file, not yet checked geometrically.
pub struct ParsedScene {
    /// The `format` string.
    pub format: String,
    /// The `dim` number.
    pub dim: u64,
    /// The workspace box.
    pub bounds: BoundsSpec,
    /// The walls mode.
    pub walls: WallsMode,
    /// Obstacles in file order.
    pub obstacles: Vec<ObstacleSpec>,
    /// The robot, untouched.
    pub robot: Option<Value>,
    /// Queries in file order.
    pub queries: Vec<QuerySpec>,
    /// Free-form metadata.
    pub meta: Value,
}

/// Line and column (from 1) of byte `offset` in `text`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before
        .rfind('\n')
        .map_or(before.len(), |nl| before.len() - nl - 1)
        + 1;
    (line, column)
}

/// Makes serde_json's messages read well on one line after a position.
fn tidy(e: &serde_json::Error) -> String {
    let mut msg = e.to_string();
    if let Some(cut) = msg.rfind(" at line ") {
        msg.truncate(cut);
    }
    if msg == "number out of range" {
        msg = "number out of range: every number must be a finite 64-bit float".into();
    }
    msg
}

fn json_error(
    file: &str,
    text: &str,
    base: usize,
    within: Option<Within>,
    e: &serde_json::Error,
) -> SceneError {
    // serde_json's position is relative to the slice it parsed, which starts at byte `base`.
    let (bl, bc) = line_column(text, base);
    let (l, c) = (e.line().max(1), e.column().max(1));
    let (line, column) = if l == 1 {
        (bl, bc + c - 1)
    } else {
        (bl + l - 1, c)
    };
    SceneError::Json {
        file: file.to_string(),
        line,
        column,
        within,
        message: tidy(e),
    }
}

/// The name to call a raw obstacle or query by in messages: its `name` if readable, else `#k`.
fn raw_name(raw: &RawValue, k: usize) -> String {
    /// Reads only `name`, skipping everything else unchecked (so a bad number elsewhere in the
    /// object does not hide the name).
    #[derive(Deserialize)]
    struct NameOnly {
        name: Option<String>,
    }
    serde_json::from_str::<NameOnly>(raw.get())
        .ok()
        .and_then(|v| v.name)
        .unwrap_or_else(|| format!("#{}", k + 1))
}

/// Parses the text of a scene file. Syntax errors stop at the first; problems inside obstacles
/// and queries are collected, one per object.
pub fn parse(file: &str, text: &str) -> Result<ParsedScene, Vec<SceneError>> {
    let top: SceneFile<'_> =
        serde_json::from_str(text).map_err(|e| vec![json_error(file, text, 0, None, &e)])?;
    let offset_of =
        |raw: &RawValue| (raw.get().as_ptr() as usize).saturating_sub(text.as_ptr() as usize);
    let mut errors = Vec::new();
    let mut obstacles = Vec::with_capacity(top.obstacles.len());
    for (k, raw) in top.obstacles.iter().enumerate() {
        match serde_json::from_str::<ObstacleSpec>(raw.get()) {
            Ok(o) => obstacles.push(o),
            Err(e) => errors.push(json_error(
                file,
                text,
                offset_of(raw),
                Some(Within::Obstacle(raw_name(raw, k))),
                &e,
            )),
        }
    }
    let mut queries = Vec::with_capacity(top.queries.len());
    for (k, raw) in top.queries.iter().enumerate() {
        match serde_json::from_str::<QuerySpec>(raw.get()) {
            Ok(q) => queries.push(q),
            Err(e) => errors.push(json_error(
                file,
                text,
                offset_of(raw),
                Some(Within::Query(raw_name(raw, k))),
                &e,
            )),
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    Ok(ParsedScene {
        format: top.format,
        dim: top.dim,
        bounds: top.bounds,
        walls: top.walls,
        obstacles,
        robot: top.robot,
        queries,
        meta: top.meta,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_inside_obstacles_are_absolute() {
        let text = "{\"format\": \"finer-scene/1\", \"dim\": 2,\n \"bounds\": {\"min\": [0, 0], \"max\": [1, 1]},\n \"obstacles\": [\n  {\"name\": \"A\",\n   \"colour\": 3}\n ]}";
        let errs = parse("s.json", text).err().unwrap();
        let SceneError::Json {
            line,
            column,
            within,
            message,
            ..
        } = &errs[0]
        else {
            panic!("{errs:?}")
        };
        assert_eq!(*line, 5);
        assert_eq!(within, &Some(Within::Obstacle("A".into())));
        assert!(message.contains("colour"), "{message}");
        assert!(*column > 3 && *column < 16, "{column}");
    }
}
