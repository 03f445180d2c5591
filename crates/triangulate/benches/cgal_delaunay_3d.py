#!/usr/bin/env python3
"""Times CGAL's Delaunay_triangulation_3 (PyPI package `cgal`) on the point sets of
benches/delaunay_3d.rs, generated identically (see benches/dt3_cases.rs; the checksums printed
by both must agree). Only the insertion is timed: the points are converted to CGAL Point_3
objects first.

    pip install cgal numpy
    python3 crates/triangulate/benches/cgal_delaunay_3d.py            # all cases, 3 runs each
    python3 crates/triangulate/benches/cgal_delaunay_3d.py uniform 1000000 --runs 1
"""
import argparse
import statistics
import time

import numpy as np
from CGAL.CGAL_Kernel import Point_3
from CGAL.CGAL_Triangulation_3 import Delaunay_triangulation_3

SEED = 0x5EED
MASK = (1 << 64) - 1


def uniform(n):
    """SplitMix64 draws 1..3n from SEED, as in dt3_cases.rs."""
    with np.errstate(over="ignore"):
        i = np.arange(1, 3 * n + 1, dtype=np.uint64)
        z = np.uint64(SEED) + i * np.uint64(0x9E3779B97F4A7C15)
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        z = z ^ (z >> np.uint64(31))
    return ((z >> np.uint64(11)).astype(np.float64) / float(1 << 53)).reshape(n, 3)


def grid(n):
    i = np.arange(n * n * n)
    return np.stack([i % n, i // n % n, i // n // n], axis=1).astype(np.float64)


def checksum(points):
    # Sequential left-to-right sum, the same order as Rust's iterator sum.
    s = 0.0
    for x in points.reshape(-1).tolist():
        s += x
    return s


def time_cgal(points, runs):
    pts = [Point_3(x, y, z) for x, y, z in points.tolist()]
    times = []
    cells = 0
    for _ in range(runs):
        t = Delaunay_triangulation_3()
        start = time.perf_counter()
        t.insert(pts)
        times.append(time.perf_counter() - start)
        cells = t.number_of_finite_cells()
        del t
    return times, cells


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("kind", nargs="?", choices=["uniform", "grid"])
    ap.add_argument("n", nargs="?", type=int)
    ap.add_argument("--runs", type=int, default=3)
    args = ap.parse_args()
    if args.kind:
        cases = [(f"{args.kind}_{args.n}", args.kind, args.n)]
    else:
        cases = [
            ("uniform_100k", "uniform", 100_000),
            ("grid_50", "grid", 50),
            ("uniform_1M", "uniform", 1_000_000),
        ]
    for name, kind, n in cases:
        points = uniform(n) if kind == "uniform" else grid(n)
        times, cells = time_cgal(points, args.runs)
        print(
            f"cgal {name}: {len(points)} points, checksum {checksum(points):.6f}, "
            f"{cells} finite cells, insert median {statistics.median(times):.3f} s "
            f"(runs: {', '.join(f'{t:.3f}' for t in times)})"
        )


if __name__ == "__main__":
    main()
