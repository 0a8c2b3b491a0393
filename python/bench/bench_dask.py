"""Dask bakes to Zarr: time, samples/s and scaling with 1 and 2 workers,
and the cost of the Dask layer against a plain loop of ``tex.bake`` over
the same tiles writing the same Zarr array.

    python python/bench/bench_dask.py --size 65536 --chunks 4096 --out /work/bench-zarr
    python python/bench/bench_dask.py --size 8192 --chunks 2048     # a quick run

For each preset (``fbm``: its scalar ``height`` output, ``marble``: its
colour output) it runs:

1. ``loop``: one process, one thread, ``z[window] = tex.bake(..., window=...,
   threads=1)`` tile after tile (``--loop-fraction`` of the tiles, then
   scaled: the per-tile cost is uniform for these textures);
2. ``dask N``: ``proctex.dask.bake(...).to_zarr(...)`` on
   ``LocalCluster(n_workers=N, threads_per_worker=1, processes=True)``.

Every Zarr output is deleted right after its run, and a run is abandoned
(reported, not fatal) if the disk's free space drops below ``--min-free``
GiB. The machine's load average is printed with each run.
"""

from __future__ import annotations

import argparse
import os
import shutil
import threading
import time

import numpy as np

import proctex
import proctex.dask


def load() -> str:
    return " ".join(open("/proc/loadavg").read().split()[:3])


def free_gib(path: str) -> float:
    return shutil.disk_usage(path).free / 2**30


class Watch:
    """Sets `low` when free space under `path` drops below `min_free` GiB;
    tracks the output's largest size."""

    def __init__(self, path: str, min_free: float):
        self.path, self.min_free, self.low, self.stop = path, min_free, False, False
        self.t = threading.Thread(target=self.run, daemon=True)
        self.t.start()

    def run(self):
        while not self.stop:
            if free_gib(os.path.dirname(self.path) or ".") < self.min_free:
                self.low = True
            time.sleep(1.0)

    def close(self):
        self.stop = True
        self.t.join()


def zarr_size(path: str) -> int:
    total = 0
    for root, _, files in os.walk(path):
        total += sum(os.path.getsize(os.path.join(root, f)) for f in files)
    return total


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", type=int, default=65536)
    ap.add_argument("--chunks", type=int, default=4096)
    ap.add_argument("--presets", nargs="+", default=["fbm", "marble"])
    ap.add_argument("--workers", nargs="+", type=int, default=[1, 2])
    ap.add_argument("--out", default="/tmp/proctex-bench-zarr")
    ap.add_argument("--loop-fraction", type=float, default=0.25)
    ap.add_argument("--min-free", type=float, default=4.0)
    a = ap.parse_args()

    import dask
    import distributed
    import zarr

    os.makedirs(a.out, exist_ok=True)
    n, c = a.size, a.chunks
    results = []
    print(f"size {n}^2, chunks {c}, dask {dask.__version__}, zarr {zarr.__version__}, "
          f"free {free_gib(a.out):.0f} GiB, load {load()}", flush=True)
    for name in a.presets:
        output = "height" if name == "fbm" else None
        tex = proctex.Texture.preset(name)
        samples = n * n
        path = os.path.join(a.out, f"{name}.zarr")

        # 1. the plain loop, one thread
        arr = proctex.dask.bake(tex, shape=(n, n), chunks=c, output=output)
        z = zarr.create_array(path, shape=arr.shape, chunks=arr.chunksize, dtype="f4", overwrite=True)
        tiles = [(y, x) for y in range(0, n, c) for x in range(0, n, c)]
        k = max(1, int(len(tiles) * a.loop_fraction))
        t_eval = 0.0
        t0 = time.perf_counter()
        for y, x in tiles[:k]:
            h, w = min(c, n - y), min(c, n - x)
            e0 = time.perf_counter()
            block = tex.bake(n, n, output=output, window=(x, y, w, h), threads=1)
            t_eval += time.perf_counter() - e0
            z[y:y + h, x:x + w] = block
        t_loop = (time.perf_counter() - t0) * len(tiles) / k
        t_eval *= len(tiles) / k
        size = zarr_size(path) * len(tiles) / k
        shutil.rmtree(path)
        results.append((name, "loop (1 thread)", t_loop, samples, f"eval {t_eval:.0f} s, "
                        f"{len(tiles[:k])}/{len(tiles)} tiles timed", load()))
        print(results[-1], f"zarr ~{size / 2**30:.1f} GiB", flush=True)

        # 2. Dask on 1 and 2 worker processes
        for workers in a.workers:
            with distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                          dashboard_address=None, silence_logs=40) as cluster, \
                    distributed.Client(cluster) as client:
                client.run(proctex.cache_info)  # workers up and proctex imported
                arr = proctex.dask.bake(tex, shape=(n, n), chunks=c, output=output)
                watch = Watch(path, a.min_free)
                t0 = time.perf_counter()
                fut = client.compute(arr.to_zarr(path, overwrite=True, compute=False))
                while not fut.done():
                    if watch.low:
                        fut.cancel()
                        break
                    time.sleep(0.5)
                dt = time.perf_counter() - t0
                watch.close()
                note = "ABANDONED: disk almost full" if watch.low else \
                    f"zarr {zarr_size(path) / 2**30:.1f} GiB"
                if not watch.low:
                    fut.result()
                shutil.rmtree(path, ignore_errors=True)
                results.append((name, f"dask {workers} worker(s)", dt, samples, note, load()))
                print(results[-1], flush=True)

    print()
    print("| texture | run | time (s) | M samples/s | vs loop | note | load |")
    print("|---|---|---|---|---|---|---|")
    for name, run, dt, s, note, ld in results:
        base = next(r[2] for r in results if r[0] == name and r[1].startswith("loop"))
        print(f"| {name} | {run} | {dt:.1f} | {s / dt / 1e6:.1f} | {base / dt:.2f}x | {note} | {ld} |")


if __name__ == "__main__":
    main()
