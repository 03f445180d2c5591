//! Builds one 3D Delaunay tetrahedralization of a benchmark point set and prints its size and
//! time, for peak-memory measurements (`/usr/bin/time -v`):
//!
//! ```sh
//! cargo build --release -p finer-triangulate --example dt3_build
//! /usr/bin/time -v target/release/examples/dt3_build uniform 1000000
//! ```

#[allow(dead_code)]
#[path = "../benches/dt3_cases.rs"]
mod dt3_cases;

fn main() {
    let mut args = std::env::args().skip(1);
    let kind = args.next().unwrap_or_else(|| "uniform".into());
    let n: usize = args
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let Some(points) = dt3_cases::case(&kind, n) else {
        eprintln!("usage: dt3_build uniform|grid N");
        std::process::exit(2);
    };
    let start = std::time::Instant::now();
    let order = finer_triangulate::order::insertion_order_3d(&points);
    let order_secs = start.elapsed().as_secs_f64();
    drop(order);
    let start = std::time::Instant::now();
    match finer_triangulate::delaunay_3d(&points) {
        Ok(t) => println!(
            "finer {kind} {n}: {} points, {} tetrahedra, {:.3} s (of which the insertion order \
             alone takes {order_secs:.3} s), checksum {:.6}",
            points.len(),
            t.tetrahedra().len(),
            start.elapsed().as_secs_f64(),
            dt3_cases::checksum(&points)
        ),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
