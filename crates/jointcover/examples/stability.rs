//! Compares region labels, portal label pairs (as a multiset) and `G_A` of the bundled scenes
//! at the default resolution `h` and at `h / f` (development aid).
//!
//! `cargo run --release -p finer-jointcover --example stability -- [SCENE ...] [--base B] [--f F ...]`
//! (compares h / B with h / (B F) for each F; `h` the default resolution; SCENE a bundled
//! scene's name or a scene file)
//!
//! With `--move M`, instead compares each scene at `h / B` with the scene after moving one box
//! obstacle (touching no other obstacle) by `M` times the smallest gap, along each axis where
//! it touches no wall, both ways (same resolution): the small-move invariance of SPEC 2.
use std::collections::BTreeSet;

use finer_jointcover::{DecomposeOptions, JointCover, decompose, default_resolution};

type Signature = (BTreeSet<String>, Vec<(String, String)>, Vec<Vec<u32>>);

fn signature(c: &JointCover) -> Signature {
    let labels = c.regions.iter().map(|r| r.label.to_string()).collect();
    let mut portals: Vec<(String, String)> = c
        .portals
        .iter()
        .map(|p| {
            let a = c.regions[p.regions[0].0 as usize].label.to_string();
            let b = c.regions[p.regions[1].0 as usize].label.to_string();
            if a <= b { (a, b) } else { (b, a) }
        })
        .collect();
    portals.sort();
    let graph = c
        .obstacle_graph
        .simplices
        .iter()
        .map(|s| s.iter().map(|o| o.0).collect())
        .collect();
    (labels, portals, graph)
}

fn multiset_diff(a: &[(String, String)], b: &[(String, String)]) -> Vec<String> {
    let count = |v: &[(String, String)], k: &(String, String)| v.iter().filter(|x| *x == k).count();
    let keys: BTreeSet<&(String, String)> = a.iter().chain(b).collect();
    keys.into_iter()
        .filter(|k| count(a, k) != count(b, k))
        .map(|k| format!("{}--{} {}v{}", k.0, k.1, count(a, k), count(b, k)))
        .collect()
}

/// Whether a portal pair `"A#i--B#j ..."` joins two regions whose sets are not nested.
fn is_diagonal(d: &str) -> bool {
    let pair = d.split(' ').next().unwrap_or("");
    let sets: Vec<BTreeSet<&str>> = pair
        .split("--")
        .map(|l| l.split('#').next().unwrap_or("").split(',').collect())
        .collect();
    sets.len() == 2 && !sets[0].is_subset(&sets[1]) && !sets[1].is_subset(&sets[0])
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut names: Vec<String> = Vec::new();
    let mut factors: Vec<f64> = Vec::new();
    let mut base_factor = 1.0;
    let mut move_by: Option<f64> = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if a == "--move" {
            if let Some(f) = it.next() {
                move_by = Some(f.parse()?);
            }
        } else if a == "--base" {
            if let Some(f) = it.next() {
                base_factor = f.parse()?;
            }
        } else if a == "--f" {
            if let Some(f) = it.next() {
                factors.push(f.parse()?);
            }
        } else {
            names.push(a.clone());
        }
    }
    if names.is_empty() {
        names = finer_jointcover::bundled::SCENES
            .iter()
            .map(|(n, _)| n.to_string())
            .collect();
    }
    if factors.is_empty() {
        factors.push(2.0);
    }
    for name in &names {
        let scene = match finer_jointcover::bundled::load(name) {
            Some(scene) => scene?,
            None => finer_jointcover::scene::Scene::load(std::path::Path::new(name))?,
        };
        let h = default_resolution(&scene) / base_factor;
        if let Some(fraction) = move_by {
            small_moves(name, &scene, h, fraction)?;
            continue;
        }
        let t = std::time::Instant::now();
        let base = decompose(
            &scene,
            &DecomposeOptions {
                resolution: Some(h),
            },
        )?;
        let t0 = t.elapsed().as_secs_f64();
        let s0 = signature(&base);
        for &f in &factors {
            let t = std::time::Instant::now();
            let c = decompose(
                &scene,
                &DecomposeOptions {
                    resolution: Some(h / f),
                },
            )?;
            let t1 = t.elapsed().as_secs_f64();
            let s = signature(&c);
            let dl: Vec<_> = s0.0.symmetric_difference(&s.0).collect();
            let dp = multiset_diff(&s0.1, &s.1);
            println!(
                "{name} h/{f}: regions {} vs {}, portals {} vs {}, {}, {:.1}s/{:.1}s{}",
                base.regions.len(),
                c.regions.len(),
                base.portals.len(),
                c.portals.len(),
                if s0 == s { "SAME" } else { "DIFFERENT" },
                t0,
                t1,
                if s0.2 == s.2 { "" } else { ", G_A differs" }
            );
            if s0 != s {
                let (diagonal, nested): (Vec<_>, Vec<_>) = dp.iter().partition(|d| is_diagonal(d));
                println!("  labels only in one: {dl:?}");
                println!("  nested portal pairs with other counts: {nested:?}");
                println!(
                    "  diagonal portal pairs with other counts: {}",
                    diagonal.len()
                );
            }
        }
    }
    Ok(())
}

/// The scene's JSON text: the bundled file's, or the file's.
fn scene_text(name: &str) -> Result<String, Box<dyn std::error::Error>> {
    match finer_jointcover::bundled::SCENES
        .iter()
        .find(|(n, _)| *n == name)
    {
        Some((_, text)) => Ok(text.to_string()),
        None => Ok(std::fs::read_to_string(name)?),
    }
}

/// Compares the cover at `h` with the covers after moving each box obstacle that touches no
/// other obstacle by `fraction` of the smallest gap along ±x, ±y, ±z (not along an axis where
/// it touches a wall).
fn small_moves(
    name: &str,
    scene: &finer_jointcover::scene::Scene,
    h: f64,
    fraction: f64,
) -> Result<(), Box<dyn std::error::Error>> {
    let options = DecomposeOptions {
        resolution: Some(h),
    };
    let base = signature(&decompose(scene, &options)?);
    let fs = scene.feature_sizes();
    // The smallest gap, counting the width of the narrowest medial sheet as one: a move wider
    // than that sheet can close it (box-room: the 0.14 `{floor, ceiling}` sheet beside the box
    // goes when the box moves 0.19 towards `wall-x-max`, a tenth of its 2.1 gap to a wall).
    let gap = fs.min_gap.unwrap_or(fs.diameter);
    let step = fraction * fs.min_sheet.map_or(gap, |w| w.min(gap));
    let json: serde_json::Value = serde_json::from_str(&scene_text(name)?)?;
    let count = json["obstacles"].as_array().map_or(0, |a| a.len());
    let dim = scene.dim();
    for i in 0..count {
        let id = finer_jointcover::scene::ObstacleId(i as u32 + 1);
        // Obstacles touching another obstacle stay; along an axis where a box touches a wall,
        // it is not moved (the contact would go or a box would leave the room).
        let other_obstacle = |pair: &[finer_jointcover::scene::ObstacleId; 2]| {
            pair.contains(&id) && pair.iter().all(|o| (o.0 as usize) <= count)
        };
        if scene.touching().iter().any(other_obstacle) || json["obstacles"][i].get("box").is_none()
        {
            continue;
        }
        let coordinate = |v: &serde_json::Value, k: usize| v[k].as_f64().unwrap_or(f64::NAN);
        for axis in 0..dim {
            let (lo, hi) = (&json["bounds"]["min"], &json["bounds"]["max"]);
            let (bmin, bmax) = (
                &json["obstacles"][i]["box"]["min"],
                &json["obstacles"][i]["box"]["max"],
            );
            if coordinate(bmin, axis) <= coordinate(lo, axis)
                || coordinate(bmax, axis) >= coordinate(hi, axis)
            {
                continue;
            }
            for sign in [-1.0, 1.0] {
                let mut moved = json.clone();
                for corner in ["min", "max"] {
                    let x = &mut moved["obstacles"][i]["box"][corner][axis];
                    *x = serde_json::json!(x.as_f64().unwrap_or(0.0) + sign * step);
                }
                let text = serde_json::to_string(&moved)?;
                let Ok(moved_scene) = finer_jointcover::scene::Scene::from_json_str(&text, None)
                else {
                    continue;
                };
                let s = signature(&decompose(&moved_scene, &options)?);
                let dl: Vec<_> = base.0.symmetric_difference(&s.0).collect();
                let (diagonal, nested): (Vec<_>, Vec<_>) = multiset_diff(&base.1, &s.1)
                    .into_iter()
                    .partition(|d| is_diagonal(d));
                println!(
                    "{name} obstacle {} by {:+.4} along {}: labels {}, G_A {}, nested portal pairs differing {}, diagonal {}",
                    i + 1,
                    sign * step,
                    ["x", "y", "z"][axis],
                    if dl.is_empty() {
                        "same".to_string()
                    } else {
                        format!("differ {dl:?}")
                    },
                    if base.2 == s.2 { "same" } else { "differs" },
                    nested.len(),
                    diagonal.len()
                );
            }
        }
    }
    Ok(())
}
