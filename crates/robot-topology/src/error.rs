//! The crate's error type: which file, which object (link, joint, JSON field), what went wrong.

use std::fmt;
use std::path::{Path, PathBuf};

/// What went wrong, without the "where" (that is in [`RobotError`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RobotErrorKind {
    /// The file could not be read.
    #[error("cannot read file: {0}")]
    Io(String),
    /// The file is not well-formed XML / URDF, or its JSON is malformed.
    #[error("{0}")]
    Syntax(String),
    /// A joint names a parent or child link that is not defined.
    #[error("{role} link '{link}' is not defined")]
    MissingLink {
        /// `"parent"` or `"child"`.
        role: &'static str,
        /// The undefined link's name.
        link: String,
    },
    /// The joints form a cycle (a URDF must be a tree).
    #[error("the joints form a cycle through link '{0}' (a URDF must be a tree)")]
    Cycle(String),
    /// A joint's `type` attribute is not a URDF joint type.
    #[error("unknown joint type '{0}' (expected revolute, continuous, prismatic or fixed)")]
    UnknownJointType(String),
    /// A URDF joint type that this crate does not model.
    #[error("joint type '{0}' is not supported (only revolute, continuous, prismatic and fixed)")]
    UnsupportedJointType(String),
    /// A number that must be finite is NaN or infinite.
    #[error("{0} is not a finite number")]
    NotFinite(String),
    /// Two links or two joints share a name.
    #[error("the name is used twice")]
    DuplicateName,
    /// A link is the child of two joints.
    #[error("link is the child of two joints, '{0}' and '{1}'")]
    TwoParents(String, String),
    /// Several links have no parent: the URDF is not one connected tree.
    #[error("several root links ({0}): the robot is not one connected tree")]
    SeveralRoots(String),
    /// A joint axis of zero length.
    #[error("axis has zero length")]
    ZeroAxis,
    /// A value outside what the model allows (message says which).
    #[error("{0}")]
    Invalid(String),
    /// A configuration with the wrong number of values.
    #[error("configuration has {got} values but the robot has {expected} degrees of freedom")]
    WrongDof {
        /// The robot's number of degrees of freedom.
        expected: usize,
        /// The configuration's length.
        got: usize,
    },
    /// No key point with this name or index.
    #[error("no such key point")]
    UnknownKeyPoint,
}

/// An error of this crate: the file (if any), the object inside it (a link, a joint, a JSON
/// field), and the problem. Displays as one line `file: object: problem`.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotError {
    /// The file the problem is in, when there is one.
    pub file: Option<PathBuf>,
    /// The object the problem is about, e.g. `joint 'elbow'` or `robot.link_lengths`.
    pub object: Option<String>,
    /// The problem.
    pub kind: RobotErrorKind,
}

impl RobotError {
    /// An error about `object` (no file yet).
    pub fn new(object: impl Into<String>, kind: RobotErrorKind) -> Self {
        RobotError {
            file: None,
            object: Some(object.into()),
            kind,
        }
    }

    /// An error with neither file nor object.
    pub fn bare(kind: RobotErrorKind) -> Self {
        RobotError {
            file: None,
            object: None,
            kind,
        }
    }

    /// The same error located in `file` (kept if a file is already set).
    pub fn in_file(mut self, file: &Path) -> Self {
        if self.file.is_none() {
            self.file = Some(file.to_path_buf());
        }
        self
    }

    /// Shorthand: an [`RobotErrorKind::Invalid`] error about `object`.
    pub(crate) fn invalid(object: impl Into<String>, message: impl Into<String>) -> Self {
        RobotError::new(object, RobotErrorKind::Invalid(message.into()))
    }
}

impl fmt::Display for RobotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(file) = &self.file {
            write!(f, "{}: ", file.display())?;
        }
        if let Some(object) = &self.object {
            write!(f, "{object}: ")?;
        }
        // One line whatever an underlying parser printed.
        let kind = self.kind.to_string().replace('\n', " ");
        f.write_str(kind.trim())
    }
}

impl std::error::Error for RobotError {}

/// Short alias used throughout the crate.
pub type Result<T> = std::result::Result<T, RobotError>;
