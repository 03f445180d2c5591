//! A uniform grid over obstacle boxes, to find the few obstacles near a query point.

use super::sweep::Aabb;

/// Buckets of item indices per grid cell; an item is in every cell its box overlaps.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid<const D: usize> {
    origin: [f64; D],
    cell: f64,
    dims: [usize; D],
    cells: Vec<Vec<u32>>,
}

impl<const D: usize> Grid<D> {
    /// A grid over `bounds` with about one cell per item.
    pub fn new(bounds: &Aabb<D>, boxes: &[Aabb<D>]) -> Self {
        let extent: [f64; D] = std::array::from_fn(|k| (bounds.max[k] - bounds.min[k]).max(0.0));
        let longest = extent.iter().copied().fold(0.0, f64::max);
        let per_axis = (boxes.len().max(1) as f64)
            .powf(1.0 / D as f64)
            .ceil()
            .clamp(1.0, 256.0);
        let cell = if longest > 0.0 {
            longest / per_axis
        } else {
            1.0
        };
        let dims: [usize; D] =
            std::array::from_fn(|k| ((extent[k] / cell).ceil() as usize).clamp(1, 256));
        let total: usize = dims.iter().product();
        let mut grid = Grid {
            origin: bounds.min,
            cell,
            dims,
            cells: vec![Vec::new(); total],
        };
        for (i, b) in boxes.iter().enumerate() {
            for c in grid.cells_of(&b.min, &b.max) {
                grid.cells[c].push(i as u32);
            }
        }
        grid
    }

    fn coord(&self, x: f64, k: usize) -> usize {
        let c = ((x - self.origin[k]) / self.cell).floor();
        if c.is_nan() || c < 0.0 {
            0
        } else {
            (c as usize).min(self.dims[k] - 1)
        }
    }

    fn cell_range(&self, lo: &[f64; D], hi: &[f64; D]) -> ([usize; D], [usize; D]) {
        (
            std::array::from_fn(|k| self.coord(lo[k], k)),
            std::array::from_fn(|k| self.coord(hi[k], k)),
        )
    }

    /// Calls `f` with the flat index of every cell from `lo` to `hi` (inclusive).
    fn for_cells(&self, lo: &[usize; D], hi: &[usize; D], mut f: impl FnMut(usize)) {
        let mut idx = *lo;
        loop {
            let mut flat = 0;
            for k in (0..D).rev() {
                flat = flat * self.dims[k] + idx[k];
            }
            f(flat);
            let mut k = 0;
            loop {
                if k == D {
                    return;
                }
                if idx[k] < hi[k] {
                    idx[k] += 1;
                    break;
                }
                idx[k] = lo[k];
                k += 1;
            }
        }
    }

    /// The flat indices of the cells the box from `lo` to `hi` overlaps.
    fn cells_of(&self, lo: &[f64; D], hi: &[f64; D]) -> Vec<usize> {
        let (lo, hi) = self.cell_range(lo, hi);
        let mut out = Vec::new();
        self.for_cells(&lo, &hi, |c| out.push(c));
        out
    }

    /// Indices of items whose boxes may meet the box `b` (every item whose box does is
    /// among them), sorted, without repeats.
    pub fn in_box(&self, b: &Aabb<D>) -> Vec<u32> {
        let (lo, hi) = self.cell_range(&b.min, &b.max);
        let mut out = Vec::new();
        self.for_cells(&lo, &hi, |c| out.extend_from_slice(&self.cells[c]));
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Moves item `i` from the cells of box `from` to those of box `to`, keeping every bucket
    /// sorted (as [`Grid::new`] builds them).
    pub fn reposition(&mut self, i: u32, from: &Aabb<D>, to: &Aabb<D>) {
        for c in self.cells_of(&from.min, &from.max) {
            self.cells[c].retain(|&x| x != i);
        }
        for c in self.cells_of(&to.min, &to.max) {
            if let Err(at) = self.cells[c].binary_search(&i) {
                self.cells[c].insert(at, i);
            }
        }
    }

    /// Indices of items whose boxes may contain `p`: the bucket of the one grid cell holding it
    /// (the same items as `near(p, 0.0)`, without allocating).
    pub fn at(&self, p: &[f64; D]) -> &[u32] {
        let mut flat = 0;
        for k in (0..D).rev() {
            flat = flat * self.dims[k] + self.coord(p[k], k);
        }
        &self.cells[flat]
    }

    /// Indices of items whose boxes may come within `tol` of `p`, sorted, without repeats.
    pub fn near(&self, p: &[f64; D], tol: f64) -> Vec<u32> {
        self.in_box(&Aabb {
            min: std::array::from_fn(|k| p[k] - tol),
            max: std::array::from_fn(|k| p[k] + tol),
        })
    }
}
