//! Axis-aligned boxes and a sort-and-sweep broad phase: which items' boxes come within a margin of
//! each other. Used for overlap checks, self-intersection checks and feature sizes.

/// An axis-aligned box `[min, max]` in `D` dimensions (closed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb<const D: usize> {
    /// Smallest coordinates.
    pub min: [f64; D],
    /// Largest coordinates.
    pub max: [f64; D],
}

impl<const D: usize> Aabb<D> {
    /// The smallest box holding all `points` (an inverted, empty box when there are none).
    pub fn of_points<'a>(points: impl IntoIterator<Item = &'a [f64; D]>) -> Self {
        let mut b = Aabb {
            min: [f64::INFINITY; D],
            max: [f64::NEG_INFINITY; D],
        };
        for p in points {
            for (k, &x) in p.iter().enumerate() {
                b.min[k] = b.min[k].min(x);
                b.max[k] = b.max[k].max(x);
            }
        }
        b
    }

    /// Whether the closed boxes share a point.
    pub fn intersects(&self, other: &Self) -> bool {
        (0..D).all(|k| self.min[k] <= other.max[k] && other.min[k] <= self.max[k])
    }

    /// Whether `p` lies in the closed box.
    pub fn contains(&self, p: &[f64; D]) -> bool {
        (0..D).all(|k| self.min[k] <= p[k] && p[k] <= self.max[k])
    }

    /// Euclidean distance between the boxes (0 when they intersect).
    pub fn distance(&self, other: &Self) -> f64 {
        let mut s = 0.0;
        for k in 0..D {
            let gap = (other.min[k] - self.max[k]).max(self.min[k] - other.max[k]);
            if gap > 0.0 {
                s += gap * gap;
            }
        }
        s.sqrt()
    }

    /// Euclidean distance from `p` to the box (0 inside).
    pub fn distance_to_point(&self, p: &[f64; D]) -> f64 {
        let mut s = 0.0;
        for (k, &x) in p.iter().enumerate() {
            let gap = (self.min[k] - x).max(x - self.max[k]);
            if gap > 0.0 {
                s += gap * gap;
            }
        }
        s.sqrt()
    }

    /// Length of the diagonal.
    pub fn diagonal(&self) -> f64 {
        (0..D)
            .map(|k| (self.max[k] - self.min[k]).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    /// The smallest box holding both.
    pub fn union(&self, other: &Self) -> Self {
        let mut b = *self;
        for k in 0..D {
            b.min[k] = b.min[k].min(other.min[k]);
            b.max[k] = b.max[k].max(other.max[k]);
        }
        b
    }
}

/// Calls `f(i, j)` (with `i < j` in input order) for every pair of boxes whose closed boxes come
/// within `margin` of each other along every axis. `f` returns the margin to use from then on
/// (return the same value to keep it; a smaller one prunes the rest of the sweep), or `None` to
/// stop. Pairs are visited in a deterministic order.
pub fn sweep_pairs<const D: usize>(
    boxes: &[Aabb<D>],
    mut margin: f64,
    mut f: impl FnMut(usize, usize) -> Option<f64>,
) {
    let mut order: Vec<usize> = (0..boxes.len()).collect();
    order.sort_by(|&a, &b| boxes[a].min[0].total_cmp(&boxes[b].min[0]).then(a.cmp(&b)));
    for (pos, &i) in order.iter().enumerate() {
        let bi = &boxes[i];
        for &j in &order[pos + 1..] {
            let bj = &boxes[j];
            if bj.min[0] > bi.max[0] + margin {
                break;
            }
            let near =
                (1..D).all(|k| bj.min[k] <= bi.max[k] + margin && bi.min[k] <= bj.max[k] + margin);
            if near {
                let (a, b) = if i < j { (i, j) } else { (j, i) };
                match f(a, b) {
                    Some(m) => margin = m,
                    None => return,
                }
            }
        }
    }
}

/// Like [`sweep_pairs`] with margin 0 over two groups: calls `f(i, j)` for every `i` in `left`
/// and `j` in `right` whose closed boxes intersect. Stops when `f` returns `false`.
pub fn sweep_between<const D: usize>(
    left: &[Aabb<D>],
    right: &[Aabb<D>],
    mut f: impl FnMut(usize, usize) -> bool,
) {
    let n = left.len();
    let all: Vec<Aabb<D>> = left.iter().chain(right.iter()).copied().collect();
    sweep_pairs(&all, 0.0, |a, b| {
        if a < n && b >= n {
            if f(a, b - n) { Some(0.0) } else { None }
        } else {
            Some(0.0)
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweep_finds_exactly_the_intersecting_pairs() {
        let mut seed = 11u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let boxes: Vec<Aabb<2>> = (0..200)
            .map(|_| {
                let x = next() * 10.0;
                let y = next() * 10.0;
                Aabb {
                    min: [x, y],
                    max: [x + next(), y + next()],
                }
            })
            .collect();
        let mut found = Vec::new();
        sweep_pairs(&boxes, 0.0, |i, j| {
            found.push((i, j));
            Some(0.0)
        });
        found.sort();
        let mut expected = Vec::new();
        for i in 0..boxes.len() {
            for j in i + 1..boxes.len() {
                if boxes[i].intersects(&boxes[j]) {
                    expected.push((i, j));
                }
            }
        }
        assert!(!expected.is_empty());
        assert_eq!(found, expected);
    }
}
