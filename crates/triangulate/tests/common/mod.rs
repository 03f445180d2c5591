//! Shared helpers for the integration tests: point generators and exact checks.
#![allow(clippy::unwrap_used, clippy::expect_used)]
#![allow(dead_code)]

use finer_triangulate::Triangulation2;
use finer_triangulate::exact::{exact_incircle, exact_orient2d};

/// Deterministic xorshift generator so stress inputs are reproducible.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn below(&mut self, n: u64) -> u64 {
        self.next_u64() % n
    }
}

pub fn uniform_2d(n: usize, seed: u64) -> Vec<[f64; 2]> {
    let mut r = Rng(seed | 1);
    (0..n).map(|_| [r.unit(), r.unit()]).collect()
}

/// Checks the Delaunay property of every finite triangle against every vertex, exactly:
/// no vertex strictly inside any circumcircle (quadratic: small inputs only).
pub fn assert_globally_delaunay_exact(t: &Triangulation2) {
    let pts = t.points();
    let vertices: Vec<u32> = (0..pts.len() as u32)
        .filter(|&i| t.representative(i) == i)
        .collect();
    for tri in t.triangles() {
        let [a, b, c] = tri.map(|v| &pts[v as usize]);
        assert_eq!(exact_orient2d(a, b, c), 1, "triangle {tri:?} not ccw");
        for &v in &vertices {
            if tri.contains(&v) {
                continue;
            }
            assert!(
                exact_incircle(a, b, c, &pts[v as usize]) <= 0,
                "vertex {v} inside circumcircle of {tri:?}"
            );
        }
    }
}

/// The triangles as sorted triples of coordinates, for comparing triangulations of the same
/// point set given in different orders.
pub fn geometric_triangles(t: &Triangulation2) -> Vec<[[u64; 2]; 3]> {
    let pts = t.points();
    let key = |v: u32| {
        let p = pts[v as usize];
        [(p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits()]
    };
    let mut out: Vec<[[u64; 2]; 3]> = t
        .triangles()
        .iter()
        .map(|tri| {
            let mut k = tri.map(key);
            k.sort_unstable();
            k
        })
        .collect();
    out.sort_unstable();
    out
}
