//! Path classes finer than homotopy (the paper's Section 4): the state `L(q)` of a
//! configuration, path words, class keys, the homotopy quotient, class enumeration and
//! path-existence certificates.
//!
//! The design question a reader asks first — *why words of states rather than a homotopy
//! invariant?* — is the paper's point: in 3D, going left of a box, right of it, or over it are
//! homotopic, yet they pass through different free regions of the joint cover. A path's word
//! records those regions (and, for a chain robot, how each chain's body lies across them), so
//! its class is finer than homotopy (Theorem `theorem:config_finer`). The homotopy class is
//! recovered as a quotient ([`homotopy`]), so both can be reported and compared.
//!
//! * [`state`]: the contracted state `L^c(q)` (Algorithm `algorithm:contract`).
//! * [`word`]: following a path into its word; class keys.
//! * [`homotopy`]: the word mapped through `S_W` and its 2-cells to `π1` and `H1` keys.
//! * [`Classifier`]: all of it for one cover and robot, over many paths in parallel.
#![deny(missing_docs)]

pub mod draw;
pub mod enumerate;
pub mod exists;
pub mod homotopy;
pub mod paths;
pub mod report;
pub mod state;
pub mod word;

use finer_jointcover::JointCover;
use finer_jointcover::scene::ObstacleId;
use finer_robot_topology::{Robot, RobotModel};
use rayon::prelude::*;

pub use enumerate::{ClassPath, EnumerateOptions, enumerate_classes};
pub use exists::{CutPortal, Existence, path_may_exist};
pub use homotopy::{HomotopyKey, HomotopyQuotient};
pub use report::{ClassEntry, ClassesReport, PathEntry};
pub use state::{ChainWalk, State, StateComputer};
pub use word::PathWord;

/// Why a path could not be classified.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ClassError {
    /// The path has no waypoints.
    #[error("the path has no waypoints")]
    EmptyPath,
    /// A waypoint is outside the workspace or malformed.
    #[error("waypoint {index}: {problem}")]
    Waypoint {
        /// The waypoint's index.
        index: usize,
        /// What is wrong.
        problem: String,
    },
    /// Part of the robot is inside an obstacle.
    #[error("the robot is inside obstacle \"{0}\"")]
    InObstacle(String),
    /// A configuration the robot model rejects.
    #[error("{0}")]
    Configuration(String),
    /// Adaptive subdivision did not converge.
    #[error("the state changes too fast to follow (is the path continuous?)")]
    Unresolved,
    /// An error at a waypoint.
    #[error("waypoint {index}: {inner}")]
    AtWaypoint {
        /// The waypoint's index.
        index: usize,
        /// The error there.
        inner: Box<ClassError>,
    },
    /// An error along a segment.
    #[error("segment {index} (waypoints {index} to {next}): {inner}", next = .index + 1)]
    AtSegment {
        /// The segment's index (from waypoint `index` to `index + 1`).
        index: usize,
        /// The error there.
        inner: Box<ClassError>,
    },
}

impl ClassError {
    /// `InObstacle` naming obstacle `o` of `cover`.
    pub fn in_obstacle(cover: &JointCover, o: ObstacleId) -> Self {
        let name = cover
            .obstacles
            .get((o.0 as usize).wrapping_sub(1))
            .map(|x| x.name.clone())
            .unwrap_or_else(|| o.to_string());
        ClassError::InObstacle(name)
    }

    /// This error, located at waypoint `index`.
    pub fn at_waypoint(self, index: usize) -> Self {
        match self {
            e @ (ClassError::Waypoint { .. }
            | ClassError::AtWaypoint { .. }
            | ClassError::AtSegment { .. }) => e,
            e => ClassError::AtWaypoint {
                index,
                inner: Box::new(e),
            },
        }
    }

    /// This error, located on segment `index`.
    pub fn at_segment(self, index: usize) -> Self {
        match self {
            e @ (ClassError::Waypoint { .. }
            | ClassError::AtWaypoint { .. }
            | ClassError::AtSegment { .. }) => e,
            e => ClassError::AtSegment {
                index,
                inner: Box::new(e),
            },
        }
    }
}

/// The class of one path.
#[derive(Debug, Clone, PartialEq)]
pub struct PathClass {
    /// Its word.
    pub word: PathWord,
    /// The word's class key, `c` and 16 hex digits.
    pub class: String,
    /// Its homotopy class.
    pub homotopy: HomotopyKey,
    /// The homotopy key as a short string: `h` and 16 hex digits of the `π1` word when the
    /// presentation is free, else `z` and 16 hex digits of the `H1` class.
    pub homotopy_string: String,
}

/// Classifies paths of one robot in one joint cover.
#[derive(Debug, Clone)]
pub struct Classifier<'a> {
    cover: &'a JointCover,
    robot: &'a Robot,
    quotient: HomotopyQuotient,
}

impl<'a> Classifier<'a> {
    /// A classifier for `robot` in `cover` (builds the homotopy quotient once).
    pub fn new(cover: &'a JointCover, robot: &'a Robot) -> Self {
        Classifier {
            cover,
            robot,
            quotient: HomotopyQuotient::new(&cover.complex),
        }
    }

    /// The cover.
    pub fn cover(&self) -> &JointCover {
        self.cover
    }

    /// The homotopy quotient.
    pub fn quotient(&self) -> &HomotopyQuotient {
        &self.quotient
    }

    /// Whether the robot's configuration is just a position (point or disc).
    pub fn is_point_like(&self) -> bool {
        matches!(
            self.robot.model(),
            RobotModel::Point | RobotModel::Disc { .. }
        )
    }

    /// The word of a path through configurations `waypoints`.
    ///
    /// # Errors
    /// See [`ClassError`]: bad waypoints or collisions, located by waypoint or segment.
    pub fn word(&self, waypoints: &[Vec<f64>]) -> Result<PathWord, ClassError> {
        if self.is_point_like() {
            let mut steps = Vec::new();
            word::point_path_word(self.cover, waypoints, &mut steps)
        } else {
            let mut computer = StateComputer::new(self.cover, self.robot);
            word::chain_path_word(&mut computer, self.cover, waypoints, self.cover.resolution)
        }
    }

    /// The homotopy key of a word (its root key point's walk through `S_W`).
    pub fn homotopy(&self, word: &PathWord) -> (HomotopyKey, String) {
        let key = self.quotient.key(&word.root_crossings());
        let text = match &key.pi1 {
            Some(w) => format!(
                "h{:016x}",
                word::hash_u32s(w.iter().flat_map(|&(g, s)| [g, u32::from(s)]))
            ),
            None => format!(
                "z{:016x}",
                word::hash_u32s(key.h1.iter().flat_map(|x| {
                    let (sign, digits) = x.to_u32_digits();
                    let mut v = vec![sign as u32, digits.len() as u32];
                    v.extend(digits);
                    v
                }))
            ),
        };
        (key, text)
    }

    /// The class of a path.
    ///
    /// # Errors
    /// As [`Classifier::word`].
    pub fn classify(&self, waypoints: &[Vec<f64>]) -> Result<PathClass, ClassError> {
        let word = self.word(waypoints)?;
        let (homotopy, homotopy_string) = self.homotopy(&word);
        Ok(PathClass {
            class: word.key_string(),
            word,
            homotopy,
            homotopy_string,
        })
    }

    /// Classifies many paths in parallel (results in input order).
    pub fn classify_all(&self, paths: &[Vec<Vec<f64>>]) -> Vec<Result<PathClass, ClassError>>
    where
        Self: Sync,
    {
        paths.par_iter().map(|p| self.classify(p)).collect()
    }
}
