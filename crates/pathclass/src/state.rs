//! The state `L(q)` of a configuration and its contraction `L^c(q)` (paper Section 4,
//! Algorithm `algorithm:contract`).
//!
//! A state pairs vertices of `S_W` (regions) with parts of `S_B` (key points and chains). Each
//! chain's body — the polyline through its key points — is traced through the regions; the
//! result is a walk in `S_W`. Contraction (Algorithm 2) merges consecutive key points lying in
//! the same region (the walk only records crossings) and cancels a portal crossed and
//! immediately crossed back (free reduction). The contracted state is the region of the root key
//! point plus every chain's reduced walk; for a point or disc robot it is just the region.

use std::collections::HashMap;

use finer_jointcover::{Crossing, JointCover, RegionId, WalkStep};
use finer_robot_topology::Robot;

use crate::ClassError;

/// A chain's body as a walk in `S_W`: the region its first key point is in and the portals the
/// polyline crosses (back to the first key point for a closed chain), freely reduced.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ChainWalk {
    /// Region of the chain's first key point.
    pub start: RegionId,
    /// Portals crossed along the body.
    pub crossings: Vec<Crossing>,
}

/// The contracted state `L^c(q)` of a configuration.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct State {
    /// Region of the robot's root key point.
    pub root: RegionId,
    /// One reduced walk per chain of `S_B` (none for a point or disc robot).
    pub chains: Vec<ChainWalk>,
}

/// Interned states: equal states get equal ids within one table.
#[derive(Debug, Clone, Default)]
pub struct StateTable {
    states: Vec<State>,
    // Looked up only, never iterated: ids follow first appearance.
    index: HashMap<State, u32>,
}

impl StateTable {
    /// The id of `state`, adding it if new.
    pub fn intern(&mut self, state: State) -> u32 {
        if let Some(&i) = self.index.get(&state) {
            return i;
        }
        let i = self.states.len() as u32;
        self.states.push(state.clone());
        self.index.insert(state, i);
        i
    }

    /// The state with id `i`.
    pub fn get(&self, i: u32) -> &State {
        &self.states[i as usize]
    }

    /// Number of states.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// Whether the table is empty.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }
}

/// Cancels a crossing immediately followed by its inverse.
pub fn reduce_crossings(word: &mut Vec<Crossing>) {
    let mut out: Vec<Crossing> = Vec::with_capacity(word.len());
    for &c in word.iter() {
        if out.last() == Some(&c.inverse()) {
            out.pop();
        } else {
            out.push(c);
        }
    }
    *word = out;
}

/// Computes states of configurations of one robot in one cover, reusing buffers.
#[derive(Debug, Clone)]
pub struct StateComputer<'a> {
    cover: &'a JointCover,
    robot: &'a Robot,
    positions: Vec<[f64; 3]>,
    steps: Vec<WalkStep>,
    point: Vec<f64>,
    hint: u32,
}

impl<'a> StateComputer<'a> {
    /// A computer for `robot` in `cover`.
    pub fn new(cover: &'a JointCover, robot: &'a Robot) -> Self {
        StateComputer {
            cover,
            robot,
            positions: vec![[0.0; 3]; robot.key_points().len()],
            steps: Vec::new(),
            point: Vec::with_capacity(3),
            hint: 0,
        }
    }

    /// The robot's root key point.
    pub fn root(&self) -> usize {
        self.robot.root()
    }

    /// The key-point positions of the last configuration passed to [`Self::state`].
    pub fn positions(&self) -> &[[f64; 3]] {
        &self.positions
    }

    fn point_of(&mut self, p: [f64; 3]) -> &[f64] {
        self.point.clear();
        self.point.extend_from_slice(&p[..self.cover.dim()]);
        &self.point
    }

    /// The contracted state of configuration `q`.
    ///
    /// # Errors
    /// A configuration of the wrong length or outside the joint limits' domain, a key point
    /// outside the workspace, or any part of the body inside an obstacle.
    pub fn state(&mut self, q: &[f64]) -> Result<State, ClassError> {
        self.robot
            .positions(q, &mut self.positions)
            .map_err(|e| ClassError::Configuration(e.to_string()))?;
        let root_p = self.positions[self.robot.root()];
        let dim = self.cover.dim();
        let cover = self.cover;
        let p = self.point_of(root_p).to_vec();
        let at = cover
            .locate(&p, self.hint)
            .map_err(|e| ClassError::Configuration(e.to_string()))?;
        self.hint = at.cell;
        let root = match (at.region, at.obstacle) {
            (Some(r), _) => r,
            (None, Some(o)) => return Err(ClassError::in_obstacle(cover, o)),
            (None, None) => return Err(ClassError::Configuration("no region".into())),
        };
        let mut chains = Vec::with_capacity(self.robot.chains().len());
        for chain in self.robot.chains() {
            let ids = &chain.key_points;
            if ids.is_empty() {
                continue;
            }
            self.steps.clear();
            let mut hint = self.hint;
            let n = ids.len();
            let segments = if chain.closed { n } else { n.saturating_sub(1) };
            if segments == 0 {
                let first: Vec<f64> = self.positions[ids[0]][..dim].to_vec();
                let at = cover
                    .locate(&first, hint)
                    .map_err(|e| ClassError::Configuration(e.to_string()))?;
                match (at.region, at.obstacle) {
                    (Some(r), _) => self.steps.push(WalkStep::Region(r)),
                    (None, Some(o)) => return Err(ClassError::in_obstacle(cover, o)),
                    (None, None) => {}
                }
            }
            for s in 0..segments {
                let a: Vec<f64> = self.positions[ids[s]][..dim].to_vec();
                let b: Vec<f64> = self.positions[ids[(s + 1) % n]][..dim].to_vec();
                let end = cover
                    .trace_into(&a, &b, hint, &mut self.steps)
                    .map_err(|e| ClassError::Configuration(e.to_string()))?;
                hint = end.cell;
            }
            let mut start = None;
            let mut crossings = Vec::new();
            for step in &self.steps {
                match *step {
                    WalkStep::Region(r) => {
                        if start.is_none() {
                            start = Some(r);
                        }
                    }
                    WalkStep::Portal(c) => crossings.push(c),
                    WalkStep::Obstacle(o) => return Err(ClassError::in_obstacle(cover, o)),
                }
            }
            // A closed chain's walk is a loop based at its first key point: reduced as a word,
            // not cyclically, so its base region stays where the body is.
            reduce_crossings(&mut crossings);
            chains.push(ChainWalk {
                start: start.unwrap_or(root),
                crossings,
            });
        }
        Ok(State { root, chains })
    }
}
