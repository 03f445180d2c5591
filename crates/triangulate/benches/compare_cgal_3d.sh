#!/usr/bin/env bash
# Runs finer's 3D Delaunay benchmarks and CGAL's Delaunay_triangulation_3 on the same point sets
# (identical generators; both print a checksum of the points), then, because this machine is
# shared, alternates single runs of the two on 1M points and reports each one's times (the
# minimum is the least disturbed), and finer's peak memory. Needs `pip install cgal numpy`.
#
#   bash crates/triangulate/benches/compare_cgal_3d.sh            # everything
#   SKIP_CRITERION=1 RUNS=3 bash crates/triangulate/benches/compare_cgal_3d.sh
set -euo pipefail
cd "$(dirname "$0")/../../.."
runs=${RUNS:-5}
if [ -z "${SKIP_CRITERION:-}" ]; then
    cargo bench -p finer-triangulate --bench delaunay_3d
    python3 crates/triangulate/benches/cgal_delaunay_3d.py
fi
cargo build --release -p finer-triangulate --example dt3_build
for case in "uniform 1000000" "grid 50"; do
    for _ in $(seq "$runs"); do
        # shellcheck disable=SC2086
        target/release/examples/dt3_build $case
        # shellcheck disable=SC2086
        python3 crates/triangulate/benches/cgal_delaunay_3d.py $case --runs 1
    done
done
/usr/bin/time -v target/release/examples/dt3_build uniform 1000000 2>&1 |
    grep -E "tetrahedra|Maximum resident|Elapsed"
/usr/bin/time -v python3 crates/triangulate/benches/cgal_delaunay_3d.py uniform 1000000 --runs 1 2>&1 |
    grep -E "cgal|Maximum resident"
echo "load: $(uptime)"
