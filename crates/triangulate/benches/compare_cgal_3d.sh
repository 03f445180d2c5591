#!/usr/bin/env bash
# Runs finer's 3D Delaunay benchmarks and CGAL's Delaunay_triangulation_3 on the same point sets,
# back to back, then finer's peak memory for 1M points. Needs `pip install cgal numpy`.
#
#   bash crates/triangulate/benches/compare_cgal_3d.sh
set -euo pipefail
cd "$(dirname "$0")/../../.."
cargo bench -p finer-triangulate --bench delaunay_3d
python3 crates/triangulate/benches/cgal_delaunay_3d.py
cargo build --release -p finer-triangulate --example dt3_build
/usr/bin/time -v target/release/examples/dt3_build uniform 1000000 2>&1 |
    grep -E "tetrahedra|Maximum resident|Elapsed"
