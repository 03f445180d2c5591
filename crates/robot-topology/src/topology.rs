//! The robot's topology `S_B`: key points, bonds (the paper's `A_p`), and the decomposition of the
//! key-point graph into maximal chains.
//!
//! The paper (section 3, "topology of the robot") describes the robot by a few key points whose
//! pairwise distances along the body are fixed, and reasons about the body as chains of such
//! points; a humanoid is several chains sharing end points. Here `S_B` is the graph with key points
//! as vertices and bonds as edges. A *branch point* is a key point whose degree is not 2 (a leaf,
//! degree 1, or a junction, degree ≥ 3), and the root. A chain is a maximal path whose interior
//! points all have degree 2 and are not the root; it is *closed* when it returns to its start
//! (a cycle, as made by a grasp). Every bond lies in exactly one chain.

use std::collections::VecDeque;

/// What a key point marks on the body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum KeyPointKind {
    /// The robot's base (the root of the kinematic tree).
    Root,
    /// A joint origin (for URDF: where a child link attaches; zero-offset joints share one).
    Joint,
    /// The far end of a link that has no child (an end effector, a foot, a chain's tip).
    LinkEnd,
    /// An extra point on a long bond so that no bond is longer than the key-point spacing.
    Extra,
}

/// A named point of the body.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyPoint {
    /// Unique name: the joint name, the root link name, `LINK:end`, or `A~B#k` for extra points.
    pub name: String,
    /// What it marks.
    pub kind: KeyPointKind,
    /// Body radius at this point: the radius of a ball around it that lies inside the robot's
    /// collision geometry (0 when unknown). The path-existence test uses it.
    pub radius: f64,
    /// Other joints that coincide with this point at every configuration (zero-offset joints).
    pub aliases: Vec<String>,
}

/// What keeps a bond's two key points together.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum BondKind {
    /// Both points are fixed in one rigid body: their distance is constant (in `A_p`).
    Rigid,
    /// A prismatic joint between them: the body is connected but the distance varies.
    Sliding,
    /// Two end effectors joined by a grasp: the distance is held by the grasp (in `A_p`).
    Grasp,
}

/// An edge of `S_B` between two key points.
#[derive(Debug, Clone, PartialEq)]
pub struct Bond {
    /// First key point (index).
    pub a: usize,
    /// Second key point (index).
    pub b: usize,
    /// What holds it.
    pub kind: BondKind,
    /// Distance between the points at the reference configuration (constant unless `Sliding`).
    pub length: f64,
    /// Body radius along the bond: a capsule of this radius around the segment lies inside the
    /// robot's collision geometry (0 when unknown).
    pub radius: f64,
}

impl Bond {
    /// Whether the bond keeps a fixed distance (the paper's `A_p`).
    pub fn is_fixed_distance(&self) -> bool {
        self.kind != BondKind::Sliding
    }
}

/// A maximal chain of `S_B`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Chain {
    /// Key points in order along the chain. A closed chain does not repeat its first point.
    pub key_points: Vec<usize>,
    /// Bonds in order: `bonds[i]` joins `key_points[i]` and `key_points[i + 1]` (for a closed
    /// chain the last joins the last point back to the first).
    pub bonds: Vec<usize>,
    /// Whether the chain is a cycle.
    pub closed: bool,
    /// Whether the chain contains a grasp bond: the planner moves it as one rigid body.
    pub rigid: bool,
}

/// `S_B`: the key-point graph and its chains.
#[derive(Debug, Clone, PartialEq)]
pub struct Topology {
    /// All key points.
    pub key_points: Vec<KeyPoint>,
    /// All bonds.
    pub bonds: Vec<Bond>,
    /// The decomposition into maximal chains (covers every bond exactly once).
    pub chains: Vec<Chain>,
    /// The root key point (the base).
    pub root: usize,
}

impl Topology {
    /// Builds the topology from key points and bonds, decomposing into chains.
    pub fn new(key_points: Vec<KeyPoint>, bonds: Vec<Bond>, root: usize) -> Topology {
        let chains = decompose_chains(key_points.len(), &bonds, root);
        Topology {
            key_points,
            bonds,
            chains,
            root,
        }
    }

    /// Number of bonds at each key point.
    pub fn degrees(&self) -> Vec<usize> {
        degrees(self.key_points.len(), &self.bonds)
    }

    /// Key points of degree ≥ 3 (where chains meet).
    pub fn junctions(&self) -> Vec<usize> {
        let deg = self.degrees();
        (0..deg.len()).filter(|&i| deg[i] >= 3).collect()
    }

    /// Key points of degree 1 (chain tips: end effectors, feet, and a base with one link).
    pub fn leaves(&self) -> Vec<usize> {
        let deg = self.degrees();
        (0..deg.len()).filter(|&i| deg[i] == 1).collect()
    }

    /// Index of the key point with this name (or one of its aliases).
    pub fn find(&self, name: &str) -> Option<usize> {
        self.key_points
            .iter()
            .position(|k| k.name == name || k.aliases.iter().any(|a| a == name))
    }
}

fn degrees(n: usize, bonds: &[Bond]) -> Vec<usize> {
    let mut deg = vec![0usize; n];
    for b in bonds {
        deg[b.a] += 1;
        deg[b.b] += 1;
    }
    deg
}

/// Decomposes the key-point graph into maximal chains between branch points (leaves, junctions
/// and the root); cycles free of branch points become closed chains. Deterministic: branch points
/// are visited in breadth-first order from the root, bonds in index order, so chains run away
/// from the root.
pub fn decompose_chains(n_points: usize, bonds: &[Bond], root: usize) -> Vec<Chain> {
    let deg = degrees(n_points, bonds);
    // Incident bonds of each point, in bond order.
    let mut incident: Vec<Vec<usize>> = vec![Vec::new(); n_points];
    for (i, b) in bonds.iter().enumerate() {
        incident[b.a].push(i);
        if b.b != b.a {
            incident[b.b].push(i);
        }
    }
    let is_branch = |v: usize| v == root || deg[v] != 2;
    // Breadth-first order from the root; unreachable points follow in index order.
    let mut order = Vec::with_capacity(n_points);
    let mut seen = vec![false; n_points];
    let mut queue = VecDeque::new();
    if root < n_points {
        seen[root] = true;
        queue.push_back(root);
    }
    loop {
        while let Some(v) = queue.pop_front() {
            order.push(v);
            for &e in &incident[v] {
                let w = other(&bonds[e], v);
                if !seen[w] {
                    seen[w] = true;
                    queue.push_back(w);
                }
            }
        }
        match (0..n_points).find(|&v| !seen[v]) {
            Some(v) => {
                seen[v] = true;
                queue.push_back(v);
            }
            None => break,
        }
    }

    let mut used = vec![false; bonds.len()];
    let mut chains = Vec::new();
    let walk = |start: usize, first: usize, used: &mut Vec<bool>| -> Chain {
        let mut points = vec![start];
        let mut chain_bonds = Vec::new();
        let mut e = first;
        let mut v = start;
        loop {
            used[e] = true;
            chain_bonds.push(e);
            let w = other(&bonds[e], v);
            v = w;
            if v == start {
                break;
            }
            points.push(v);
            if is_branch(v) {
                break;
            }
            match incident[v].iter().copied().find(|&f| !used[f]) {
                Some(f) => e = f,
                None => break,
            }
        }
        let closed = v == start;
        let rigid = chain_bonds
            .iter()
            .any(|&e| bonds[e].kind == BondKind::Grasp);
        Chain {
            key_points: points,
            bonds: chain_bonds,
            closed,
            rigid,
        }
    };
    for &v in &order {
        if !is_branch(v) {
            continue;
        }
        for &e in &incident[v] {
            if !used[e] {
                chains.push(walk(v, e, &mut used));
            }
        }
    }
    // Cycles made only of degree-2 points (not touching any branch point).
    for &v in &order {
        for &e in &incident[v] {
            if !used[e] {
                chains.push(walk(v, e, &mut used));
            }
        }
    }
    chains
}

fn other(b: &Bond, v: usize) -> usize {
    if b.a == v { b.b } else { b.a }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bond(a: usize, b: usize) -> Bond {
        Bond {
            a,
            b,
            kind: BondKind::Rigid,
            length: 1.0,
            radius: 0.0,
        }
    }

    #[test]
    fn star_gives_three_chains_from_the_junction() {
        // 0 - 1 - 2 (junction) with arms 2-3-4, 2-5, and root 0.
        let bonds = vec![bond(0, 1), bond(1, 2), bond(2, 3), bond(3, 4), bond(2, 5)];
        let chains = decompose_chains(6, &bonds, 0);
        let pts: Vec<Vec<usize>> = chains.iter().map(|c| c.key_points.clone()).collect();
        assert_eq!(pts, vec![vec![0, 1, 2], vec![2, 3, 4], vec![2, 5]]);
        assert!(chains.iter().all(|c| !c.closed));
    }

    #[test]
    fn cycle_through_junction_is_closed() {
        // Root 0 - 1 (junction); loop 1-2-3-1.
        let bonds = vec![bond(0, 1), bond(1, 2), bond(2, 3), bond(3, 1)];
        let chains = decompose_chains(4, &bonds, 0);
        assert_eq!(chains.len(), 2);
        assert_eq!(chains[1].key_points, vec![1, 2, 3]);
        assert!(chains[1].closed);
        assert_eq!(chains[1].bonds.len(), 3);
    }

    #[test]
    fn pure_cycle_with_root_on_it() {
        let bonds = vec![bond(0, 1), bond(1, 2), bond(2, 0)];
        let chains = decompose_chains(3, &bonds, 0);
        assert_eq!(chains.len(), 1);
        assert!(chains[0].closed);
        assert_eq!(chains[0].key_points, vec![0, 1, 2]);
    }
}
