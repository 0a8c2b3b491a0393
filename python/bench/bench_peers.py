"""proctex.noise / Texture.sample against the Python noise packages, in one
run, on the same points and grids, one thread each.

    python python/bench/bench_peers.py            # 2^20 points, 2048^2 grid
    python python/bench/bench_peers.py --quick    # 2^14 points, 256^2 grid

Peers (each optional; a missing one is reported, not fatal):
- ``noise`` (Casey Duncan's C extension): ``pnoise2/pnoise3`` called once per
  point from Python (its only API);
- ``opensimplex``: ``noise2array``/``noise3array`` (vectorised grids) and
  ``noise2`` per point for arbitrary points;
- ``pyfastnoisesimd`` (FastNoiseSIMD, C++ SIMD): ``genFromCoords`` for points
  and ``genAsGrid`` for grids (3D only: a 2D grid is the slab z = 0),
  ``numWorkers = 1``.

Every sampler evaluates Perlin-type gradient noise at frequency 0.01 per
grid unit (points uniform in [0, 2048)^2); fBm is 5 octaves, lacunarity 2,
gain 0.5. Figures are samples per second (best of ``--repeat`` runs, one
run for the per-point Python loops).
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np

import proctex

FREQ = 0.01


def best(f, repeat):
    t = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        t.append(time.perf_counter() - t0)
    return min(t)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    n_pts = 1 << (14 if a.quick else 20)
    side = 256 if a.quick else 2048
    rng = np.random.default_rng(0)
    pts2 = rng.random((n_pts, 2)) * side
    pts3 = np.c_[pts2, rng.random(n_pts) * 64]
    rows = []  # (case, library, samples, seconds, note)

    def run(case, lib, samples, f, repeat=a.repeat, note=""):
        f()  # warm-up (compiles, allocates)
        s = best(f, repeat)
        rows.append((case, lib, samples, s, note))
        print(f"{case:28s} {lib:34s} {samples / s / 1e6:10.1f} M/s", flush=True)

    # proctex ----------------------------------------------------------------
    perlin = proctex.noise.Noise("improved", frequency=FREQ)
    lecture = proctex.noise.Noise("perlin", frequency=FREQ)
    fbm = proctex.noise.Noise("fbm", frequency=FREQ, octaves=5, basis="improved")
    tex = proctex.Texture.from_toml(
        'version = 1\noutput = "n"\n[nodes.n]\ntype = "improved"\nfrequency = %r\n' % FREQ
    )
    run("perlin 2D, 2^20 points", "proctex.noise (improved)", n_pts, lambda: perlin.sample(pts2, threads=1))
    run("perlin 2D, 2^20 points", "proctex.noise (lecture perlin)", n_pts, lambda: lecture.sample(pts2, threads=1))
    run("perlin 2D, 2^20 points", "proctex Texture.sample", n_pts, lambda: tex.sample(pts2, threads=1))
    run("perlin 3D, 2^20 points", "proctex.noise (improved)", n_pts, lambda: perlin.sample(pts3, threads=1))
    run("fbm5 2D, 2^20 points", "proctex.noise", n_pts, lambda: fbm.sample(pts2, threads=1))
    g = side * side
    run("perlin 2D, grid", "proctex.noise grid (improved)", g, lambda: perlin.grid(side, side, threads=1))
    run("perlin 2D, grid", "proctex.noise grid (lecture perlin)", g, lambda: lecture.grid(side, side, threads=1))
    run("perlin 2D, grid", "proctex Texture.bake", g,
        lambda: tex.bake(side, side, scale=side * 1.0, threads=1))
    run("perlin 3D, grid (z slab)", "proctex.noise grid (improved)", g, lambda: perlin.grid(side, side, z=0.5, threads=1))
    run("fbm5 2D, grid", "proctex.noise grid", g, lambda: fbm.grid(side, side, threads=1))

    # noise (C extension, per-point calls) -------------------------------------
    try:
        import noise as casey

        sub = pts2[: n_pts // 16] * FREQ
        sub3 = pts3[: n_pts // 16] * FREQ
        run("perlin 2D, 2^20 points", "noise.pnoise2 (per point, 1/16)", len(sub),
            lambda: [casey.pnoise2(x, y) for x, y in sub], repeat=1)
        run("perlin 3D, 2^20 points", "noise.pnoise3 (per point, 1/16)", len(sub3),
            lambda: [casey.pnoise3(x, y, z) for x, y, z in sub3], repeat=1)
        run("fbm5 2D, 2^20 points", "noise.pnoise2 octaves=5 (1/16)", len(sub),
            lambda: [casey.pnoise2(x, y, octaves=5) for x, y in sub], repeat=1)
        gs = side // 4
        run("perlin 2D, grid", f"noise.pnoise2 (per point, {gs}^2)", gs * gs,
            lambda: [casey.pnoise2(i * FREQ, j * FREQ) for j in range(gs) for i in range(gs)], repeat=1)
    except ImportError as e:
        print("noise: not installed:", e)

    # opensimplex --------------------------------------------------------------
    try:
        import opensimplex

        opensimplex.seed(0)
        xs = np.arange(side) * FREQ
        run("perlin 2D, grid", "opensimplex.noise2array", g, lambda: opensimplex.noise2array(xs, xs), repeat=1)
        run("perlin 3D, grid (z slab)", "opensimplex.noise3array", g,
            lambda: opensimplex.noise3array(xs, xs, np.array([0.5])), repeat=1)
        sub = pts2[: n_pts // 64] * FREQ
        run("perlin 2D, 2^20 points", "opensimplex.noise2 (per point, 1/64)", len(sub),
            lambda: [opensimplex.noise2(x, y) for x, y in sub], repeat=1)
    except ImportError as e:
        print("opensimplex: not installed:", e)

    # pyfastnoisesimd ----------------------------------------------------------
    try:
        import pyfastnoisesimd as fns

        # pyfastnoisesimd 0.4.2's genAsGrid calls np.product, removed in NumPy 2.
        if not hasattr(np, "product"):
            np.product = np.prod

        def make(kind):
            n = fns.Noise(seed=0, numWorkers=1)
            n.noiseType = kind
            n.frequency = FREQ
            n.fractal.octaves = 5
            n.fractal.lacunarity = 2.0
            n.fractal.gain = 0.5
            return n

        pn, fn = make(fns.NoiseType.Perlin), make(fns.NoiseType.PerlinFractal)
        coords = fns.empty_coords(n_pts)
        coords[0, :] = pts2[:, 0]
        coords[1, :] = pts2[:, 1]
        coords[2, :] = 0.0
        coords3 = fns.empty_coords(n_pts)
        coords3[:, :] = pts3.T
        run("perlin 2D, 2^20 points", "pyfastnoisesimd genFromCoords (z=0)", n_pts, lambda: pn.genFromCoords(coords))
        run("perlin 3D, 2^20 points", "pyfastnoisesimd genFromCoords", n_pts, lambda: pn.genFromCoords(coords3))
        run("fbm5 2D, 2^20 points", "pyfastnoisesimd genFromCoords", n_pts, lambda: fn.genFromCoords(coords))
        run("perlin 2D, grid", "pyfastnoisesimd genAsGrid [1,H,W]", g, lambda: pn.genAsGrid([1, side, side]))
        run("perlin 3D, grid (z slab)", "pyfastnoisesimd genAsGrid [1,H,W]", g, lambda: pn.genAsGrid([1, side, side]))
        run("fbm5 2D, grid", "pyfastnoisesimd genAsGrid [1,H,W]", g, lambda: fn.genAsGrid([1, side, side]))
        try:
            print("pyfastnoisesimd SIMD level:", fns.extension.getSIMDLevel())
        except AttributeError:
            pass
    except ImportError as e:
        print("pyfastnoisesimd: not installed:", e)

    # table ----------------------------------------------------------------------
    print()
    print(f"{platform.processor() or platform.machine()}, {platform.python_version()}, "
          f"load {open('/proc/loadavg').read().split()[:3]}")
    print("| case | library | M samples/s | proctex / fastest peer |")
    print("|---|---|---|---|")
    cases = sorted({r[0] for r in rows}, key=[r[0] for r in rows].index)
    for c in cases:
        rs = [r for r in rows if r[0] == c]
        peers = [r[2] / r[3] for r in rs if not r[1].startswith("proctex")]
        top = max(peers) if peers else None
        for case, lib, samples, s, _ in rs:
            rate = samples / s
            ratio = f"{rate / top:.2f}x" if top and lib.startswith("proctex") else ""
            print(f"| {case} | {lib} | {rate / 1e6:.1f} | {ratio} |")


if __name__ == "__main__":
    main()
