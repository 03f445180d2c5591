//! Arbitrary point sets: `delaunay_2d` must not panic, an `Ok` result must pass `validate()`,
//! and an error must be the right typed one.
#![no_main]

use finer_fuzz::{Bytes, check_point_error, distinct, first_bad_coordinate, points};
use finer_triangulate::delaunay_2d;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let pts = points(&mut Bytes(data));
    match delaunay_2d(&pts) {
        Ok(t) => {
            assert_eq!(first_bad_coordinate(&pts), None);
            if let Err(e) = t.validate() {
                panic!("{e} for {pts:?}");
            }
            // Euler for a triangulated disc: T = 2V - h - 2.
            let v = distinct(&pts);
            assert_eq!(t.triangles().len(), 2 * v - t.hull().len() - 2);
        }
        Err(e) => check_point_error(&pts, &e),
    }
});
