//! Property tests of the editable constrained Delaunay triangulation: after any sequence of
//! point and segment insertions and removals it is valid, equals a fresh triangulation of the
//! current points and segments, and its change log names every slot that changed.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::collections::BTreeSet;

use finer_triangulate::exact::exact_orient2d;
use finer_triangulate::{DynamicCdt2, EditError, constrained_delaunay_2d};
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(48)
}

/// One edit, with its operands as fractions so that they can be mapped onto whatever is live.
#[derive(Debug, Clone)]
enum Edit {
    InsertPoint([f64; 2]),
    RemovePoint(f64),
    InsertSegment(f64, f64),
    RemoveSegment(f64),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (0.01f64..0.99, 0.01f64..0.99).prop_map(|(x, y)| Edit::InsertPoint([x, y])),
        (0.0f64..1.0).prop_map(Edit::RemovePoint),
        (0.0f64..1.0, 0.0f64..1.0).prop_map(|(a, b)| Edit::InsertSegment(a, b)),
        (0.0f64..1.0).prop_map(Edit::RemoveSegment),
    ]
}

const CORNERS: [[f64; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];

fn live_vertices(cdt: &DynamicCdt2) -> Vec<u32> {
    let mut v: BTreeSet<u32> = BTreeSet::new();
    for t in cdt.triangles() {
        v.extend(cdt.triangle(t).unwrap());
    }
    v.into_iter().collect()
}

/// Constrained edges as sorted vertex pairs.
fn constraints(cdt: &DynamicCdt2) -> BTreeSet<(u32, u32)> {
    let mut s = BTreeSet::new();
    for t in cdt.triangles() {
        let v = cdt.triangle(t).unwrap();
        for k in 0..3 {
            if cdt.is_constrained(t, k) {
                let (a, b) = (v[(k + 1) % 3], v[(k + 2) % 3]);
                s.insert((a.min(b), a.max(b)));
            }
        }
    }
    s
}

/// Triangles as sorted triples of point coordinates (bit patterns), independent of numbering.
fn geometric_triangles(
    points: &[[f64; 2]],
    tris: impl Iterator<Item = [u32; 3]>,
) -> BTreeSet<[[u64; 2]; 3]> {
    tris.map(|t| {
        let mut p = t.map(|v| points[v as usize].map(f64::to_bits));
        p.sort_unstable();
        p
    })
    .collect()
}

fn snapshot(cdt: &DynamicCdt2) -> Vec<Option<[u32; 3]>> {
    (0..cdt.slot_count() as u32)
        .map(|t| cdt.triangle(t))
        .collect()
}

/// Whether the open segments `a`-`b` and `c`-`d` meet (exactly), or one passes through an end
/// of the other.
fn obstructs(p: &[[f64; 2]], a: u32, b: u32, c: u32, d: u32) -> bool {
    let [pa, pb, pc, pd] = [a, b, c, d].map(|i| p[i as usize]);
    if a == c || a == d || b == c || b == d {
        return false;
    }
    let o1 = exact_orient2d(&pa, &pb, &pc).signum();
    let o2 = exact_orient2d(&pa, &pb, &pd).signum();
    let o3 = exact_orient2d(&pc, &pd, &pa).signum();
    let o4 = exact_orient2d(&pc, &pd, &pb).signum();
    o1 * o2 <= 0 && o3 * o4 <= 0
}

fn apply(cdt: &mut DynamicCdt2, e: &Edit, corners: &BTreeSet<u32>) {
    let live = live_vertices(cdt);
    let points: Vec<[f64; 2]> = (0..cdt.point_count() as u32)
        .map(|v| cdt.point(v))
        .collect();
    let points = &points;
    match *e {
        Edit::InsertPoint(p) => {
            // A new point must not land on a constrained edge (the CDT of a point on a
            // constraint would split it; the editable triangulation leaves that to its caller).
            let v = cdt.insert_point(p).unwrap();
            assert_eq!(cdt.point(v), p);
        }
        Edit::RemovePoint(f) => {
            let inner: Vec<u32> = live
                .iter()
                .copied()
                .filter(|v| !corners.contains(v))
                .collect();
            if inner.is_empty() {
                return;
            }
            let v = inner[((f * inner.len() as f64) as usize).min(inner.len() - 1)];
            cdt.remove_point(v).unwrap();
            assert!(!cdt.is_vertex(v));
        }
        Edit::InsertSegment(fa, fb) => {
            let pick = |f: f64| live[((f * live.len() as f64) as usize).min(live.len() - 1)];
            let (a, b) = (pick(fa), pick(fb));
            if a == b {
                return;
            }
            let blocked = constraints(cdt)
                .iter()
                .any(|&(c, d)| obstructs(points, a, b, c, d))
                || live.iter().any(|&v| {
                    v != a
                        && v != b
                        && exact_orient2d(
                            &points[a as usize],
                            &points[b as usize],
                            &points[v as usize],
                        ) == 0
                        && {
                            let (pa, pb, pv) =
                                (points[a as usize], points[b as usize], points[v as usize]);
                            (0..2).all(|k| pv[k] >= pa[k].min(pb[k]) && pv[k] <= pa[k].max(pb[k]))
                        }
                });
            let r = cdt.insert_segment(a, b);
            if blocked {
                assert_eq!(r, Err(EditError::Obstructed(a, b)));
            } else {
                r.unwrap();
                let (t, k) = cdt.edge(a, b).or_else(|| cdt.edge(b, a)).unwrap();
                assert!(cdt.is_constrained(t, k));
            }
        }
        Edit::RemoveSegment(f) => {
            let c: Vec<(u32, u32)> = constraints(cdt).into_iter().collect();
            if c.is_empty() {
                assert!(!cdt.remove_segment(0, 1));
                return;
            }
            let (a, b) = c[((f * c.len() as f64) as usize).min(c.len() - 1)];
            assert!(cdt.remove_segment(a, b));
            assert!(!constraints(cdt).contains(&(a, b)));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn edits_keep_the_triangulation_equal_to_a_rebuild(
        interior in prop::collection::vec((0.01f64..0.99, 0.01f64..0.99), 3..40),
        edits in prop::collection::vec(edit(), 1..40),
    ) {
        let mut points: Vec<[f64; 2]> = CORNERS.to_vec();
        points.extend(interior.iter().map(|&(x, y)| [x, y]));
        let (mut cdt, ids) = DynamicCdt2::new(&points, &[]).unwrap();
        for (i, &v) in ids.iter().enumerate() {
            prop_assert_eq!(cdt.point(v), points[i]);
        }
        let corners: BTreeSet<u32> = ids[..4].iter().copied().collect();
        for e in &edits {
            cdt.track_changes();
            let before = snapshot(&cdt);
            apply(&mut cdt, e, &corners);
            let changes: BTreeSet<u32> = cdt.take_changes().into_iter().collect();
            cdt.validate().map_err(|v| TestCaseError::fail(format!("after {e:?}: {v}")))?;
            let after = snapshot(&cdt);
            for t in 0..before.len().max(after.len()) {
                let (b, a) = (before.get(t).copied().flatten(), after.get(t).copied().flatten());
                prop_assert!(b == a || changes.contains(&(t as u32)),
                    "slot {} changed from {:?} to {:?} but is not in the change log", t, b, a);
            }
        }
        // Rebuild from the live points and constraints and compare triangles geometrically.
        let live = live_vertices(&cdt);
        let index: std::collections::BTreeMap<u32, u32> =
            live.iter().enumerate().map(|(i, &v)| (v, i as u32)).collect();
        let fresh_points: Vec<[f64; 2]> = live.iter().map(|&v| cdt.point(v)).collect();
        let points: Vec<[f64; 2]> = (0..cdt.point_count() as u32).map(|v| cdt.point(v)).collect();
        let segs: Vec<[u32; 2]> = constraints(&cdt).iter().map(|&(a, b)| [index[&a], index[&b]]).collect();
        let fresh = constrained_delaunay_2d(&fresh_points, &segs).unwrap();
        let mine = geometric_triangles(&points, cdt.triangles().map(|t| cdt.triangle(t).unwrap()));
        let theirs = geometric_triangles(&fresh_points, fresh.triangulation().triangles().iter().copied());
        prop_assert_eq!(mine, theirs);
    }

    #[test]
    fn grid_points_come_and_go(
        n in 3usize..9,
        removals in prop::collection::vec(0.0f64..1.0, 1..30),
    ) {
        // Integer grids are all ties: every edit resolves them by the perturbation.
        let points: Vec<[f64; 2]> = (0..n * n).map(|i| [(i % n) as f64, (i / n) as f64]).collect();
        let (mut cdt, ids) = DynamicCdt2::new(&points, &[]).unwrap();
        let corners: BTreeSet<u32> = [0, n - 1, n * n - n, n * n - 1].iter().map(|&i| ids[i]).collect();
        for f in removals {
            let live: Vec<u32> = live_vertices(&cdt).into_iter().filter(|v| !corners.contains(v)).collect();
            if live.is_empty() {
                break;
            }
            let v = live[((f * live.len() as f64) as usize).min(live.len() - 1)];
            cdt.remove_point(v).unwrap();
            cdt.validate().map_err(|e| TestCaseError::fail(format!("removing {v}: {e}")))?;
            // Put back every other one.
            if f < 0.5 {
                let w = cdt.insert_point(cdt.point(v)).unwrap();
                prop_assert!(cdt.is_vertex(w));
                cdt.validate().map_err(|e| TestCaseError::fail(format!("re-inserting {v}: {e}")))?;
            }
        }
    }
}

#[test]
fn refused_edits_leave_it_unchanged() {
    let points = [
        [0.0, 0.0],
        [2.0, 0.0],
        [2.0, 2.0],
        [0.0, 2.0],
        [1.0, 0.0],
        [0.5, 1.0],
        [1.5, 1.0],
    ];
    let (mut cdt, id) = DynamicCdt2::new(&points, &[[5, 6]]).unwrap();
    let before = snapshot(&cdt);
    assert_eq!(cdt.remove_point(id[0]), Err(EditError::HullCorner(id[0])));
    assert_eq!(cdt.remove_point(99), Err(EditError::NotAVertex(99)));
    assert!(matches!(
        cdt.insert_point([3.0, 1.0]),
        Err(EditError::OutsideHull(..))
    ));
    assert!(matches!(
        cdt.insert_point([f64::NAN, 1.0]),
        Err(EditError::BadCoordinate(..))
    ));
    // (1, 0) to (0, 2) passes through vertex 5 at (0.5, 1).
    assert_eq!(
        cdt.insert_segment(id[4], id[3]),
        Err(EditError::Obstructed(id[4], id[3]))
    );
    assert_eq!(snapshot(&cdt), before);
    assert_eq!(cdt.insert_segment(id[4], id[5]), Ok(()));
    let after_ok = snapshot(&cdt);
    let (a, b) = (id[4].min(id[5]), id[4].max(id[5]));
    assert!(constraints(&cdt).contains(&(a, b)));
    cdt.validate().unwrap();
    // The diagonal (2, 0) to (0, 2) crosses the constraint 5-6 at (1, 1).
    assert_eq!(
        cdt.insert_segment(id[1], id[3]),
        Err(EditError::Obstructed(id[1], id[3]))
    );
    assert_eq!(snapshot(&cdt), after_ok);
    assert!(!cdt.remove_segment(id[0], id[2]));
    // A hull vertex on a straight piece of the hull can go.
    cdt.remove_point(id[4]).unwrap();
    cdt.validate().unwrap();
    assert!(!cdt.is_vertex(id[4]));
    // Its constraint went with it.
    assert!(
        !constraints(&cdt)
            .iter()
            .any(|&(a, b)| a == id[4] || b == id[4])
    );
}
