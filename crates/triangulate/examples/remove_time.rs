//! Times removing and re-inserting vertices of a 3D mesh of 200,000 uniform random points (the
//! benchmark cases' `uniform`), per vertex:
//!
//! ```sh
//! cargo run --release -p finer-triangulate --example remove_time
//! ```
use finer_triangulate::DelaunayMesh3;

#[allow(dead_code)]
#[path = "../benches/dt3_cases.rs"]
mod dt3_cases;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let pts = dt3_cases::uniform(200_000);
    let mut mesh = DelaunayMesh3::new(&pts)?;
    let n = 2_000u32;
    let t = std::time::Instant::now();
    for v in 0..n {
        mesh.remove(v * 97)?;
    }
    let removing = t.elapsed().as_secs_f64();
    let t = std::time::Instant::now();
    for v in 0..n {
        mesh.insert(pts[(v * 97) as usize])?;
    }
    println!(
        "remove {:.1} us, insert {:.1} us per vertex",
        1e6 * removing / f64::from(n),
        1e6 * t.elapsed().as_secs_f64() / f64::from(n)
    );
    Ok(())
}
