//! Helpers shared by the 3D integration tests: generators and exact checks independent of the
//! library's own validator.
#![allow(dead_code)]

use finer_triangulate::Triangulation3;
use finer_triangulate::exact::{exact_insphere, exact_insphere_lifted, exact_orient3d};

/// A deterministic generator (SplitMix64).
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn below(&mut self, n: u64) -> u64 {
        ((self.next_u64() as u128 * n as u128) >> 64) as u64
    }
}

/// `n` uniform points in the unit cube.
pub fn uniform(n: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut r = Rng(seed);
    (0..n).map(|_| [r.unit(), r.unit(), r.unit()]).collect()
}

/// The `n × n × n` integer grid.
pub fn grid(n: usize) -> Vec<[f64; 3]> {
    (0..n * n * n)
        .map(|i| [(i % n) as f64, (i / n % n) as f64, (i / n / n) as f64])
        .collect()
}

/// The in-sphere test under the perturbation, computed exactly: big integers, and for ties an
/// explicit tiny lift in rationals.
pub fn exact_insphere_sos(t: [&[f64; 3]; 4], x: &[f64; 3]) -> i8 {
    let s = exact_insphere(t[0], t[1], t[2], t[3], x);
    if s != 0 {
        s
    } else {
        exact_insphere_lifted(&[t[0], t[1], t[2], t[3], x])
    }
}

/// Checks, by brute force in exact arithmetic, that every tetrahedron is positive with an empty
/// perturbed circumsphere, and that every hull facet has every point on its inner side or, when
/// coplanar, outside its perturbed circumcircle (the far-point limit). For small inputs only.
pub fn check_exact_delaunay(t: &Triangulation3) {
    let pts = t.points();
    let vertices: Vec<u32> = (0..pts.len() as u32)
        .filter(|&i| t.representative(i) == i)
        .collect();
    for (ti, tet) in t.tetrahedra().iter().enumerate() {
        let q = tet.map(|v| &pts[v as usize]);
        assert_eq!(
            exact_orient3d(q[0], q[1], q[2], q[3]),
            1,
            "tetrahedron {ti}"
        );
        for &x in &vertices {
            if tet.contains(&x) {
                continue;
            }
            assert_eq!(
                exact_insphere_sos(q, &pts[x as usize]),
                -1,
                "point {x} is inside the perturbed circumsphere of tetrahedron {ti} {tet:?}"
            );
        }
    }
    for f in t.hull() {
        let (a, b, c) = (
            &pts[f[0] as usize],
            &pts[f[1] as usize],
            &pts[f[2] as usize],
        );
        let u: [f64; 3] = std::array::from_fn(|m| b[m] - a[m]);
        let v: [f64; 3] = std::array::from_fn(|m| c[m] - a[m]);
        let n = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        let far: [f64; 3] = std::array::from_fn(|m| (a[m] + b[m] + c[m]) / 3.0 + n[m] * 1024.0);
        let far_ok = exact_orient3d(a, b, c, &far) == 1;
        for &x in &vertices {
            if f.contains(&x) {
                continue;
            }
            let px = &pts[x as usize];
            let o = exact_orient3d(a, b, c, px);
            assert!(o <= 0, "point {x} is beyond hull facet {f:?}");
            if o == 0 && far_ok {
                let s = exact_insphere(a, b, c, &far, px);
                let s = if s != 0 {
                    s
                } else {
                    exact_insphere_lifted(&[a, b, c, &far, px])
                };
                assert_eq!(
                    s, -1,
                    "coplanar point {x} is inside the perturbed circumcircle of hull facet {f:?}"
                );
            }
        }
    }
}

/// The tetrahedra as a sorted list of coordinate quadruples (each sorted), for comparing
/// triangulations of the same point set given in different orders.
pub fn tetra_set(t: &Triangulation3) -> Vec<[[u64; 3]; 4]> {
    let key = |p: &[f64; 3]| p.map(|x| (x + 0.0).to_bits());
    let mut out: Vec<[[u64; 3]; 4]> = t
        .tetrahedra()
        .iter()
        .map(|tet| {
            let mut q = tet.map(|v| key(&t.points()[v as usize]));
            q.sort_unstable();
            q
        })
        .collect();
    out.sort_unstable();
    out
}

/// Whether all points lie on one plane (exactly).
pub fn all_coplanar(points: &[[f64; 3]]) -> bool {
    let Some(a) = points.first() else { return true };
    let Some(b) = points.iter().find(|p| *p != a) else {
        return true;
    };
    let collinear = |c: &[f64; 3]| {
        let u: [f64; 3] = std::array::from_fn(|m| b[m] - a[m]);
        let v: [f64; 3] = std::array::from_fn(|m| c[m] - a[m]);
        // Exact for the small integer inputs used with this helper.
        u[1] * v[2] == u[2] * v[1] && u[2] * v[0] == u[0] * v[2] && u[0] * v[1] == u[1] * v[0]
    };
    let Some(c) = points.iter().find(|p| !collinear(p)) else {
        return true;
    };
    points.iter().all(|d| exact_orient3d(a, b, c, d) == 0)
}

/// Number of distinct points.
pub fn distinct(points: &[[f64; 3]]) -> usize {
    let mut v: Vec<[u64; 3]> = points
        .iter()
        .map(|p| p.map(|x| (x + 0.0).to_bits()))
        .collect();
    v.sort_unstable();
    v.dedup();
    v.len()
}
