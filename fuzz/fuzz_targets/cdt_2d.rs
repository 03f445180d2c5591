//! Arbitrary points and segments: `constrained_delaunay_2d` must not panic, an `Ok` result must
//! pass `validate()` with every piece of every segment a constrained edge (and no other edge
//! constrained), and an error must be the right typed one.
#![no_main]

use std::collections::BTreeSet;

use finer_fuzz::{Bytes, check_point_error, first_bad_coordinate, points, segments};
use finer_triangulate::{Error, constrained_delaunay_2d};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let pts = points(&mut b);
    let segs = segments(&mut b, pts.len());
    let out_of_range = segs
        .iter()
        .position(|s| s.iter().any(|&v| v as usize >= pts.len()));
    match constrained_delaunay_2d(&pts, &segs) {
        Ok(cdt) => {
            assert_eq!(out_of_range, None);
            assert_eq!(first_bad_coordinate(&pts), None);
            let t = cdt.triangulation();
            if let Err(e) = t.validate() {
                panic!("{e} for {pts:?} {segs:?}");
            }
            let mut constrained = BTreeSet::new();
            for (i, tri) in t.triangles().iter().enumerate() {
                for k in 0..3 {
                    if t.is_constrained(i as u32, k) {
                        let (u, w) = (tri[(k + 1) % 3], tri[(k + 2) % 3]);
                        constrained.insert((u.min(w), u.max(w)));
                    }
                }
            }
            let mut pieces = BTreeSet::new();
            for (i, s) in segs.iter().enumerate() {
                let chain = cdt.pieces(i);
                assert_eq!(chain.first(), Some(&t.representative(s[0])));
                assert_eq!(chain.last(), Some(&t.representative(s[1])));
                for w in chain.windows(2) {
                    let e = (w[0].min(w[1]), w[0].max(w[1]));
                    assert!(constrained.contains(&e), "piece {w:?} of segment {i} is not constrained");
                    pieces.insert(e);
                }
            }
            assert_eq!(constrained, pieces, "constrained edges that are no piece");
            for c in cdt.crossings() {
                assert!(c.segments[0] < c.segments[1]);
                for s in c.segments {
                    assert!(cdt.pieces(s as usize).contains(&c.point));
                }
            }
        }
        Err(Error::BadConstraint { index, a, b, .. }) => {
            let s = segs[index];
            assert_eq!([a, b], s);
            let bad_range = s.iter().any(|&v| v as usize >= pts.len());
            if bad_range {
                assert_eq!(out_of_range, Some(index));
            } else {
                // Same point at both ends (after merging duplicates).
                assert_eq!(pts[s[0] as usize], pts[s[1] as usize]);
            }
        }
        Err(Error::TangledConstraints { index }) => assert!(index < segs.len()),
        Err(e) => {
            assert_eq!(out_of_range, None, "{e}");
            check_point_error(&pts, &e);
        }
    }
});
