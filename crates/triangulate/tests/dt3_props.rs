//! Property tests of `delaunay_3d` on random and degenerate inputs, checked with the library's
//! validator and independently by brute force in exact arithmetic. `PROPTEST_CASES` scales the
//! number of cases.

mod dt3_support;

use dt3_support::{all_coplanar, check_exact_delaunay, distinct, tetra_set};
use finer_triangulate::exact::exact_orient3d;
use finer_triangulate::{DelaunayMesh3, Error, Insertion3, Location3, delaunay_3d};
use proptest::prelude::*;

fn cases(default: u32) -> ProptestConfig {
    let n = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default);
    ProptestConfig::with_cases(n)
}

/// Small integer points: duplicates, collinear, coplanar and cospherical subsets galore.
fn lattice(max_len: usize) -> impl Strategy<Value = Vec<[f64; 3]>> {
    prop::collection::vec((-2i32..=2, -2i32..=2, -2i32..=2), 1..max_len).prop_map(|v| {
        v.into_iter()
            .map(|(x, y, z)| [x as f64, y as f64, z as f64])
            .collect()
    })
}

/// Points in general position.
fn floats(max_len: usize) -> impl Strategy<Value = Vec<[f64; 3]>> {
    prop::collection::vec((0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0), 4..max_len)
        .prop_map(|v| v.into_iter().map(|(x, y, z)| [x, y, z]).collect())
}

/// Points on the surface of the cube [0, 4]³ (many on hull facets and edges) and a few inside.
fn cube_surface(max_len: usize) -> impl Strategy<Value = Vec<[f64; 3]>> {
    prop::collection::vec((0u8..6, 0i32..=4, 0i32..=4, any::<bool>()), 4..max_len).prop_map(|v| {
        let mut pts: Vec<[f64; 3]> = vec![
            [0.0, 0.0, 0.0],
            [4.0, 4.0, 4.0],
            [4.0, 0.0, 0.0],
            [0.0, 4.0, 0.0],
            [0.0, 0.0, 4.0],
        ];
        for (face, s, t, inside) in v {
            let (s, t) = (s as f64, t as f64);
            let p = match face {
                0 => [0.0, s, t],
                1 => [4.0, s, t],
                2 => [s, 0.0, t],
                3 => [s, 4.0, t],
                4 => [s, t, 0.0],
                _ => [s, t, 4.0],
            };
            pts.push(if inside {
                [
                    p[0].clamp(1.0, 3.0),
                    p[1].clamp(1.0, 3.0),
                    p[2].clamp(1.0, 3.0),
                ]
            } else {
                p
            });
        }
        pts
    })
}

/// Integer points on the sphere |p|² = 9 or 25, with repeats: everything cospherical.
fn sphere_points(max_len: usize) -> impl Strategy<Value = Vec<[f64; 3]>> {
    let mut on_sphere = Vec::new();
    for r2 in [9, 25] {
        for x in -5i32..=5 {
            for y in -5i32..=5 {
                for z in -5i32..=5 {
                    if x * x + y * y + z * z == r2 {
                        on_sphere.push([x as f64, y as f64, z as f64]);
                    }
                }
            }
        }
    }
    prop::collection::vec(prop::sample::select(on_sphere), 4..max_len)
}

/// Checks everything about the result for `points`, including order independence.
fn check(points: &[[f64; 3]], shuffle_seed: u64) -> Result<(), TestCaseError> {
    match delaunay_3d(points) {
        Ok(t) => {
            t.validate()
                .map_err(|e| TestCaseError::fail(e.to_string()))?;
            check_exact_delaunay(&t);
            for (i, p) in points.iter().enumerate() {
                let r = t.representative(i as u32) as usize;
                prop_assert_eq!(&points[r], p);
            }
            prop_assert_eq!(t.duplicates().count(), points.len() - distinct(points));
            // Same tetrahedra for the same point set in another order.
            let mut shuffled = points.to_vec();
            let mut rng = dt3_support::Rng(shuffle_seed);
            for i in (1..shuffled.len()).rev() {
                let j = rng.below(i as u64 + 1) as usize;
                shuffled.swap(i, j);
            }
            let t2 = delaunay_3d(&shuffled).map_err(|e| TestCaseError::fail(e.to_string()))?;
            prop_assert_eq!(tetra_set(&t), tetra_set(&t2));
            // And the same when inserted one at a time into a DelaunayMesh3.
            let n0 = shuffled.len().min(6);
            if let Ok(mut m) = DelaunayMesh3::new(&shuffled[..n0]) {
                for p in &shuffled[n0..] {
                    m.insert(*p)
                        .map_err(|e| TestCaseError::fail(e.to_string()))?;
                }
                let t3 = m.to_triangulation();
                t3.validate()
                    .map_err(|e| TestCaseError::fail(e.to_string()))?;
                prop_assert_eq!(tetra_set(&t), tetra_set(&t3));
            }
        }
        Err(Error::TooFewPoints {
            distinct: d,
            dim: 3,
            needed: 4,
        }) => {
            prop_assert_eq!(d, distinct(points));
            prop_assert!(d < 4);
        }
        Err(Error::Degenerate {
            distinct: d,
            dim: 3,
            what,
        }) => {
            prop_assert!(d >= 4);
            prop_assert!(what == "plane" || what == "line");
            prop_assert!(all_coplanar(points));
        }
        Err(e) => return Err(TestCaseError::fail(format!("unexpected error {e}"))),
    }
    Ok(())
}

proptest! {
    #![proptest_config(cases(48))]

    #[test]
    fn lattice_points(points in lattice(26), seed in any::<u64>()) {
        check(&points, seed)?;
    }

    #[test]
    fn general_position(points in floats(30), seed in any::<u64>()) {
        check(&points, seed)?;
    }

    #[test]
    fn points_on_hull_facets_and_edges(points in cube_surface(30), seed in any::<u64>()) {
        check(&points, seed)?;
    }

    #[test]
    fn cospherical_points(points in sphere_points(30), seed in any::<u64>()) {
        check(&points, seed)?;
    }

    #[test]
    fn location_is_correct(points in floats(40), queries in prop::collection::vec((-0.5f64..1.5, -0.5f64..1.5, -0.5f64..1.5), 1..20), hint in any::<u32>()) {
        let t = delaunay_3d(&points).unwrap();
        let pts = t.points();
        let mut queries: Vec<[f64; 3]> = queries.into_iter().map(|(x, y, z)| [x, y, z]).collect();
        // Vertices, edge midpoints (exact halves are not always on the edge, but vertices are).
        queries.extend(points.iter().take(3).copied());
        for q in queries {
            let orient = |tet: u32, k: usize| {
                let mut s = t.tetrahedra()[tet as usize].map(|v| pts[v as usize]);
                s[k] = q;
                exact_orient3d(&s[0], &s[1], &s[2], &s[3])
            };
            match t.locate(q, hint) {
                Location3::Tetrahedron(tet) => prop_assert!((0..4).all(|k| orient(tet, k) == 1)),
                Location3::Facet { tetrahedron, facet } => {
                    prop_assert!((0..4).all(|k| orient(tetrahedron, k) == i8::from(k != facet as usize)));
                }
                Location3::Edge { tetrahedron, edge } => {
                    prop_assert!((0..4).all(|k| orient(tetrahedron, k) == i8::from(edge.contains(&(k as u8)))));
                }
                Location3::Vertex { vertex, tetrahedron } => {
                    prop_assert_eq!(pts[vertex as usize], q);
                    prop_assert!(t.tetrahedra()[tetrahedron as usize].contains(&vertex));
                }
                Location3::Outside { tetrahedron, facet } => {
                    prop_assert_eq!(t.neighbors()[tetrahedron as usize][facet as usize], finer_triangulate::NO_NEIGHBOR);
                    prop_assert_eq!(orient(tetrahedron, facet as usize), -1);
                }
            }
        }
    }

    #[test]
    fn incremental_mesh_reports_what_it_did(points in lattice(20), extra in lattice(20)) {
        let Ok(mut m) = DelaunayMesh3::new(&points) else { return Ok(()) };
        for p in extra {
            let before = m.points().len();
            match m.insert(p).unwrap() {
                Insertion3::Vertex(v) => {
                    prop_assert_eq!(v as usize, before);
                    prop_assert_eq!(m.points()[v as usize], p);
                    let created: Vec<u32> = m.created().collect();
                    prop_assert!(!created.is_empty());
                    for &c in &created {
                        prop_assert!(m.tetrahedron(c).unwrap().contains(&v));
                    }
                    let vt = m.vertex_tetrahedron(v).unwrap();
                    prop_assert!(m.tetrahedron(vt).unwrap().contains(&v));
                }
                Insertion3::Duplicate(v) => {
                    prop_assert_eq!(m.points().len(), before);
                    prop_assert_eq!(m.points()[v as usize], p);
                    prop_assert_eq!(m.created().count(), 0);
                }
            }
            // Neighbours are symmetric in mesh ids.
            for (t, _) in m.tetrahedra() {
                for nb in m.neighbors(t).unwrap() {
                    if nb != finer_triangulate::NO_NEIGHBOR {
                        prop_assert!(m.neighbors(nb).unwrap().contains(&t));
                    }
                }
            }
            prop_assert_eq!(m.tetrahedra().count(), m.tetrahedron_count());
        }
        m.validate().map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(m.hull_facet_count(), m.to_triangulation().hull().len());
    }
}

/// Removes vertices of `DelaunayMesh3::new(points)` in an order drawn from `seed`, checking
/// after each removal that the mesh is valid and equals `delaunay_3d` of the points left; a
/// removal may be refused only when the vertices left around it are coplanar.
#[allow(clippy::unwrap_used)]
fn check_removal(points: &[[f64; 3]], seed: u64) -> Result<(), TestCaseError> {
    let Ok(mut m) = DelaunayMesh3::new(points) else {
        return Ok(());
    };
    let mut alive: Vec<bool> = (0..points.len() as u32)
        .map(|i| m.representative(i) == i)
        .collect();
    let mut order: Vec<u32> = (0..points.len() as u32)
        .filter(|&i| alive[i as usize])
        .collect();
    let mut r = seed | 1;
    for i in (1..order.len()).rev() {
        r ^= r << 13;
        r ^= r >> 7;
        r ^= r << 17;
        order.swap(i, (r % (i as u64 + 1)) as usize);
    }
    for v in order {
        match m.remove(v) {
            Ok(()) => {
                alive[v as usize] = false;
                prop_assert!(m.vertex_tetrahedron(v).is_none());
                for c in m.created() {
                    prop_assert!(!m.tetrahedron(c).unwrap().contains(&v));
                }
                let again = matches!(m.remove(v), Err(Error::NotAVertex { .. }));
                prop_assert!(again);
            }
            Err(Error::CannotRemove { .. }) => {
                // Allowed only when the points left would span no volume.
                let rest: Vec<[f64; 3]> = points
                    .iter()
                    .zip(&alive)
                    .enumerate()
                    .filter(|&(i, (_, &a))| a && i as u32 != v)
                    .map(|(_, (p, _))| *p)
                    .collect();
                prop_assert!(all_coplanar(&rest), "removing {} refused", v);
                continue;
            }
            Err(e) => return Err(TestCaseError::fail(format!("remove {v}: {e}"))),
        }
        let left: Vec<[f64; 3]> = points
            .iter()
            .zip(&alive)
            .filter(|&(_, &a)| a)
            .map(|(p, _)| *p)
            .collect();
        let t = m.to_triangulation();
        t.validate()
            .map_err(|e| TestCaseError::fail(format!("after removing {v}: {e}")))?;
        let fresh = delaunay_3d(&left).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(tetra_set(&t), tetra_set(&fresh), "after removing {}", v);
        prop_assert_eq!(m.hull_facet_count(), fresh.hull().len());
    }
    Ok(())
}

proptest! {
    #![proptest_config(cases(48))]

    /// `DelaunayMesh3::remove` leaves the Delaunay tetrahedralization of the points left, on
    /// degenerate lattices (duplicates, cospherical and coplanar sets), points in general
    /// position and cube surfaces (hull vertices on facets and edges).
    #[test]
    fn removal_leaves_the_delaunay_tetrahedralization_of_the_rest(
        lattice_points in lattice(24),
        float_points in floats(40),
        surface_points in cube_surface(30),
        seed in any::<u64>(),
    ) {
        check_removal(&lattice_points, seed)?;
        check_removal(&float_points, seed)?;
        check_removal(&surface_points, seed)?;
    }
}

/// Inserts `extra` and removes every third original vertex while recording, then checks the
/// record: the tetrahedra after the edits are exactly those before at ids the record does not
/// list, plus those now at listed ids.
#[allow(clippy::unwrap_used)]
fn check_edit_record(points: &[[f64; 3]], extra: &[[f64; 3]]) -> Result<(), TestCaseError> {
    let Ok(mut m) = DelaunayMesh3::new(points) else {
        return Ok(());
    };
    let before: Vec<(u32, [u32; 4])> = m.tetrahedra().collect();
    m.record_edits();
    for (i, p) in extra.iter().enumerate() {
        m.insert(*p).unwrap();
        let v = (3 * i) as u32;
        if (v as usize) < points.len() && m.representative(v) == v {
            match m.remove(v) {
                Ok(()) | Err(Error::CannotRemove { .. }) => {}
                Err(e) => return Err(TestCaseError::fail(format!("remove {v}: {e}"))),
            }
        }
    }
    let edits = m.take_edits();
    prop_assert!(edits.windows(2).all(|w| w[0] < w[1]));
    let listed = |t: &u32| edits.binary_search(t).is_ok();
    let mut expected: Vec<(u32, [u32; 4])> =
        before.into_iter().filter(|(t, _)| !listed(t)).collect();
    expected.extend(edits.iter().filter_map(|&t| Some((t, m.tetrahedron(t)?))));
    expected.sort_unstable();
    let after: Vec<(u32, [u32; 4])> = m.tetrahedra().collect();
    prop_assert_eq!(expected, after);
    // Recording stopped: another edit is not listed.
    m.insert([0.25, 0.5, 0.75]).unwrap();
    prop_assert!(m.take_edits().is_empty());
    Ok(())
}

proptest! {
    #![proptest_config(cases(48))]

    /// `DelaunayMesh3::take_edits` lists every tetrahedron id that insertions and removals
    /// changed.
    #[test]
    fn the_edit_record_lists_every_changed_tetrahedron(
        lattice_points in lattice(24),
        float_points in floats(40),
        extra in floats(12),
    ) {
        check_edit_record(&lattice_points, &extra)?;
        check_edit_record(&float_points, &extra)?;
    }
}

/// Removes the vertices of `DelaunayMesh3::new(points)` picked by `pick` at once, checking
/// that the mesh is then valid and equals `delaunay_3d` of the points left. A batch may be
/// refused only as `CannotRemove`, leaving the mesh as it was; `must` says it may not.
#[allow(clippy::unwrap_used)]
fn check_batch_removal(
    points: &[[f64; 3]],
    pick: &[bool],
    must: bool,
) -> Result<bool, TestCaseError> {
    let Ok(mut m) = DelaunayMesh3::new(points) else {
        return Ok(false);
    };
    let chosen: Vec<u32> = (0..points.len() as u32)
        .filter(|&i| m.representative(i) == i && pick.get(i as usize) == Some(&true))
        .collect();
    let left: Vec<[f64; 3]> = (0..points.len() as u32)
        .filter(|&i| m.representative(i) == i && !chosen.contains(&i))
        .map(|i| points[i as usize])
        .collect();
    if chosen.is_empty() || left.len() < 4 || all_coplanar(&left) {
        return Ok(false);
    }
    let before = tetra_set(&m.to_triangulation());
    match m.remove_all(&chosen) {
        Ok(()) => {
            let t = m.to_triangulation();
            t.validate()
                .map_err(|e| TestCaseError::fail(format!("after removing {chosen:?}: {e}")))?;
            let fresh = delaunay_3d(&left).map_err(|e| TestCaseError::fail(e.to_string()))?;
            prop_assert_eq!(
                tetra_set(&t),
                tetra_set(&fresh),
                "after removing {:?}",
                chosen
            );
            for &v in &chosen {
                prop_assert!(m.vertex_tetrahedron(v).is_none());
            }
            Ok(true)
        }
        Err(Error::CannotRemove { .. }) if !must => {
            prop_assert_eq!(tetra_set(&m.to_triangulation()), before);
            Ok(false)
        }
        Err(e) => Err(TestCaseError::fail(format!("remove {chosen:?}: {e}"))),
    }
}

proptest! {
    #![proptest_config(cases(48))]

    /// `DelaunayMesh3::remove_all` leaves the Delaunay tetrahedralization of the points left:
    /// always in general position, and on degenerate lattices and cube surfaces unless it
    /// refuses (and then changes nothing).
    #[test]
    fn removing_many_at_once_leaves_the_delaunay_tetrahedralization_of_the_rest(
        lattice_points in lattice(24),
        float_points in floats(40),
        surface_points in cube_surface(30),
        pick in prop::collection::vec(any::<bool>(), 40),
    ) {
        check_batch_removal(&float_points, &pick, true)?;
        check_batch_removal(&lattice_points, &pick, false)?;
        check_batch_removal(&surface_points, &pick, false)?;
    }
}
