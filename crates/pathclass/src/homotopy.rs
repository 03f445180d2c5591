//! The homotopy quotient: path classes mapped through the region complex `S_W` and its 2-cells
//! to homotopy classes (paper Theorem `theorem:diff_path_rep` in the other direction: different
//! homotopy classes always have different words; this module tells which words share one).
//!
//! A walk in `S_W` is a sequence of portal crossings. Fix a spanning tree of the regions
//! connected by portals: every portal outside the tree is a generator of the fundamental group
//! of the graph, and a walk's homotopy class (relative to its end points) is the freely reduced
//! word of the non-tree portals it crosses. The 2-cells of `S_W` (loops of portals around free
//! interior edges in 3D) are relations. Tietze moves eliminate every generator that occurs
//! exactly once in some relation; if no relation remains, the group is free and the reduced word
//! is an exact, canonical key of the homotopy class (always the case in 2D, which has no
//! 2-cells). Either way the abelianization `H1` is computed exactly: the relations' exponent
//! sums form an integer matrix whose Smith normal form gives a canonical representative of each
//! class of `Z^n / relations`.

use std::collections::VecDeque;

use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, Zero};

use finer_jointcover::{Crossing, RegionComplex};

/// A letter of a free-group word: generator index and sign.
pub type GroupLetter = (u32, bool);

/// The homotopy class of a walk.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct HomotopyKey {
    /// The reduced word in the fundamental group's free generators, when the presentation
    /// simplified to a free group (always in 2D); `None` when relations remain.
    pub pi1: Option<Vec<GroupLetter>>,
    /// The class in `H1 = Z^n / relations`, canonical (Smith normal form coordinates: the
    /// torsion parts reduced modulo their invariant factors, then the free parts).
    pub h1: Vec<BigInt>,
}

/// The homotopy quotient of a region complex.
#[derive(Debug, Clone)]
pub struct HomotopyQuotient {
    /// For each portal, its generator in the graph's free group, or `None` for tree portals.
    generator_of: Vec<Option<u32>>,
    /// Tietze eliminations in order: generator, and the word it equals.
    substitutions: Vec<(u32, Vec<GroupLetter>)>,
    /// Generators left after elimination, in order; their position is their `H1` column.
    remaining: Vec<u32>,
    /// Relations left after elimination.
    relations: Vec<Vec<GroupLetter>>,
    /// Unimodular column transform of the Smith normal form (rows = remaining generators).
    transform: Vec<Vec<BigInt>>,
    /// Invariant factors (diagonal of the Smith normal form), length = rank.
    factors: Vec<BigInt>,
}

fn reduce(word: &mut Vec<GroupLetter>) {
    let mut out: Vec<GroupLetter> = Vec::with_capacity(word.len());
    for &x in word.iter() {
        if out.last() == Some(&(x.0, !x.1)) {
            out.pop();
        } else {
            out.push(x);
        }
    }
    *word = out;
}

fn reduce_cyclic(word: &mut Vec<GroupLetter>) {
    reduce(word);
    while word.len() >= 2 && word[0] == (word[word.len() - 1].0, !word[word.len() - 1].1) {
        word.pop();
        word.remove(0);
    }
}

fn inverse(word: &[GroupLetter]) -> Vec<GroupLetter> {
    word.iter().rev().map(|&(g, s)| (g, !s)).collect()
}

/// Replaces every occurrence of generator `x` in `word` by `value` (or its inverse).
fn substitute(word: &[GroupLetter], x: u32, value: &[GroupLetter]) -> Vec<GroupLetter> {
    let inv = inverse(value);
    let mut out = Vec::with_capacity(word.len());
    for &(g, s) in word {
        if g == x {
            out.extend_from_slice(if s { value } else { &inv });
        } else {
            out.push((g, s));
        }
    }
    reduce(&mut out);
    out
}

/// Relations longer than this are not used for elimination (substitution can grow words).
const MAX_RELATION: usize = 4096;

impl HomotopyQuotient {
    /// The quotient of `complex`: spanning tree, generators, eliminations and `H1`.
    pub fn new(complex: &RegionComplex) -> Self {
        let n_regions = complex.region_count;
        // Breadth-first spanning forest over portals, in portal order.
        let mut adjacency: Vec<Vec<(u32, u32)>> = vec![Vec::new(); n_regions];
        for (p, e) in complex.edges.iter().enumerate() {
            adjacency[e[0].0 as usize].push((p as u32, e[1].0));
            adjacency[e[1].0 as usize].push((p as u32, e[0].0));
        }
        let mut in_tree = vec![false; complex.edges.len()];
        let mut seen = vec![false; n_regions];
        let mut queue = VecDeque::new();
        for root in 0..n_regions {
            if seen[root] {
                continue;
            }
            seen[root] = true;
            queue.push_back(root);
            while let Some(r) = queue.pop_front() {
                for &(p, other) in &adjacency[r] {
                    if !seen[other as usize] {
                        seen[other as usize] = true;
                        in_tree[p as usize] = true;
                        queue.push_back(other as usize);
                    }
                }
            }
        }
        let mut generator_of = vec![None; complex.edges.len()];
        let mut count = 0u32;
        for (p, &t) in in_tree.iter().enumerate() {
            if !t {
                generator_of[p] = Some(count);
                count += 1;
            }
        }
        let to_word = |cycle: &[Crossing]| -> Vec<GroupLetter> {
            let mut w: Vec<GroupLetter> = cycle
                .iter()
                .filter_map(|c| generator_of[c.portal.0 as usize].map(|g| (g, c.forward)))
                .collect();
            reduce_cyclic(&mut w);
            w
        };
        let mut relations: Vec<Vec<GroupLetter>> = complex
            .cells
            .iter()
            .map(|c| to_word(c))
            .filter(|w| !w.is_empty())
            .collect();
        relations.sort();
        relations.dedup();
        // Tietze eliminations.
        let mut substitutions = Vec::new();
        let mut alive = vec![true; count as usize];
        loop {
            let mut found = None;
            'search: for (ri, r) in relations.iter().enumerate() {
                if r.len() > MAX_RELATION {
                    continue;
                }
                for (i, &(g, _)) in r.iter().enumerate() {
                    if r.iter().filter(|&&(h, _)| h == g).count() == 1 {
                        found = Some((ri, i));
                        break 'search;
                    }
                }
            }
            let Some((ri, i)) = found else {
                break;
            };
            let r = relations.swap_remove(ri);
            let (x, sign) = r[i];
            // r = u x^s v = 1  =>  x^s = u^-1 v^-1 ... cyclically: rotate so x comes first.
            let mut rotated: Vec<GroupLetter> = r[i + 1..].to_vec();
            rotated.extend_from_slice(&r[..i]);
            // x^s w = 1  =>  x^s = w^-1  =>  x = w^-1 (s) or w (if s is inverse).
            let value = if sign { inverse(&rotated) } else { rotated };
            for rel in relations.iter_mut() {
                *rel = substitute(rel, x, &value);
                reduce_cyclic(rel);
            }
            relations.retain(|r| !r.is_empty());
            relations.sort();
            relations.dedup();
            alive[x as usize] = false;
            substitutions.push((x, value));
        }
        let remaining: Vec<u32> = (0..count).filter(|&g| alive[g as usize]).collect();
        // H1: the exponent-sum matrix of the remaining relations.
        let column = |g: u32| remaining.binary_search(&g).ok();
        let n = remaining.len();
        let matrix: Vec<Vec<BigInt>> = relations
            .iter()
            .map(|r| {
                let mut row = vec![BigInt::zero(); n];
                for &(g, s) in r {
                    if let Some(c) = column(g) {
                        if s {
                            row[c] += 1;
                        } else {
                            row[c] -= 1;
                        }
                    }
                }
                row
            })
            .collect();
        let (factors, transform) = smith_normal_form(matrix, n);
        HomotopyQuotient {
            generator_of,
            substitutions,
            remaining,
            relations,
            transform,
            factors,
        }
    }

    /// Number of generators of the graph's free group (portals outside the spanning tree).
    pub fn generator_count(&self) -> usize {
        self.generator_of.iter().filter(|g| g.is_some()).count()
    }

    /// Whether the presentation simplified to a free group (so [`HomotopyKey::pi1`] is exact).
    pub fn is_free(&self) -> bool {
        self.relations.is_empty()
    }

    /// The invariant factors of `H1`'s torsion and its rank: `H1 ≅ Z^rank ⊕ ⊕ Z/d`.
    pub fn h1_structure(&self) -> (usize, Vec<BigInt>) {
        let torsion: Vec<BigInt> = self
            .factors
            .iter()
            .filter(|d| !d.is_one())
            .cloned()
            .collect();
        (self.remaining.len() - self.factors.len(), torsion)
    }

    /// The homotopy class of a walk given by its portal crossings.
    pub fn key(&self, crossings: &[Crossing]) -> HomotopyKey {
        let mut word: Vec<GroupLetter> = crossings
            .iter()
            .filter_map(|c| self.generator_of[c.portal.0 as usize].map(|g| (g, c.forward)))
            .collect();
        reduce(&mut word);
        for (x, value) in &self.substitutions {
            if word.iter().any(|&(g, _)| g == *x) {
                word = substitute(&word, *x, value);
            }
        }
        // Exponent sums in the remaining generators, then Smith coordinates.
        let n = self.remaining.len();
        let mut v = vec![BigInt::zero(); n];
        for &(g, s) in &word {
            if let Ok(c) = self.remaining.binary_search(&g) {
                if s {
                    v[c] += 1;
                } else {
                    v[c] -= 1;
                }
            }
        }
        let mut coords: Vec<BigInt> = (0..n)
            .map(|j| {
                let mut s = BigInt::zero();
                for i in 0..n {
                    if !v[i].is_zero() {
                        s += &v[i] * &self.transform[i][j];
                    }
                }
                s
            })
            .collect();
        let mut h1 = Vec::with_capacity(n);
        for (j, c) in coords.iter_mut().enumerate() {
            match self.factors.get(j) {
                Some(d) if d.is_one() => {}
                Some(d) => h1.push(c.mod_floor(d)),
                None => h1.push(c.clone()),
            }
        }
        HomotopyKey {
            pi1: self.is_free().then_some(word),
            h1,
        }
    }
}

/// Smith normal form of an `m × n` integer matrix `a`: the nonzero invariant factors
/// `d1 | d2 | ...` (positive) and a unimodular `n × n` matrix `V` with `U a V = diag(d)` for some
/// unimodular `U`. So `x ↦ x V` maps `Z^n / rowspace(a)` onto `⊕ Z/d_i ⊕ Z^(n - rank)`.
pub fn smith_normal_form(a: Vec<Vec<BigInt>>, n: usize) -> (Vec<BigInt>, Vec<Vec<BigInt>>) {
    let mut a = a;
    let m = a.len();
    let mut v: Vec<Vec<BigInt>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    if i == j {
                        BigInt::one()
                    } else {
                        BigInt::zero()
                    }
                })
                .collect()
        })
        .collect();
    let mut rank = 0;
    let swap_cols = |a: &mut Vec<Vec<BigInt>>, v: &mut Vec<Vec<BigInt>>, i: usize, j: usize| {
        for row in a.iter_mut() {
            row.swap(i, j);
        }
        for row in v.iter_mut() {
            row.swap(i, j);
        }
    };
    // col_j -= q * col_i (on a and v)
    let sub_col =
        |a: &mut Vec<Vec<BigInt>>, v: &mut Vec<Vec<BigInt>>, j: usize, i: usize, q: &BigInt| {
            for row in a.iter_mut() {
                let t = &row[i] * q;
                row[j] -= t;
            }
            for row in v.iter_mut() {
                let t = &row[i] * q;
                row[j] -= t;
            }
        };
    while rank < m.min(n) {
        // Pivot: the smallest nonzero |entry| in the remaining submatrix.
        let mut pivot: Option<(usize, usize)> = None;
        for i in rank..m {
            for j in rank..n {
                if !a[i][j].is_zero()
                    && pivot.is_none_or(|(pi, pj)| a[i][j].abs() < a[pi][pj].abs())
                {
                    pivot = Some((i, j));
                }
            }
        }
        let Some((pi, pj)) = pivot else {
            break;
        };
        a.swap(rank, pi);
        swap_cols(&mut a, &mut v, rank, pj);
        loop {
            let mut changed = false;
            // Clear the pivot's column (row operations; U is not needed).
            for i in rank + 1..m {
                if a[i][rank].is_zero() {
                    continue;
                }
                let q = a[i][rank].div_floor(&a[rank][rank]);
                let pivot_row = a[rank].clone();
                for (x, y) in a[i].iter_mut().zip(&pivot_row) {
                    *x -= &q * y;
                }
                if !a[i][rank].is_zero() {
                    // Remainder smaller than the pivot: make it the pivot.
                    a.swap(rank, i);
                    changed = true;
                }
            }
            // Clear the pivot's row (column operations, recorded in V).
            for j in rank + 1..n {
                if a[rank][j].is_zero() {
                    continue;
                }
                let q = a[rank][j].div_floor(&a[rank][rank]);
                sub_col(&mut a, &mut v, j, rank, &q);
                if !a[rank][j].is_zero() {
                    swap_cols(&mut a, &mut v, rank, j);
                    changed = true;
                }
            }
            if changed {
                continue;
            }
            // The pivot must divide every remaining entry; if not, add that row and repeat.
            let d = a[rank][rank].clone();
            let mut bad = None;
            'find: for i in rank + 1..m {
                for j in rank + 1..n {
                    if !(&a[i][j] % &d).is_zero() {
                        bad = Some(i);
                        break 'find;
                    }
                }
            }
            match bad {
                Some(i) => {
                    let row = a[i].clone();
                    for (x, y) in a[rank].iter_mut().zip(&row) {
                        *x += y;
                    }
                }
                None => break,
            }
        }
        if a[rank][rank].is_negative() {
            for x in a[rank].iter_mut() {
                *x = -x.clone();
            }
        }
        rank += 1;
    }
    let factors = (0..rank).map(|i| a[i][i].clone()).collect();
    (factors, v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use finer_jointcover::{PortalId, RegionId};

    fn b(x: i64) -> BigInt {
        BigInt::from(x)
    }

    #[test]
    fn smith_normal_form_of_known_matrices() {
        // [[2, 4, 4], [-6, 6, 12], [10, -4, -16]] has invariant factors 2, 6, 12.
        let m = vec![
            vec![b(2), b(4), b(4)],
            vec![b(-6), b(6), b(12)],
            vec![b(10), b(-4), b(-16)],
        ];
        let (d, v) = smith_normal_form(m.clone(), 3);
        assert_eq!(d, vec![b(2), b(6), b(12)]);
        // a V has the same row space as diag(d) up to a unimodular U: check divisibility of
        // each column of a V by the corresponding factor.
        for row in &m {
            for j in 0..3 {
                let s: BigInt = (0..3).map(|i| &row[i] * &v[i][j]).sum();
                assert!((&s % &d[j]).is_zero());
            }
        }
        // Rank-deficient: [[1, 1], [2, 2]] has one factor, 1.
        let (d, _) = smith_normal_form(vec![vec![b(1), b(1)], vec![b(2), b(2)]], 2);
        assert_eq!(d, vec![b(1)]);
    }

    fn crossing(p: u32, forward: bool) -> Crossing {
        Crossing {
            portal: PortalId(p),
            forward,
        }
    }

    /// Two regions joined by three portals: the graph's group is free on two generators.
    #[test]
    fn free_group_of_a_theta_graph() {
        let complex = RegionComplex {
            region_count: 2,
            edges: vec![[RegionId(0), RegionId(1)]; 3],
            cells: vec![],
        };
        let q = HomotopyQuotient::new(&complex);
        assert_eq!(q.generator_count(), 2);
        assert!(q.is_free());
        // Through portal 1 then back through portal 2, versus portal 2 then back through 1.
        let a = q.key(&[crossing(1, true), crossing(2, false)]);
        let b_ = q.key(&[crossing(2, true), crossing(1, false)]);
        assert_ne!(a, b_);
        // Going out and back through the same portal is trivial.
        let t = q.key(&[crossing(1, true), crossing(1, false)]);
        assert_eq!(t, q.key(&[]));
        // Loops 1·2⁻¹·2·1⁻¹ reduce to nothing.
        let z = q.key(&[
            crossing(1, true),
            crossing(2, false),
            crossing(2, true),
            crossing(1, false),
        ]);
        assert_eq!(z, q.key(&[]));
        // H1 sees the abelianization: (1 2⁻¹)(2 1⁻¹) is 0, and a·b vs b·a agree in H1 only if
        // they commute there — they do.
        let ab = q.key(&[
            crossing(1, true),
            crossing(2, false),
            crossing(0, true),
            crossing(2, false),
        ]);
        let ba = q.key(&[
            crossing(0, true),
            crossing(2, false),
            crossing(1, true),
            crossing(2, false),
        ]);
        assert_eq!(ab.h1, ba.h1);
        assert_ne!(ab.pi1, ba.pi1);
    }

    /// A 2-cell filling the loop makes it trivial.
    #[test]
    fn a_two_cell_kills_its_loop() {
        // Three regions in a triangle of portals 0 (0-1), 1 (1-2), 2 (2-0), filled by a 2-cell.
        let complex = RegionComplex {
            region_count: 3,
            edges: vec![
                [RegionId(0), RegionId(1)],
                [RegionId(1), RegionId(2)],
                [RegionId(0), RegionId(2)],
            ],
            cells: vec![vec![
                crossing(0, true),
                crossing(1, true),
                crossing(2, false),
            ]],
        };
        let q = HomotopyQuotient::new(&complex);
        assert_eq!(q.generator_count(), 1);
        assert!(q.is_free());
        let around = q.key(&[crossing(0, true), crossing(1, true), crossing(2, false)]);
        assert_eq!(around, q.key(&[]));
        // Without the 2-cell the loop is not trivial.
        let open = HomotopyQuotient::new(&RegionComplex {
            cells: vec![],
            ..complex
        });
        let around = open.key(&[crossing(0, true), crossing(1, true), crossing(2, false)]);
        assert_ne!(around, open.key(&[]));
    }

    /// A relation that is not eliminable leaves torsion or a non-free group: x^2 = 1 gives Z/2.
    #[test]
    fn torsion_in_h1() {
        // One region with one self-portal cannot be built; use two regions and portals 0, 1, and
        // a 2-cell crossing portal 1 forward twice and portal 0 back twice: g^2 = 1 in π1.
        let complex = RegionComplex {
            region_count: 2,
            edges: vec![[RegionId(0), RegionId(1)], [RegionId(0), RegionId(1)]],
            cells: vec![vec![
                crossing(1, true),
                crossing(0, false),
                crossing(1, true),
                crossing(0, false),
            ]],
        };
        let q = HomotopyQuotient::new(&complex);
        assert!(!q.is_free());
        assert_eq!(q.h1_structure(), (0, vec![b(2)]));
        let once = q.key(&[crossing(1, true), crossing(0, false)]);
        let twice = q.key(&[
            crossing(1, true),
            crossing(0, false),
            crossing(1, true),
            crossing(0, false),
        ]);
        assert_eq!(once.h1, vec![b(1)]);
        assert_eq!(twice.h1, vec![b(0)]);
        assert_eq!(once.pi1, None);
    }
}
