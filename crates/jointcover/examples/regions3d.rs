//! Development aid: prints the regions and portals of a bundled scene (or a scene file) at
//! the default resolution divided by each given factor, and which differ between the first
//! factor and the others.
//!
//! `cargo run --release -p finer-jointcover --example regions3d -- box-room-3d 1 2`
use std::collections::BTreeMap;

use finer_jointcover::{DecomposeOptions, JointCover, decompose, default_resolution};

thread_local! {
    static SCENE: std::cell::RefCell<Option<finer_jointcover::scene::Scene>> = const { std::cell::RefCell::new(None) };
}

fn distance(
    s: &finer_jointcover::scene::Scene,
    o: finer_jointcover::scene::ObstacleId,
    p: &[f64; 3],
) -> f64 {
    match &s.geometry {
        finer_jointcover::scene::Geometry::Spatial(g) => g.distance(o, p),
        _ => 0.0,
    }
}

fn dist(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn circumcenter(p: &[[f64; 3]]) -> [f64; 3] {
    // Solve 2 (p_i - p_0) . x = |p_i|^2 - |p_0|^2 by Cramer's rule.
    let a: Vec<[f64; 3]> = (1..4)
        .map(|i| std::array::from_fn(|k| 2.0 * (p[i][k] - p[0][k])))
        .collect();
    let n2 = |q: &[f64; 3]| q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
    let b: Vec<f64> = (1..4).map(|i| n2(&p[i]) - n2(&p[0])).collect();
    let det3 = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let m = [a[0], a[1], a[2]];
    let d = det3(&m);
    std::array::from_fn(|k| {
        let mut mk = m;
        for i in 0..3 {
            mk[i][k] = b[i];
        }
        det3(&mk) / d
    })
}

fn name_set(c: &JointCover, r: usize) -> String {
    let names: Vec<&str> = c.regions[r]
        .label
        .obstacles
        .iter()
        .map(|o| c.obstacles[o.0 as usize - 1].name.as_str())
        .collect();
    format!("{{{}}}#{}", names.join(","), c.regions[r].label.index)
}

fn load(which: &str) -> Result<finer_jointcover::scene::Scene, Box<dyn std::error::Error>> {
    Ok(match finer_jointcover::bundled::load(which) {
        Some(s) => s?,
        None => finer_jointcover::scene::Scene::load(std::path::Path::new(which))?,
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // Arguments: SCENE[@FACTOR] ...; each is decomposed at the first scene's default
    // resolution divided by FACTOR (default 1) and compared with the first. A bare number
    // means the first scene at that factor.
    let args: Vec<String> = std::env::args().skip(1).collect();
    let first = args
        .first()
        .cloned()
        .unwrap_or_else(|| "box-room-3d".into());
    let first_name = first.split('@').next().unwrap_or(&first).to_string();
    let base_scene = load(&first_name)?;
    let h = default_resolution(&base_scene);
    SCENE.with(|s| *s.borrow_mut() = Some(base_scene.clone()));
    println!("{:?} default h {h}", base_scene.feature_sizes());
    let mut items: Vec<(String, f64)> = Vec::new();
    for a in &args {
        if let Ok(f) = a.parse::<f64>() {
            items.push((first_name.clone(), f));
        } else {
            let mut parts = a.split('@');
            let name = parts.next().unwrap_or("").to_string();
            let f = parts.next().and_then(|f| f.parse().ok()).unwrap_or(1.0);
            items.push((name, f));
        }
    }
    if items.len() < 2 {
        items.push((first_name.clone(), 2.0));
    }
    let factors: Vec<String> = items.iter().map(|(n, f)| format!("{n}@{f}")).collect();
    let mut covers = Vec::new();
    for (name, f) in &items {
        let scene = load(name)?;
        SCENE.with(|s| *s.borrow_mut() = Some(scene.clone()));
        let c = decompose(
            &scene,
            &DecomposeOptions {
                resolution: Some(h / f),
            },
        )?;
        println!(
            "{name}@{f} h = {:.4}: {} regions, {} portals, {} points, {} cells, {:.2}s",
            c.resolution,
            c.regions.len(),
            c.portals.len(),
            c.stats.points,
            c.stats.simplices,
            c.stats.seconds
        );
        if let Ok(n) = std::env::var("SMALL") {
            dump_small(&c, n.parse().unwrap_or(1));
        }
        if std::env::var("DIAG").is_ok() {
            dump_diagonal(&c);
        }
        if std::env::var("MARGINS").is_ok() {
            margins(&c);
        }
        covers.push(c);
    }
    let summary = |c: &JointCover| {
        let mut m: BTreeMap<String, String> = BTreeMap::new();
        for (i, r) in c.regions.iter().enumerate() {
            let cells: Vec<u32> = (0..c.region_of.len() as u32)
                .filter(|&x| c.region_of[x as usize] == i as u32)
                .collect();
            let mut lo = [f64::INFINITY; 3];
            let mut hi = [f64::NEG_INFINITY; 3];
            for &x in &cells {
                for &v in c.mesh.vertices(x) {
                    let p = c.mesh.points[v as usize];
                    for k in 0..3 {
                        lo[k] = lo[k].min(p[k]);
                        hi[k] = hi[k].max(p[k]);
                    }
                }
            }
            m.insert(
                name_set(c, i),
                format!(
                    "cells {:6} vol {:9.4} c ({:.2},{:.2},{:.2}) box ({:.2},{:.2},{:.2})-({:.2},{:.2},{:.2}){}",
                    r.cells, r.measure, r.centroid[0], r.centroid[1], r.centroid[2],
                    lo[0], lo[1], lo[2], hi[0], hi[1], hi[2],
                    if r.split { " split" } else { "" }
                ),
            );
        }
        m
    };
    let portals = |c: &JointCover| {
        let mut m: BTreeMap<(String, String), Vec<String>> = BTreeMap::new();
        for p in &c.portals {
            let x = &c.regions[p.regions[0].0 as usize].label.obstacles;
            let y = &c.regions[p.regions[1].0 as usize].label.obstacles;
            let diff = x.iter().filter(|o| !y.contains(o)).count()
                + y.iter().filter(|o| !x.contains(o)).count();
            let mark = if diff >= 2 { "[J] " } else { "" };
            let a = format!("{mark}{}", name_set(c, p.regions[0].0 as usize));
            let b = name_set(c, p.regions[1].0 as usize);

            m.entry((a, b)).or_default().push(format!(
                "{} faces w {:.2} at ({:.2},{:.2},{:.2})",
                p.faces.len(),
                p.width,
                p.centroid[0],
                p.centroid[1],
                p.centroid[2]
            ));
        }
        m
    };
    let verbose = std::env::var("VERBOSE").is_ok();
    if let Ok(filter) = std::env::var("FILTER") {
        for (f, c) in factors.iter().zip(&covers) {
            for (k, v) in summary(c) {
                if k.contains(&filter) {
                    println!("  {f} {k:40} {v}");
                }
            }
        }
    }
    let s0 = summary(&covers[0]);
    let p0 = portals(&covers[0]);
    if verbose {
        for (k, v) in &s0 {
            println!("  {k:40} {v}");
        }
        for (k, v) in &p0 {
            println!("  {} -- {}: {:?}", k.0, k.1, v);
        }
    }
    for (f, c) in factors.iter().zip(&covers).skip(1) {
        let s = summary(c);
        let p = portals(c);

        println!("== differences {} vs {f}", factors[0]);
        for (k, v) in &s0 {
            if !s.contains_key(k) {
                println!("  only {}: {k:40} {v}", factors[0]);
            }
        }
        for (k, v) in &s {
            if !s0.contains_key(k) {
                println!("  only {f}: {k:40} {v}");
            }
        }
        for (k, v) in &p0 {
            match p.get(k) {
                None => println!("  portal only {}: {} -- {}: {:?}", factors[0], k.0, k.1, v),
                Some(w) if w.len() != v.len() => {
                    println!(
                        "  portal count {} vs {}: {} -- {}: {:?} / {:?}",
                        v.len(),
                        w.len(),
                        k.0,
                        k.1,
                        v,
                        w
                    )
                }
                _ => {}
            }
        }
        for (k, v) in &p {
            if !p0.contains_key(k) {
                println!("  portal only {f}: {} -- {}: {:?}", k.0, k.1, v);
            }
        }
    }
    Ok(())
}

/// Prints the cells of small regions with their vertices, owners and neighbours' sets.
#[allow(dead_code)]
pub fn dump_small(c: &JointCover, max_cells: usize) {
    for (i, r) in c.regions.iter().enumerate() {
        if r.cells > max_cells {
            continue;
        }
        println!("region {}: {}", i, name_set(c, i));
        for x in 0..c.region_of.len() as u32 {
            if c.region_of[x as usize] != i as u32 {
                continue;
            }
            for &v in c.mesh.vertices(x) {
                let p = c.mesh.points[v as usize];
                let owners: Vec<u32> = c.mesh.owners(v).iter().map(|o| o.0).collect();
                println!("   v{v} ({:.4},{:.4},{:.4}) {:?}", p[0], p[1], p[2], owners);
            }
            let p: Vec<[f64; 3]> = c
                .mesh
                .vertices(x)
                .iter()
                .map(|&v| c.mesh.points[v as usize])
                .collect();
            let cc = circumcenter(&p);
            let r = dist(&cc, &p[0]);
            let ds: Vec<String> = c
                .obstacles
                .iter()
                .map(|o| {
                    format!(
                        "{}:{:.4}",
                        o.id.0,
                        SCENE.with(|s| s
                            .borrow()
                            .as_ref()
                            .map(|s| distance(s, o.id, &cc))
                            .unwrap_or(0.0))
                            - r
                    )
                })
                .collect();
            println!(
                "   circumcenter ({:.4},{:.4},{:.4}) R {:.4}; obstacle distance - R: {}",
                cc[0],
                cc[1],
                cc[2],
                r,
                ds.join(" ")
            );
            for &nb in &c.mesh.neighbors[x as usize] {
                if nb == u32::MAX {
                    continue;
                }
                let rn = c.region_of[nb as usize];
                if rn == u32::MAX {
                    println!("   nb {nb}: obstacle");
                } else {
                    println!("   nb {nb}: {}", name_set(c, rn as usize));
                }
            }
        }
    }
}

/// Counts faces between free cells whose adjacency sets differ by more than one obstacle, by
/// region pair, and prints one example of each.
pub fn dump_diagonal(c: &JointCover) {
    let mut by_pair: BTreeMap<(String, String), (usize, u32, u32)> = BTreeMap::new();
    for x in 0..c.mesh.cells.len() as u32 {
        let rx = c.region_of[x as usize];
        if rx == u32::MAX {
            continue;
        }
        let sx = c.mesh.adjacency_set(x);
        for &y in &c.mesh.neighbors[x as usize] {
            if y == u32::MAX || y < x {
                continue;
            }
            let ry = c.region_of[y as usize];
            if ry == u32::MAX || ry == rx {
                continue;
            }
            let sy = c.mesh.adjacency_set(y);
            let diff = sx.iter().filter(|o| !sy.contains(o)).count()
                + sy.iter().filter(|o| !sx.contains(o)).count();
            if diff >= 2 {
                let (a, b) = (name_set(c, rx as usize), name_set(c, ry as usize));
                let e = by_pair.entry((a, b)).or_insert((0, x, y));
                e.0 += 1;
            }
        }
    }
    for ((a, b), (n, x, y)) in by_pair {
        println!("  diagonal {a} | {b}: {n} faces, e.g. cells {x} {y}");
        for cell in [x, y] {
            let p: Vec<String> = c
                .mesh
                .vertices(cell)
                .iter()
                .map(|&v| {
                    let q = c.mesh.points[v as usize];
                    let o: Vec<u32> = c.mesh.owners(v).iter().map(|o| o.0).collect();
                    format!("({:.3},{:.3},{:.3}){:?}", q[0], q[1], q[2], o)
                })
                .collect();
            println!("      {cell}: {}", p.join(" "));
        }
        let xv = c.mesh.vertices(x).to_vec();
        let shared: Vec<u32> = xv
            .iter()
            .copied()
            .filter(|v| c.mesh.vertices(y).contains(v))
            .collect();
        for i in 0..3 {
            let (a, b) = (shared[i], shared[(i + 1) % 3]);
            println!("      ring around {a}-{b}: {}", ring(c, x, a, b));
        }
    }
}

fn ring(c: &JointCover, start: u32, a: u32, b: u32) -> String {
    let mut out = Vec::new();
    let mut cur = start;
    let mut prev = u32::MAX;
    for _ in 0..64 {
        let r = c.region_of[cur as usize];
        out.push(if r == u32::MAX {
            "OBST".to_string()
        } else {
            name_set(c, r as usize)
        });
        let v = c.mesh.vertices(cur);
        let mut next = u32::MAX;
        for k in 0..4 {
            if v[k] == a || v[k] == b {
                continue;
            }
            let nb = c.mesh.neighbors[cur as usize][k];
            if nb != prev {
                next = nb;
                break;
            }
        }
        if next == u32::MAX || next == start {
            break;
        }
        prev = cur;
        cur = next;
    }
    out.join(" > ")
}

/// For each region touching four or more obstacles: the circumcentre of its cells, and the
/// gap between the distances of its obstacles and of the next nearest obstacle.
pub fn margins(c: &JointCover) {
    let mut worst = f64::INFINITY;
    for (i, r) in c.regions.iter().enumerate() {
        if r.label.obstacles.len() < 4 {
            continue;
        }
        let mut best: Option<(f64, String)> = None;
        for x in 0..c.region_of.len() as u32 {
            if c.region_of[x as usize] != i as u32 {
                continue;
            }
            let p: Vec<[f64; 3]> = c
                .mesh
                .vertices(x)
                .iter()
                .map(|&v| c.mesh.points[v as usize])
                .collect();
            let cc = circumcenter(&p);
            let mut ds: Vec<(f64, u32)> = c
                .obstacles
                .iter()
                .map(|o| {
                    (
                        SCENE.with(|s| {
                            s.borrow()
                                .as_ref()
                                .map(|s| distance(s, o.id, &cc))
                                .unwrap_or(0.0)
                        }),
                        o.id.0,
                    )
                })
                .collect();
            ds.sort_by(|a, b| a.0.total_cmp(&b.0));
            let k = r.label.obstacles.len();
            let spread = ds[k - 1].0 - ds[0].0;
            let margin = ds
                .get(k)
                .map(|d| d.0 - ds[k - 1].0)
                .unwrap_or(f64::INFINITY);
            let line = format!(
                "at ({:.2},{:.2},{:.2}) R {:.3} spread {:.3} margin {:.3} (next {})",
                cc[0],
                cc[1],
                cc[2],
                ds[0].0,
                spread,
                margin,
                ds.get(k)
                    .map(|d| c.obstacles[d.1 as usize - 1].name.clone())
                    .unwrap_or_default()
            );
            if best.as_ref().is_none_or(|b| margin > b.0) {
                best = Some((margin, line));
            }
        }
        if let Some((m, line)) = best {
            worst = worst.min(m);
            println!("  vertex {:50} {line}", name_set(c, i));
        }
    }
    println!("  smallest vertex margin {worst:.3}");
}
