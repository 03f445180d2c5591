//! The paper's lemmas and theorems as property tests (issue 5, "what must be shown"), on random
//! scenes and random collision-free paths, against oracles computed from geometry alone
//! (`oracle/mod.rs`): the cut-ray word for 2D homotopy, box geometry for 3D, and a grid search
//! over disc-centre positions for path existence.
//!
//! Case counts: `PROPTEST_CASES=N` runs `N` cases of each 2D property and `N / 4` (at least 2)
//! of each 3D one; without it the defaults keep this file well under a minute in the dev profile.
//! The seed is fixed (`PROPTEST_RNG_SEED=N` picks another), so every run checks the same cases.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod oracle;

use finer_jointcover::scene::Scene;
use finer_jointcover::{DecomposeOptions, JointCover, bundled, decompose};
use finer_pathclass::{Classifier, PathClass, StateComputer, path_may_exist};
use finer_robot_topology::{PlanarBase, TopologyOptions, disc_robot, planar_chain, point_robot};
use oracle::{Box3, Convex, FreeGrid, P2, Rng, Scene2, Scene3};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

fn cases(default: u32, divisor: u32) -> ProptestConfig {
    let n = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse::<u32>().ok())
        .map_or(default, |n| (n / divisor).max(2));
    ProptestConfig {
        cases: n,
        failure_persistence: None,
        // Fixed seed: every run checks the same cases (set PROPTEST_RNG_SEED to vary them).
        rng_seed: std::env::var("PROPTEST_RNG_SEED")
            .ok()
            .and_then(|s| s.parse().ok())
            .map_or(RngSeed::Fixed(0x6669_6e65_7235), RngSeed::Fixed),
        ..ProptestConfig::default()
    }
}

fn cover_of(json: &str) -> JointCover {
    let scene = Scene::from_json_str(json, None).unwrap_or_else(|e| panic!("{e}\n{json}"));
    decompose(&scene, &DecomposeOptions::default()).unwrap_or_else(|e| panic!("{e}\n{json}"))
}

fn classify(classifier: &Classifier<'_>, path: &[Vec<f64>], json: &str) -> PathClass {
    classifier
        .classify(path)
        .unwrap_or_else(|e| panic!("{e}\npath {path:?}\nscene {json}"))
}

/// A random 2D scene, its cover, a start and goal, and `n + 2` random collision-free paths
/// between them: grid routes through random intermediate points (so they wind around
/// obstacles), and the first route with two random spurs (homotopic to it).
struct Case2 {
    scene: Scene2,
    json: String,
    paths: Vec<Vec<Vec<f64>>>,
}

fn case2(seed: u64, n: usize) -> Option<Case2> {
    let mut rng = Rng::new(seed);
    let scene = random_scene(&mut rng);
    let grid = FreeGrid::new(&scene, 0.3, 0.05, &mut rng);
    let comp = grid.largest_component();
    if comp.len() < 2 {
        return None;
    }
    let a = comp[rng.below(comp.len())];
    let b = comp[rng.below(comp.len())];
    let routes: Vec<Vec<usize>> = (0..n)
        .map(|_| grid.random_route(a, b, 3, &mut rng))
        .collect();
    let mut paths: Vec<Vec<Vec<f64>>> = routes.iter().map(|r| grid.waypoints(r)).collect();
    // Two more, homotopic to the first by construction: it with a spur out and back.
    for _ in 0..2 {
        paths.push(grid.waypoints(&grid.with_spur(&routes[0], &mut rng)));
    }
    for p in &paths {
        assert!(
            scene.path_clear(p, 0.049),
            "generated path is not clear: {p:?}"
        );
    }
    let json = scene.to_json("{\"kind\": \"point\"}", &[]);
    Some(Case2 { scene, json, paths })
}

fn random_scene(rng: &mut Rng) -> Scene2 {
    let gap = rng.range(0.35, 0.8);
    oracle::random_scene2(rng, gap)
}

/// Theorem `theorem:diff_path_rep` (different homotopy ⇒ different class) and Lemma
/// `lemma:point_finer` in 2D (same class ⇔ same homotopy), for a point robot; and the crate's
/// homotopy key (the class word mapped through `S_W`) agrees with the cut-ray oracle.
fn check_2d_homotopy(seed: u64) {
    let Some(case) = case2(seed, 5) else {
        return;
    };
    let cover = cover_of(&case.json);
    let robot = point_robot(2).unwrap();
    let classifier = Classifier::new(&cover, &robot);
    let anchors = case.scene.anchors();
    let classes: Vec<PathClass> = case
        .paths
        .iter()
        .map(|p| classify(&classifier, p, &case.json))
        .collect();
    for i in 0..case.paths.len() {
        for j in 0..i {
            let same = oracle::homotopic(&anchors, &case.paths[i], &case.paths[j]);
            let context = || {
                format!(
                    "paths {i} and {j}: oracle words {:?} / {:?}\np{i} = {:?}\np{j} = {:?}\nscene {}",
                    oracle::path_word(&anchors, &case.paths[i]),
                    oracle::path_word(&anchors, &case.paths[j]),
                    case.paths[i],
                    case.paths[j],
                    case.json
                )
            };
            if !same {
                assert_ne!(
                    classes[i].class,
                    classes[j].class,
                    "Theorem 1: different homotopy, same class; {}",
                    context()
                );
            } else {
                assert_eq!(
                    classes[i].class,
                    classes[j].class,
                    "Lemma 3: same homotopy, different class; {}",
                    context()
                );
            }
            assert_eq!(
                same,
                classes[i].homotopy == classes[j].homotopy,
                "homotopy key disagrees with the oracle; {}",
                context()
            );
            assert_eq!(
                classes[i].homotopy == classes[j].homotopy,
                classes[i].homotopy_string == classes[j].homotopy_string
            );
        }
    }
}

proptest! {
    #![proptest_config(cases(24, 1))]

    #[test]
    fn theorem_1_and_lemma_3_in_2d(seed in any::<u64>()) {
        check_2d_homotopy(seed);
    }
}

/// Random 3D polylines from `s` to `g` through up to three random free points.
fn random_paths3(
    scene: &Scene3,
    s: &[f64],
    g: &[f64],
    n: usize,
    rng: &mut Rng,
) -> Vec<Vec<Vec<f64>>> {
    let mut out = Vec::new();
    let mut tries = 0;
    while out.len() < n && tries < 2000 {
        tries += 1;
        let mut p = vec![s.to_vec()];
        for _ in 0..rng.below(4) {
            p.push(
                (0..3)
                    .map(|k| rng.range(0.2, scene.size[k] - 0.2))
                    .collect(),
            );
        }
        p.push(g.to_vec());
        if scene.path_clear(&p, 0.05) {
            out.push(p);
        }
    }
    out
}

/// One box on the floor or floating, with room around it, and the paths left of it, right of
/// it, over it (and under it when it floats), plus random paths.
fn check_3d_box(seed: u64) {
    let mut rng = Rng::new(seed);
    let size = [
        rng.range(9.0, 12.0),
        rng.range(6.0, 8.0),
        rng.range(3.5, 5.0),
    ];
    let floating = rng.chance(0.5);
    let x0 = rng.range(3.0, size[0] - 5.0);
    let x1 = x0 + rng.range(1.0, 2.0);
    let y0 = rng.range(1.6, 2.4);
    let y1 = size[1] - rng.range(1.6, 2.4);
    let (z0, z1) = if floating {
        (rng.range(0.8, 1.3), rng.range(2.0, size[2] - 1.0))
    } else {
        (0.0, rng.range(1.0, size[2] - 1.0))
    };
    let b = Box3 {
        min: [x0, y0, z0],
        max: [x1, y1, z1],
    };
    let scene = Scene3 {
        size,
        boxes: vec![b],
    };
    let json = scene.to_json();
    let ym = 0.5 * (y0 + y1);
    let zs = if floating {
        0.5 * (z0 + z1)
    } else {
        rng.range(0.3, z1 - 0.2)
    };
    let s = vec![rng.range(0.5, x0 - 1.0), ym + rng.range(-0.5, 0.5), zs];
    let g = vec![
        rng.range(x1 + 1.0, size[0] - 0.5),
        ym + rng.range(-0.5, 0.5),
        zs,
    ];
    let around = |y: f64, z: f64| {
        vec![
            s.clone(),
            vec![x0 - 0.6, y, z],
            vec![x1 + 0.6, y, z],
            g.clone(),
        ]
    };
    let mut named = vec![
        ("left", around(0.5 * y0, zs)),
        ("right", around(0.5 * (y1 + size[1]), zs)),
        ("over", around(ym, 0.5 * (z1 + size[2]))),
    ];
    if floating {
        named.push(("under", around(ym, 0.5 * z0)));
    }
    for (name, p) in &named {
        assert!(scene.path_clear(p, 0.05), "{name} is not clear: {p:?}");
    }
    let cover = cover_of(&json);
    let robot = point_robot(3).unwrap();
    let classifier = Classifier::new(&cover, &robot);
    let classes: Vec<PathClass> = named
        .iter()
        .map(|(_, p)| classify(&classifier, p, &json))
        .collect();
    for i in 0..named.len() {
        for j in 0..i {
            assert_ne!(
                classes[i].class, classes[j].class,
                "{} and {} should be different classes\nscene {json}",
                named[i].0, named[j].0
            );
        }
    }
    // No topological holes: every path from s to g is homotopic.
    let random = random_paths3(&scene, &s, &g, 4, &mut rng);
    for (k, p) in random.iter().enumerate() {
        let c = classify(&classifier, p, &json);
        assert_eq!(
            c.homotopy, classes[0].homotopy,
            "random path {k} {p:?} is not homotopic to \"left\"\nscene {json}"
        );
    }
    for (i, c) in classes.iter().enumerate() {
        assert_eq!(
            c.homotopy, classes[0].homotopy,
            "{} is not homotopic to left\nscene {json}",
            named[i].0
        );
    }
}

proptest! {
    #![proptest_config(cases(4, 4))]

    /// In 3D scenes without topological holes classes are strictly finer than homotopy
    /// (Lemma 8, Theorem `theorem:config_finer`).
    #[test]
    fn classes_finer_than_homotopy_in_3d(seed in any::<u64>()) {
        check_3d_box(seed);
    }
}

/// Theorem `theorem:diff_path_rep` where 3D free space has a hole: a pillar spanning floor to
/// ceiling (with a platform on its east side when `platform`) in a 10 × 8 × 4 room, covered at
/// `resolution`. A route passing it on the south and one passing it on the north are not
/// homotopic; a second southern route, climbing and dropping on the way, is homotopic to the
/// first. This failed (all three homotopic) while portals were joined across edges on obstacle
/// surfaces: a portal on both sides of a pillar edge let the loop around the pillar cross it in
/// and back out.
fn check_pillar_sides(pillar: [f64; 4], platform: bool, z: f64, resolution: Option<f64>) {
    let [cx, cy, hx, hy] = pillar;
    let mut boxes = vec![Box3 {
        min: [cx - hx, cy - hy, 0.0],
        max: [cx + hx, cy + hy, 4.0],
    }];
    if platform {
        boxes.push(Box3 {
            min: [cx + hx, cy - 0.3, 1.4],
            max: [cx + hx + 1.0, cy + 0.3, 1.8],
        });
    }
    let scene = Scene3 {
        size: [10.0, 8.0, 4.0],
        boxes,
    };
    let json = scene.to_json();
    let (s, g) = (vec![1.0, cy, z], vec![9.0, cy, z]);
    let (west, east) = (cx - hx - 0.5, cx + hx + 1.5);
    let south = vec![s.clone(), vec![west, 0.8, z], vec![east, 0.8, z], g.clone()];
    let north = vec![s.clone(), vec![west, 7.2, z], vec![east, 7.2, z], g.clone()];
    let south_2 = vec![
        s.clone(),
        vec![west, 0.6, 3.7],
        vec![east, 0.6, 0.2],
        g.clone(),
    ];
    for p in [&south, &north, &south_2] {
        assert!(
            scene.path_clear(p, 0.05),
            "{p:?} is not clear\nscene {json}"
        );
    }
    let parsed = Scene::from_json_str(&json, None).unwrap_or_else(|e| panic!("{e}\n{json}"));
    let cover = decompose(&parsed, &DecomposeOptions { resolution })
        .unwrap_or_else(|e| panic!("{e}\n{json}"));
    let robot = point_robot(3).unwrap();
    let classifier = Classifier::new(&cover, &robot);
    let [a, b, a_2] = [&south, &north, &south_2].map(|p| classify(&classifier, p, &json));
    assert_ne!(
        a.homotopy, b.homotopy,
        "south and north of the pillar are homotopic at h = {}\nscene {json}",
        cover.resolution
    );
    assert_eq!(
        a.homotopy, a_2.homotopy,
        "two southern routes are not homotopic at h = {}\nscene {json}",
        cover.resolution
    );
}

/// The cases of [`check_pillar_sides`] that failed before portals stopped joining across
/// obstacle edges (found by a sweep of 40 random pillars at the default `h` and `h = 0.25`).
#[test]
fn routes_either_side_of_a_floor_to_ceiling_pillar_are_not_homotopic() {
    for (pillar, platform, z) in [
        (
            [
                4.301015559762102,
                5.186410309865928,
                0.23492517783640895,
                0.20332382963104678,
            ],
            false,
            2.8083208952038055,
        ),
        (
            [
                6.464974422258392,
                4.794723433527814,
                0.9650990736744713,
                0.24452052252457765,
            ],
            true,
            2.065282035929457,
        ),
        (
            [
                4.146736331172045,
                4.0743309339158325,
                0.5489318869986057,
                0.3234380426616812,
            ],
            false,
            0.3346089717718079,
        ),
    ] {
        check_pillar_sides(pillar, platform, z, Some(0.25));
    }
}

proptest! {
    #![proptest_config(cases(4, 4))]

    /// [`check_pillar_sides`] on random pillars at the default resolution and at fixed ones.
    #[test]
    fn routes_either_side_of_a_random_pillar_are_not_homotopic(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let pillar = [
            rng.range(3.0, 7.0),
            rng.range(2.5, 5.5),
            rng.range(0.2, 1.0),
            rng.range(0.2, 1.0),
        ];
        let platform = rng.chance(0.5);
        let z = rng.range(0.3, 3.7);
        let resolution = [None, Some(0.2), Some(0.25), Some(0.3)][rng.below(4)];
        check_pillar_sides(pillar, platform, z, resolution);
    }
}

/// The paper's Figure 1 (`two-pillars-3d`): seven routes east of the tall pillar — under and
/// over platform-a, between the platforms, under and over platform-b, over the short pillar, and
/// around it — are homotopic but fall into at least five classes; a route west of the tall
/// pillar (which spans floor to ceiling) is not homotopic to them.
#[test]
fn two_pillars_at_least_five_classes() {
    let scene = bundled::load("two-pillars-3d").unwrap().unwrap();
    let cover = decompose(&scene, &DecomposeOptions::default()).unwrap();
    let robot = point_robot(3).unwrap();
    let classifier = Classifier::new(&cover, &robot);
    let s = vec![1.0, 1.3, 1.0];
    let g = vec![9.1, 6.6, 1.2];
    let route = |x: f64, z: f64| vec![s.clone(), vec![x, 2.5, z], vec![x, 5.3, z], g.clone()];
    let east = [
        route(4.5, 0.7),
        route(4.5, 2.5),
        route(5.5, 1.0),
        route(6.5, 1.0),
        route(6.5, 3.3),
        route(7.6, 3.4),
        route(9.0, 1.0),
    ];
    let west = route(2.0, 1.0);
    // Geometry check, independent of the cover: the scene's boxes.
    let boxes = [
        Box3 {
            min: [2.9, 3.1, 0.0],
            max: [3.8, 4.2, 4.0],
        },
        Box3 {
            min: [7.2, 3.6, 0.0],
            max: [8.1, 4.7, 2.9],
        },
        Box3 {
            min: [3.8, 3.3, 1.4],
            max: [5.1, 4.1, 1.75],
        },
        Box3 {
            min: [5.9, 3.8, 2.3],
            max: [7.2, 4.6, 2.6],
        },
    ];
    let geometry = Scene3 {
        size: [10.0, 8.0, 4.0],
        boxes: boxes.to_vec(),
    };
    for p in east.iter().chain([&west]) {
        assert!(geometry.path_clear(p, 0.1), "{p:?}");
    }
    let classes: Vec<PathClass> = east
        .iter()
        .map(|p| classifier.classify(p).unwrap())
        .collect();
    let mut keys: Vec<&str> = classes.iter().map(|c| c.class.as_str()).collect();
    keys.sort_unstable();
    keys.dedup();
    assert!(keys.len() >= 5, "only {} classes: {keys:?}", keys.len());
    // Oracle: only the tall pillar spans floor to ceiling, so the projection's cut-ray word
    // around it decides homotopy.
    let anchors: Vec<P2> = vec![[3.35, 3.65]];
    for (i, c) in classes.iter().enumerate() {
        assert!(oracle::homotopic(&anchors, &east[i], &east[0]));
        assert_eq!(
            c.homotopy, classes[0].homotopy,
            "route {i} not homotopic to route 0"
        );
    }
    let w = classifier.classify(&west).unwrap();
    assert!(!oracle::homotopic(&anchors, &west, &east[0]));
    assert_ne!(w.homotopy, classes[0].homotopy);
    assert!(!keys.contains(&w.class.as_str()));
}

/// Distance from `p` to the boundary of triangle `t` (`p` inside it).
fn distance_to_triangle_boundary(p: P2, t: [P2; 3]) -> f64 {
    (0..3)
        .map(|i| oracle::point_segment(p, t[i], t[(i + 1) % 3]))
        .fold(f64::INFINITY, f64::min)
}

fn cell_triangle(cover: &JointCover, p: &[f64]) -> [P2; 3] {
    let at = cover.locate(p, 0).unwrap();
    let v = cover.mesh.vertices(at.cell);
    let pt = |i: usize| {
        let q = cover.mesh.points[v[i] as usize];
        [q[0], q[1]]
    };
    [pt(0), pt(1), pt(2)]
}

/// Lemma 4 for point and disc robots: a configuration's state (its region) is kept by every
/// perturbation smaller than its distance to the boundary of its cell.
fn check_lemma_4_point(seed: u64) {
    let mut rng = Rng::new(seed);
    let scene = random_scene(&mut rng);
    let json = scene.to_json("{\"kind\": \"point\"}", &[]);
    let cover = cover_of(&json);
    let point = point_robot(2).unwrap();
    let disc = disc_robot(2, rng.range(0.05, 0.3)).unwrap();
    for robot in [&point, &disc] {
        let mut computer = StateComputer::new(&cover, robot);
        for _ in 0..20 {
            let p = [
                rng.range(0.01, scene.size[0] - 0.01),
                rng.range(0.01, scene.size[1] - 0.01),
            ];
            if scene.clearance(p) <= 1e-6 || scene.obstacles.iter().any(|o| o.contains(p)) {
                continue;
            }
            let state = computer
                .state(&p)
                .unwrap_or_else(|e| panic!("{e} at {p:?}\n{json}"));
            let d = distance_to_triangle_boundary(p, cell_triangle(&cover, &p));
            for _ in 0..5 {
                let a = rng.range(0.0, std::f64::consts::TAU);
                let r = 0.99 * d * rng.unit();
                let q = [p[0] + r * a.cos(), p[1] + r * a.sin()];
                let s = computer
                    .state(&q)
                    .unwrap_or_else(|e| panic!("{e} at {q:?}\n{json}"));
                assert_eq!(
                    s, state,
                    "perturbing {p:?} to {q:?} changed the state\n{json}"
                );
            }
        }
    }
}

/// Lemma 4 for a planar chain: perturb the configuration until every key point moves less than
/// its distance to its cell's boundary and every link less than its distance to the nearest
/// mesh vertex — then the cells each link passes are unchanged, so the state must be too.
fn check_lemma_4_chain(seed: u64) {
    let mut rng = Rng::new(seed);
    let scene = random_scene(&mut rng);
    let json = scene.to_json("{\"kind\": \"point\"}", &[]);
    let cover = cover_of(&json);
    let robot = planar_chain(
        PlanarBase::Free,
        &[
            rng.range(0.4, 1.2),
            rng.range(0.4, 1.2),
            rng.range(0.4, 1.2),
        ],
        0.05,
        None,
        &TopologyOptions::default(),
    )
    .unwrap();
    let mut computer = StateComputer::new(&cover, &robot);
    let mut tested = 0;
    let mut tries = 0;
    for _ in 0..200 {
        if tested >= 5 {
            break;
        }
        tries += 1;
        let q: Vec<f64> = vec![
            rng.range(0.0, scene.size[0]),
            rng.range(0.0, scene.size[1]),
            rng.range(-3.1, 3.1),
            rng.range(-2.5, 2.5),
            rng.range(-2.5, 2.5),
        ];
        let Ok(state) = computer.state(&q) else {
            continue;
        };
        let pos: Vec<P2> = computer.positions().iter().map(|p| [p[0], p[1]]).collect();
        // Independent check that the body is free (the crate accepted it).
        if pos.iter().any(|&p| scene.clearance(p) <= 1e-6) {
            continue;
        }
        tested += 1;
        let mut bound = f64::INFINITY;
        for &p in &pos {
            bound = bound.min(distance_to_triangle_boundary(p, cell_triangle(&cover, &p)));
        }
        for chain in robot.chains() {
            let k = &chain.key_points;
            let segs = if chain.closed {
                k.len()
            } else {
                k.len().saturating_sub(1)
            };
            for s in 0..segs {
                let (a, b) = (pos[k[s]], pos[k[(s + 1) % k.len()]]);
                for v in &cover.mesh.points {
                    bound = bound.min(oracle::point_segment([v[0], v[1]], a, b));
                }
            }
        }
        let mut scale = 0.1;
        for _ in 0..60 {
            let dq: Vec<f64> = (0..q.len()).map(|_| rng.range(-1.0, 1.0) * scale).collect();
            let q2: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a + b).collect();
            let pos2 = robot.positions_vec(&q2).unwrap();
            let moved = pos
                .iter()
                .zip(&pos2)
                .map(|(a, b)| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt())
                .fold(0.0, f64::max);
            if moved < 0.99 * bound {
                let s2 = computer
                    .state(&q2)
                    .unwrap_or_else(|e| panic!("{e} at {q2:?}\n{json}"));
                assert_eq!(
                    s2, state,
                    "perturbing {q:?} to {q2:?} (moved {moved}, bound {bound}) changed the state\n{json}"
                );
                break;
            }
            scale *= 0.5;
        }
    }
    assert!(
        tested > 0,
        "no free chain configuration in {tries} tries\n{json}"
    );
}

proptest! {
    #![proptest_config(cases(12, 1))]

    #[test]
    fn lemma_4_point_and_disc(seed in any::<u64>()) {
        check_lemma_4_point(seed);
    }

    #[test]
    fn lemma_4_planar_chain(seed in any::<u64>()) {
        check_lemma_4_chain(seed);
    }
}

/// Soundness of "no path" (SPEC section 3): whenever the grid oracle finds a route for the
/// disc's centre keeping the radius from everything, `path_may_exist` must say a path may exist.
fn check_solvable(seed: u64) {
    let mut rng = Rng::new(seed);
    let scene = random_scene(&mut rng);
    let r = rng.range(0.05, 0.45);
    let grid = FreeGrid::new(&scene, 0.15, r, &mut rng);
    let comp = grid.largest_component();
    if comp.len() < 2 {
        return;
    }
    let json = scene.to_json(&format!("{{\"kind\": \"disc\", \"radius\": {r:?}}}"), &[]);
    let cover = cover_of(&json);
    for _ in 0..4 {
        let a = grid.nodes[comp[rng.below(comp.len())]];
        let b = grid.nodes[comp[rng.below(comp.len())]];
        let e = path_may_exist(&cover, &a, &b, r).unwrap();
        assert!(
            e.possible,
            "\"no path\" for radius {r} from {a:?} to {b:?}, but the grid oracle has one\ncut {:?}\n{json}",
            e.cut
        );
    }
}

/// A wall across the room with one gap narrower than the disc: "no path", with a certificate of
/// portals narrower than the diameter. The same wall with a wide gap: a path (grid oracle).
fn check_narrow_gap(seed: u64) {
    let mut rng = Rng::new(seed);
    let size = [rng.range(8.0, 12.0), rng.range(5.0, 8.0)];
    let r = rng.range(0.1, 0.4);
    let x0 = rng.range(0.35 * size[0], 0.55 * size[0]);
    let t = rng.range(0.2, 1.5);
    let yc = rng.range(1.5, size[1] - 1.5);
    let walls = ["split", "single"][rng.below(2)];
    for (gap, expect) in [
        (2.0 * r * rng.range(0.2, 0.9), false),
        (2.0 * r + rng.range(0.3, 0.8), true),
    ] {
        let mut obstacles = vec![
            Convex::rect([x0, 0.0], [x0 + t, yc - gap / 2.0]),
            Convex::rect([x0, yc + gap / 2.0], [x0 + t, size[1]]),
        ];
        // A few obstacles elsewhere, clear of the wall.
        for _ in 0..rng.below(3) {
            let left = rng.chance(0.5);
            let cx = if left {
                rng.range(1.0, x0 - 1.5)
            } else {
                rng.range(x0 + t + 1.5, size[0] - 1.0)
            };
            let cy = rng.range(1.0, size[1] - 1.0);
            let o = oracle::random_convex(&mut rng, [cx - 0.4, cy - 0.4], [cx + 0.4, cy + 0.4]);
            if obstacles
                .iter()
                .all(|x| x.distance(o.interior_point()) > 1.0)
            {
                obstacles.push(o);
            }
        }
        let scene = Scene2 {
            size,
            walls,
            obstacles,
        };
        let grid = FreeGrid::new(&scene, 0.1, r, &mut rng);
        let pick = |rng: &mut Rng, left: bool| -> P2 {
            loop {
                let p = [
                    if left {
                        rng.range(0.3, x0 - 0.3)
                    } else {
                        rng.range(x0 + t + 0.3, size[0] - 0.3)
                    },
                    rng.range(0.3, size[1] - 0.3),
                ];
                if scene.clearance(p) > r {
                    return p;
                }
            }
        };
        let a = pick(&mut rng, true);
        let b = pick(&mut rng, false);
        let json = scene.to_json(&format!("{{\"kind\": \"disc\", \"radius\": {r:?}}}"), &[]);
        let cover = cover_of(&json);
        let e = path_may_exist(&cover, &a, &b, r).unwrap();
        if expect {
            // Solvable: check with the grid oracle that the wide gap really lets the disc through.
            let near = |p: P2| {
                (0..grid.nodes.len())
                    .filter(|&i| scene.segment_clear(p, grid.nodes[i], r))
                    .map(|i| grid.component[i])
                    .collect::<Vec<_>>()
            };
            let (ca, cb) = (near(a), near(b));
            if ca.iter().any(|c| cb.contains(c)) {
                assert!(
                    e.possible,
                    "wide gap {gap}, radius {r}: \"no path\"\n{json}"
                );
            }
        } else {
            assert!(
                !e.possible,
                "gap {gap} < diameter {}: a path \"may exist\"\n{json}",
                2.0 * r
            );
            assert!(
                !e.cut.is_empty() || !e.tight_regions.is_empty(),
                "no certificate\n{json}"
            );
            for c in &e.cut {
                assert!(
                    c.width < 2.0 * r,
                    "cut portal {} is {} wide, radius {r}",
                    c.portal,
                    c.width
                );
            }
        }
    }
}

proptest! {
    #![proptest_config(cases(16, 1))]

    #[test]
    fn no_path_is_never_said_of_a_solvable_scene(seed in any::<u64>()) {
        check_solvable(seed);
    }

    #[test]
    fn no_path_through_a_gap_narrower_than_the_robot(seed in any::<u64>()) {
        check_narrow_gap(seed);
    }
}
