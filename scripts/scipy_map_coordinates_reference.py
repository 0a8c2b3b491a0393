#!/usr/bin/env python3
"""Reference values for proctex's table filters from SciPy.

Writes crates/proctex/tests/fixtures/map_coordinates_32x32.txt: a random
32x32 table and, at random points, scipy.ndimage.map_coordinates with
order=1 (bilinear) and order=3 (interpolating cubic B-spline, prefiltered),
both with mode="grid-wrap" (periodic; proctex's `repeat`) and with
mode="reflect" (half-sample symmetric; proctex's `mirror`).

Generated with SciPy 1.17.1 / NumPy 2.4.6 (the versions are also written
into the fixture header). The Rust test reads the fixture and needs no
Python.

Coordinate convention: SciPy puts sample i at coordinate i; proctex puts
texel i's centre at i + 0.5. The fixture stores SciPy coordinates (row,
col); the test adds 0.5. Row = y (v), column = x (u).

Usage: python3 scripts/scipy_map_coordinates_reference.py
"""
import os

import numpy as np
import scipy
from scipy import ndimage

N = 32
POINTS = 400

rng = np.random.default_rng(20261213)
table = rng.random((N, N))
# Points over [-8, 40): inside, and wrapped on both sides.
rows = rng.uniform(-8.0, 40.0, POINTS)
cols = rng.uniform(-8.0, 40.0, POINTS)
coords = np.vstack([rows, cols])
o1 = ndimage.map_coordinates(table, coords, order=1, mode="grid-wrap")
o3 = ndimage.map_coordinates(table, coords, order=3, mode="grid-wrap", prefilter=True)
# Half-sample symmetric extension (proctex's `mirror`).
m1 = ndimage.map_coordinates(table, coords, order=1, mode="reflect")
m3 = ndimage.map_coordinates(table, coords, order=3, mode="reflect", prefilter=True)

out = os.path.join(os.path.dirname(__file__), "..", "crates", "proctex", "tests",
                   "fixtures", "map_coordinates_32x32.txt")
with open(out, "w") as f:
    f.write(f"# scipy {scipy.__version__} numpy {np.__version__}: "
            f"ndimage.map_coordinates mode=grid-wrap and reflect, order 1 and 3\n")
    f.write(f"# table {N} {N} (row-major, row = y)\n")
    for r in range(N):
        f.write(" ".join(f"{v:.17g}" for v in table[r]) + "\n")
    f.write(f"# points {POINTS}: row col wrap-order1 wrap-order3 reflect-order1 reflect-order3\n")
    for r, c, a, b, d, e in zip(rows, cols, o1, o3, m1, m3):
        f.write(f"{r:.17g} {c:.17g} {a:.17g} {b:.17g} {d:.17g} {e:.17g}\n")
print("wrote", os.path.normpath(out))
