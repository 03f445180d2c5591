//! Peak memory of `delaunay_2d` on 1M uniform points: the process's peak resident set (VmHWM)
//! before and after the triangulation. Run with
//! `cargo bench -p finer-triangulate --bench peak_memory_2d`.
#![allow(clippy::unwrap_used)]

mod inputs;

use std::time::Instant;

/// A `kB` field of /proc/self/status, in MiB.
fn status_mib(field: &str) -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix(field))
        .and_then(|rest| {
            rest.trim()
                .trim_end_matches("kB")
                .trim()
                .parse::<f64>()
                .ok()
        })
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

fn main() {
    // `cargo bench` passes `--bench`; nothing to parse.
    let n = 1_000_000;
    let points = inputs::uniform(n, 2);
    let before = status_mib("VmHWM:");
    let start = Instant::now();
    let t = finer_triangulate::delaunay_2d(&points).unwrap();
    let seconds = start.elapsed().as_secs_f64();
    let after = status_mib("VmHWM:");
    println!(
        "delaunay_2d, {n} uniform points: {} triangles in {seconds:.3} s; peak RSS {after:.1} MiB \
         (input alone {before:.1} MiB, triangulation adds at most {:.1} MiB)",
        t.triangles().len(),
        after - before
    );
}
