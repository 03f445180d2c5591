//! Compares region labels, portal label pairs (as a multiset) and `G_A` of the bundled scenes
//! at the default resolution `h` and at `h / f` (development aid).
//!
//! `cargo run --release -p finer-jointcover --example stability -- [SCENE ...] [--base B] [--f F ...]`
//! (compares h / B with h / (B F) for each F; `h` the default resolution; SCENE a bundled
//! scene's name or a scene file)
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
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if a == "--base" {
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
