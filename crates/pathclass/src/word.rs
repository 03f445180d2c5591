//! Path words and class keys (paper Section 4: the path class definition).
//!
//! A path is followed continuously. Its word is the sequence of contracted states it passes
//! through, consecutive repeats removed, each change labelled by the portal the root key point
//! crossed (if it crossed one), then freely reduced: a change immediately undone — state `a`,
//! then `b`, then `a` again, back through the same portal — cancels. Two paths with the same end
//! points are in the same class exactly when their words are equal.
//!
//! For a point or disc robot the configuration is the position, so each segment is traced
//! exactly through the cells and every portal crossing is an elementary change. For a chain
//! robot the key points move along curves, so each segment is subdivided adaptively until
//! consecutive samples differ in at most one part of the state (the root's region or one chain's
//! walk) and no key point moves more than the cover's resolution between them.

use finer_jointcover::{Crossing, JointCover, RegionId, WalkStep};

use crate::ClassError;
use crate::state::{State, StateComputer};

/// The word of a path: the states it passes through and the root crossing of each change.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct PathWord {
    /// States in order, consecutive ones distinct, freely reduced.
    pub states: Vec<State>,
    /// `vias[i]` is the portal the root key point crossed from `states[i]` to `states[i + 1]`.
    pub vias: Vec<Option<Crossing>>,
}

impl PathWord {
    /// The word of a path that never leaves state `s`.
    pub fn single(s: State) -> Self {
        PathWord {
            states: vec![s],
            vias: Vec::new(),
        }
    }

    /// Appends a change to state `s` (crossing `via`), cancelling it against the previous change
    /// if it undoes it. Appending the current state is a no-op.
    pub fn push(&mut self, s: State, via: Option<Crossing>) {
        if self.states.last() == Some(&s) && via.is_none() {
            return;
        }
        let n = self.states.len();
        if n >= 2 && self.states[n - 2] == s && self.vias[n - 2].map(Crossing::inverse) == via {
            self.states.pop();
            self.vias.pop();
            return;
        }
        self.states.push(s);
        self.vias.push(via);
    }

    /// Appends another word that starts where this one ends.
    pub fn extend(&mut self, other: PathWord) {
        for (s, v) in other.states.into_iter().skip(1).zip(other.vias) {
            self.push(s, v);
        }
    }

    /// The portals the root key point crosses, in order (the root's walk in `S_W`).
    pub fn root_crossings(&self) -> Vec<Crossing> {
        self.vias.iter().flatten().copied().collect()
    }

    /// A stable 64-bit hash of the word (FNV-1a over its regions, portals and walks).
    pub fn key(&self) -> u64 {
        let mut h = Fnv::default();
        for (i, s) in self.states.iter().enumerate() {
            h.u32(s.root.0);
            h.u32(s.chains.len() as u32);
            for c in &s.chains {
                h.u32(c.start.0);
                h.u32(c.crossings.len() as u32);
                for x in &c.crossings {
                    h.crossing(x);
                }
            }
            if let Some(v) = self.vias.get(i) {
                match v {
                    Some(x) => h.crossing(x),
                    None => h.u32(u32::MAX),
                }
            }
        }
        h.0
    }

    /// The class key as a short printable string: `c` and 16 hex digits.
    pub fn key_string(&self) -> String {
        format!("c{:016x}", self.key())
    }

    /// The word as text: region labels and portal crossings for a point robot; one entry per
    /// state (root region, then each chain's walk) and per crossing for a chain robot.
    pub fn render(&self, cover: &JointCover) -> Vec<String> {
        let label = |r: RegionId| cover.regions[r.0 as usize].label.to_string();
        let crossing =
            |c: &Crossing| format!("p{}{}", c.portal.0, if c.forward { "+" } else { "-" });
        let mut out = Vec::new();
        for (i, s) in self.states.iter().enumerate() {
            if s.chains.is_empty() {
                out.push(label(s.root));
            } else {
                let mut text = format!("root {}", label(s.root));
                for (k, c) in s.chains.iter().enumerate() {
                    text.push_str(&format!(" | chain {k}: {}", label(c.start)));
                    for x in &c.crossings {
                        text.push(' ');
                        text.push_str(&crossing(x));
                    }
                }
                out.push(text);
            }
            if let Some(Some(v)) = self.vias.get(i) {
                out.push(crossing(v));
            } else if i + 1 < self.states.len() {
                out.push("~".to_string());
            }
        }
        out
    }
}

/// FNV-1a, 64-bit: a tiny stable hash (the same on every platform and run).
#[derive(Debug, Clone, Copy)]
struct Fnv(u64);

impl Default for Fnv {
    fn default() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv {
    fn u32(&mut self, x: u32) {
        for b in x.to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }

    fn crossing(&mut self, c: &Crossing) {
        self.u32(c.portal.0);
        self.u32(u32::from(c.forward));
    }
}

/// A stable 64-bit hash of any sequence of `u32`s (used for homotopy keys).
pub(crate) fn hash_u32s(xs: impl IntoIterator<Item = u32>) -> u64 {
    let mut h = Fnv::default();
    for x in xs {
        h.u32(x);
    }
    h.0
}

/// The word of a point path (or a disc's centre) through `waypoints`, traced exactly.
///
/// # Errors
/// A waypoint outside the workspace or of the wrong dimension, or a segment entering an
/// obstacle (the error names the segment and obstacle).
pub fn point_path_word(
    cover: &JointCover,
    waypoints: &[Vec<f64>],
    steps: &mut Vec<WalkStep>,
) -> Result<PathWord, ClassError> {
    let Some(first) = waypoints.first() else {
        return Err(ClassError::EmptyPath);
    };
    steps.clear();
    let mut hint = 0;
    if waypoints.len() == 1 {
        let at = cover.locate(first, 0).map_err(|e| ClassError::Waypoint {
            index: 0,
            problem: e.to_string(),
        })?;
        let r = at.region.ok_or_else(|| match at.obstacle {
            Some(o) => ClassError::in_obstacle(cover, o).at_waypoint(0),
            None => ClassError::Configuration("no region".into()),
        })?;
        return Ok(PathWord::single(State {
            root: r,
            chains: Vec::new(),
        }));
    }
    let mut word: Option<PathWord> = None;
    for (i, seg) in waypoints.windows(2).enumerate() {
        let start = steps.len();
        let end = cover
            .trace_into(&seg[0], &seg[1], hint, steps)
            .map_err(|e| ClassError::Waypoint {
                // The trace fails only for a bad end point: name the one that is bad.
                index: if cover.locate(&seg[0], hint).is_ok() {
                    i + 1
                } else {
                    i
                },
                problem: e.to_string(),
            })?;
        hint = end.cell;
        let mut pending: Option<Crossing> = None;
        for step in &steps[start..] {
            match *step {
                WalkStep::Obstacle(o) => {
                    return Err(ClassError::in_obstacle(cover, o).at_segment(i));
                }
                WalkStep::Portal(c) => pending = Some(c),
                WalkStep::Region(r) => {
                    let s = State {
                        root: r,
                        chains: Vec::new(),
                    };
                    match word.as_mut() {
                        None => word = Some(PathWord::single(s)),
                        Some(w) => w.push(s, pending.take()),
                    }
                }
            }
        }
    }
    word.ok_or(ClassError::EmptyPath)
}

/// Most bisection depth per configuration segment.
const MAX_DEPTH: u32 = 40;

/// The word of a chain robot's path through configurations `waypoints`, by adaptive
/// subdivision: each segment is bisected until consecutive samples differ in at most one part of
/// the state and no key point moves farther than `step` between them.
///
/// # Errors
/// A configuration in collision or outside the workspace, or a segment that stays unresolved
/// after deep subdivision.
pub fn chain_path_word(
    computer: &mut StateComputer<'_>,
    cover: &JointCover,
    waypoints: &[Vec<f64>],
    step: f64,
) -> Result<PathWord, ClassError> {
    let Some(first) = waypoints.first() else {
        return Err(ClassError::EmptyPath);
    };
    let s0 = computer.state(first).map_err(|e| e.at_waypoint(0))?;
    let p0 = computer.positions().to_vec();
    let mut word = PathWord::single(s0.clone());
    let mut prev = (first.clone(), s0, p0);
    for (i, q) in waypoints.iter().enumerate().skip(1) {
        let s = computer.state(q).map_err(|e| e.at_waypoint(i))?;
        let p = computer.positions().to_vec();
        let next = (q.clone(), s, p);
        follow(computer, cover, &prev, &next, step, 0, &mut word)
            .map_err(|e| e.at_segment(i - 1))?;
        prev = next;
    }
    Ok(word)
}

type Sample = (Vec<f64>, State, Vec<[f64; 3]>);

fn follow(
    computer: &mut StateComputer<'_>,
    cover: &JointCover,
    a: &Sample,
    b: &Sample,
    step: f64,
    depth: u32,
    word: &mut PathWord,
) -> Result<(), ClassError> {
    let moved =
        a.2.iter()
            .zip(&b.2)
            .map(|(x, y)| {
                ((x[0] - y[0]).powi(2) + (x[1] - y[1]).powi(2) + (x[2] - y[2]).powi(2)).sqrt()
            })
            .fold(0.0, f64::max);
    let parts_changed = usize::from(a.1.root != b.1.root)
        + a.1
            .chains
            .iter()
            .zip(&b.1.chains)
            .filter(|(x, y)| x != y)
            .count();
    if moved <= step && parts_changed <= 1 {
        if a.1 != b.1 {
            let via = if a.1.root != b.1.root {
                root_crossing(cover, &a.2, &b.2, computer)
            } else {
                None
            };
            word.push(b.1.clone(), via);
        }
        return Ok(());
    }
    if depth >= MAX_DEPTH {
        return Err(ClassError::Unresolved);
    }
    let qm: Vec<f64> = a.0.iter().zip(&b.0).map(|(x, y)| 0.5 * (x + y)).collect();
    let sm = computer.state(&qm)?;
    let pm = computer.positions().to_vec();
    let m = (qm, sm, pm);
    follow(computer, cover, a, &m, step, depth + 1, word)?;
    follow(computer, cover, &m, b, step, depth + 1, word)
}

/// The portal the root key point crosses between two nearby samples (along the straight
/// segment between its positions).
fn root_crossing(
    cover: &JointCover,
    a: &[[f64; 3]],
    b: &[[f64; 3]],
    computer: &StateComputer<'_>,
) -> Option<Crossing> {
    let root = computer.root();
    let dim = cover.dim();
    let steps = cover.trace(&a[root][..dim], &b[root][..dim], 0).ok()?;
    steps.iter().find_map(|s| match s {
        WalkStep::Portal(c) => Some(*c),
        _ => None,
    })
}
