//! Region labels: finer's canonical label and the paper's numbering.
//!
//! The paper (Section 3, the definition after Algorithm `algorithm:joint-cover`) labels a free
//! region adjacent to one obstacle `i` by `i`, the `k`-th hole inside obstacle `i` by `-i*k`, a
//! region adjacent to `i` and `j` (`j < i`) by `N*i + j`, and a region adjacent to more
//! obstacles `i1 > i2 > ...` by the Gödel number `2^i1 * 3^i2 * 5^i3 ...`, and says this
//! encoding is unique. It is not: `N*i + j` can equal a single label or a Gödel number, and
//! `-i*k` equals `-k*i`. Two regions can also have the same obstacle set (the same two obstacles
//! seen through two gaps), which no function of the set can tell apart. So finer's
//! [`RegionLabel`] is the sorted obstacle set plus an index among the regions sharing it, and
//! [`paper_label`] is kept only to reproduce the paper's numbers.

use num_bigint::BigInt;
use num_traits::{One, Zero};

use crate::scene::ObstacleId;

/// finer's collision-free region label: the sorted set of adjacent obstacles and the index of
/// the region among those with the same set (ordered by position).
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct RegionLabel {
    /// The adjacent obstacles (walls included), sorted ascending.
    pub obstacles: Vec<ObstacleId>,
    /// Index among regions with the same obstacle set.
    pub index: u32,
}

impl std::fmt::Display for RegionLabel {
    /// `"3,7#0"`: obstacle ids joined by commas, then `#` and the index.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (i, o) in self.obstacles.iter().enumerate() {
            if i > 0 {
                f.write_str(",")?;
            }
            write!(f, "{o}")?;
        }
        write!(f, "#{}", self.index)
    }
}

/// The `n`-th prime (0-based: 2, 3, 5, ...).
fn nth_prime(n: usize) -> u64 {
    let mut found = 0;
    let mut candidate = 1u64;
    loop {
        candidate += 1;
        if (2..candidate)
            .take_while(|d| d * d <= candidate)
            .all(|d| !candidate.is_multiple_of(d))
        {
            if found == n {
                return candidate;
            }
            found += 1;
        }
    }
}

/// The paper's label of a region adjacent to `obstacles` in a scene of `n` obstacles (walls
/// counted), or of the `hole`-th hole (1-based) inside its single obstacle.
///
/// # Example
/// ```
/// use finer_jointcover::label::paper_label;
/// use finer_jointcover::scene::ObstacleId as O;
/// assert_eq!(paper_label(&[O(4)], 9, None), 4.into());
/// assert_eq!(paper_label(&[O(2), O(5)], 9, None), (9 * 5 + 2).into());
/// assert_eq!(paper_label(&[O(1), O(2), O(3)], 9, None), (8 * 9 * 5).into()); // 2^3 3^2 5^1
/// assert_eq!(paper_label(&[O(3)], 9, Some(2)), (-6).into());
/// ```
pub fn paper_label(obstacles: &[ObstacleId], n: usize, hole: Option<u32>) -> BigInt {
    let mut ids: Vec<u64> = obstacles.iter().map(|o| u64::from(o.0)).collect();
    ids.sort_unstable_by(|a, b| b.cmp(a));
    match (ids.len(), hole) {
        (0, _) => BigInt::zero(),
        (1, Some(k)) => -BigInt::from(ids[0]) * BigInt::from(k),
        (1, None) => BigInt::from(ids[0]),
        (2, _) => BigInt::from(n as u64) * BigInt::from(ids[0]) + BigInt::from(ids[1]),
        _ => {
            let mut g = BigInt::one();
            for (k, &e) in ids.iter().enumerate() {
                let p = BigInt::from(nth_prime(k));
                g *= num_traits::pow(p, e as usize);
            }
            g
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn o(i: u32) -> ObstacleId {
        ObstacleId(i)
    }

    #[test]
    fn primes() {
        let p: Vec<u64> = (0..8).map(nth_prime).collect();
        assert_eq!(p, vec![2, 3, 5, 7, 11, 13, 17, 19]);
    }

    /// The paper claims its labels are unique; they are not.
    #[test]
    fn the_papers_numbering_collides() {
        // In a scene of 21 obstacles, the region between obstacles 3 and 17 gets 21*17 + 3 = 360,
        // and a region adjacent to obstacles 1, 2 and 3 gets 2^3 * 3^2 * 5^1 = 360.
        let pair = paper_label(&[o(3), o(17)], 21, None);
        let triple = paper_label(&[o(1), o(2), o(3)], 21, None);
        assert_eq!(pair, BigInt::from(360));
        assert_eq!(pair, triple);
        // Pairs also collide with singles once ids exceed N (walls numbered after obstacles, if
        // N counts only the file's obstacles): {1, 2} with N = 4 is 9, the single obstacle 9.
        assert_eq!(
            paper_label(&[o(1), o(2)], 4, None),
            paper_label(&[o(9)], 4, None)
        );
        // And hole labels collide in any scene: hole 3 of obstacle 2 and hole 2 of obstacle 3.
        assert_eq!(
            paper_label(&[o(2)], 5, Some(3)),
            paper_label(&[o(3)], 5, Some(2))
        );
        // finer's labels for the same three regions differ.
        let labels = [
            RegionLabel {
                obstacles: vec![o(3), o(17)],
                index: 0,
            },
            RegionLabel {
                obstacles: vec![o(1), o(2), o(3)],
                index: 0,
            },
        ];
        assert_ne!(labels[0], labels[1]);
    }

    /// No smaller scene collides for sets of up to three obstacles: 21 is the first.
    #[test]
    fn first_collision_is_at_21_obstacles() {
        for n in 3..=21usize {
            let mut seen = std::collections::BTreeSet::new();
            let mut collided = false;
            for i in 1..=n as u32 {
                collided |= !seen.insert(paper_label(&[o(i)], n, None));
                for j in 1..i {
                    collided |= !seen.insert(paper_label(&[o(j), o(i)], n, None));
                    for k in 1..j {
                        collided |= !seen.insert(paper_label(&[o(k), o(j), o(i)], n, None));
                    }
                }
            }
            assert_eq!(collided, n == 21, "n = {n}");
        }
    }

    #[test]
    fn display() {
        let l = RegionLabel {
            obstacles: vec![o(3), o(7)],
            index: 1,
        };
        assert_eq!(l.to_string(), "3,7#1");
    }
}
