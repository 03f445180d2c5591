//! Deterministic generated scenes shared by the benchmarks.
#![allow(dead_code)]

pub struct Lcg(pub u64);

impl Lcg {
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `n` random free points of the cover (rejection sampling in the box, fixed seed).
pub fn free_points(c: &finer_jointcover::JointCover, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Lcg(seed);
    let (lo, hi) = c.bounds;
    let mut out = Vec::with_capacity(n);
    let mut hint = 0;
    while out.len() < n {
        let p: Vec<f64> = (0..c.dim())
            .map(|k| lo[k] + (hi[k] - lo[k]) * rng.next())
            .collect();
        let Ok(at) = c.locate(&p, hint) else {
            continue;
        };
        hint = at.cell;
        if at.region.is_some() {
            out.push(p);
        }
    }
    out
}

/// `side * side` star-shaped 10-gons (concave), one per unit cell.
pub fn polygons_2d(side: usize) -> String {
    let mut rng = Lcg(7);
    let mut obstacles = Vec::new();
    for i in 0..side {
        for j in 0..side {
            let (cx, cy) = (i as f64 + 0.5, j as f64 + 0.5);
            let pts: Vec<String> = (0..10)
                .map(|k| {
                    let a = k as f64 * std::f64::consts::TAU / 10.0 + 0.1 * rng.next();
                    let r = if k % 2 == 0 { 0.4 } else { 0.2 } * (0.8 + 0.2 * rng.next());
                    format!("[{}, {}]", cx + r * a.cos(), cy + r * a.sin())
                })
                .collect();
            obstacles.push(format!(
                r#"{{"name": "p{i}-{j}", "polygon": [{}]}}"#,
                pts.join(", ")
            ));
        }
    }
    format!(
        r#"{{"format": "finer-scene/1", "dim": 2, "bounds": {{"min": [0, 0], "max": [{side}, {side}]}},
          "obstacles": [{}]}}"#,
        obstacles.join(",\n")
    )
}

/// `side^3` boxes, one per unit cell, the bottom layer standing on the floor.
pub fn boxes_3d(side: usize) -> String {
    boxes_3d_with(side, None)
}

/// [`boxes_3d`] with the box of cell `moved.0` moved by `moved.1`.
pub fn boxes_3d_with(side: usize, moved: Option<([usize; 3], [f64; 3])>) -> String {
    let mut rng = Lcg(11);
    let mut obstacles = Vec::new();
    for i in 0..side {
        for j in 0..side {
            for k in 0..side {
                let lo: Vec<f64> = [i, j, k]
                    .iter()
                    .map(|&c| c as f64 + 0.1 + 0.2 * rng.next())
                    .collect();
                let mut hi: Vec<f64> = lo.iter().map(|&c| c + 0.3 + 0.3 * rng.next()).collect();
                let mut lo = lo;
                let mut lo_z = if k == 0 { 0.0 } else { lo[2] };
                if let Some((cell, d)) = moved
                    && cell == [i, j, k]
                {
                    for a in 0..3 {
                        lo[a] += d[a];
                        hi[a] += d[a];
                    }
                    lo_z += d[2];
                }
                obstacles.push(format!(
                    r#"{{"name": "b{i}-{j}-{k}", "box": {{"min": [{}, {}, {lo_z}], "max": [{}, {}, {}]}}}}"#,
                    lo[0], lo[1], hi[0], hi[1], hi[2]
                ));
            }
        }
    }
    format!(
        r#"{{"format": "finer-scene/1", "dim": 3, "bounds": {{"min": [0, 0, 0], "max": [{side}, {side}, {side}]}},
          "obstacles": [{}]}}"#,
        obstacles.join(",\n")
    )
}
