//! A pass over the URDF XML before `urdf-rs` parses it: checks joint types (naming the joint
//! when one is unknown, which `urdf-rs` would not), and replaces malformed `<mesh scale>`
//! attributes — e.g. TALOS's unexpanded xacro `1 ${reflect*1} 1` — by no scale, with a warning
//! naming the link, so one bad attribute does not fail the whole robot.

use quick_xml::Writer;
use quick_xml::events::{BytesStart, Event};
use quick_xml::reader::Reader;

use crate::error::{Result, RobotError, RobotErrorKind};

/// Joint types this crate models.
pub(crate) const SUPPORTED: [&str; 4] = ["revolute", "continuous", "prismatic", "fixed"];
/// URDF joint types that exist but are not modelled.
pub(crate) const UNSUPPORTED: [&str; 3] = ["floating", "planar", "spherical"];

/// The cleaned XML text and the warnings raised.
pub(crate) struct Prepassed {
    pub text: String,
    pub warnings: Vec<String>,
}

fn attr(e: &BytesStart<'_>, key: &[u8]) -> Result<Option<String>> {
    for a in e.attributes() {
        let a = a.map_err(|err| syntax(err.to_string()))?;
        if a.key.as_ref() == key {
            let v = a.unescape_value().map_err(|err| syntax(err.to_string()))?;
            return Ok(Some(v.into_owned()));
        }
    }
    Ok(None)
}

fn syntax(msg: String) -> RobotError {
    RobotError::bare(RobotErrorKind::Syntax(format!("malformed XML: {msg}")))
}

fn scale_ok(s: &str) -> bool {
    let parts: Vec<&str> = s.split_whitespace().collect();
    parts.len() == 3
        && parts
            .iter()
            .all(|p| p.parse::<f64>().map(|v| v.is_finite()).unwrap_or(false))
}

/// Runs the pass.
pub(crate) fn prepass(xml: &str) -> Result<Prepassed> {
    let mut reader = Reader::from_str(xml);
    let mut writer = Writer::new(Vec::with_capacity(xml.len()));
    let mut warnings = Vec::new();
    let mut depth = 0usize;
    let mut link: Option<String> = None;
    loop {
        let pos = reader.buffer_position();
        let event = reader.read_event().map_err(|e| {
            syntax(format!(
                "{e} (near byte {})",
                reader.error_position().max(pos)
            ))
        })?;
        let mut replaced: Option<Event<'static>> = None;
        match &event {
            Event::Start(e) | Event::Empty(e) => {
                let name = e.name();
                let name = name.as_ref();
                if depth == 1 && name == b"link" {
                    link = attr(e, b"name")?;
                }
                if depth == 1 && name == b"joint" {
                    let jname = attr(e, b"name")?.unwrap_or_default();
                    let object = format!("joint '{jname}'");
                    match attr(e, b"type")? {
                        None => {
                            return Err(RobotError::invalid(object, "has no type attribute"));
                        }
                        Some(t) if SUPPORTED.contains(&t.as_str()) => {}
                        Some(t) if UNSUPPORTED.contains(&t.as_str()) => {
                            return Err(RobotError::new(
                                object,
                                RobotErrorKind::UnsupportedJointType(t),
                            ));
                        }
                        Some(t) => {
                            return Err(RobotError::new(
                                object,
                                RobotErrorKind::UnknownJointType(t),
                            ));
                        }
                    }
                }
                if name == b"mesh"
                    && let Some(scale) = attr(e, b"scale")?
                    && !scale_ok(&scale)
                {
                    let owner = link.clone().unwrap_or_else(|| "?".into());
                    warnings.push(format!(
                        "link '{owner}': mesh scale \"{scale}\" is not three numbers \
                         (unexpanded xacro?); the scale is ignored"
                    ));
                    let mut fixed = BytesStart::new(String::from_utf8_lossy(name).into_owned());
                    for a in e.attributes() {
                        let a = a.map_err(|err| syntax(err.to_string()))?;
                        if a.key.as_ref() != b"scale" {
                            fixed.push_attribute(a);
                        }
                    }
                    replaced = Some(if matches!(event, Event::Empty(_)) {
                        Event::Empty(fixed.into_owned())
                    } else {
                        Event::Start(fixed.into_owned())
                    });
                }
                if matches!(event, Event::Start(_)) {
                    depth += 1;
                }
            }
            Event::End(e) => {
                depth = depth.saturating_sub(1);
                if depth == 1 && e.name().as_ref() == b"link" {
                    link = None;
                }
            }
            Event::Eof => break,
            _ => {}
        }
        let result = match replaced {
            Some(r) => writer.write_event(r),
            None => writer.write_event(event),
        };
        result.map_err(|e| syntax(e.to_string()))?;
    }
    let text = String::from_utf8(writer.into_inner()).map_err(|e| syntax(e.to_string()))?;
    Ok(Prepassed { text, warnings })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_scale_is_removed_with_a_warning() {
        let xml = r#"<robot name="r"><link name="foot"><collision><geometry>
            <mesh filename="a.stl" scale="1 ${reflect*1} 1"/></geometry></collision></link></robot>"#;
        let p = prepass(xml).unwrap();
        assert_eq!(p.warnings.len(), 1);
        assert!(p.warnings[0].contains("'foot'"), "{}", p.warnings[0]);
        assert!(!p.text.contains("reflect"));
        assert!(p.text.contains("a.stl"));
    }

    #[test]
    fn unknown_joint_type_names_the_joint() {
        let xml = r#"<robot name="r"><link name="a"/><link name="b"/>
            <joint name="j" type="ball"><parent link="a"/><child link="b"/></joint></robot>"#;
        let e = prepass(xml).err().unwrap();
        assert_eq!(e.kind, RobotErrorKind::UnknownJointType("ball".into()));
        assert!(e.to_string().contains("joint 'j'"));
    }
}
