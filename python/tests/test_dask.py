"""proctex.dask: lazy bakes over tile-exact windows, to Zarr, on a real
process-based LocalCluster, surviving a killed worker.

Sizes: the big fbm comparison runs at 4096^2 (chunks 1024) by default and
at the issue's 16384^2 (chunks 4096, a 1 GiB CLI .npy in the temporary
folder) with PROCTEX_BIG=1, which CI sets (.ci/run).
"""

from __future__ import annotations

import os
import signal
import time

import numpy as np
import pytest

import proctex
import proctex.dask

# Test requirements (pip install "dask[distributed]" zarr): missing is an error, not a skip.
import dask.array as da
import distributed
import zarr  # noqa: F401  (to_zarr's backend)

from conftest import same_bits

BIG = os.environ.get("PROCTEX_BIG") == "1"


def test_lazy_bake_equals_the_bake_scalar_and_colour():
    tex = proctex.Texture.preset("marble")
    arr = proctex.dask.bake(tex, shape=(300, 500), chunks=128, seed=4)
    assert arr.shape == (300, 500, 3) and arr.dtype == np.float32
    assert arr.chunks == ((128, 128, 44), (128, 128, 128, 116), (3,))
    assert same_bits(arr.compute(scheduler="threads"), tex.bake(500, 300, seed=4))
    fbm = proctex.Texture.preset("fbm")
    h = proctex.dask.bake(fbm, shape=(257, 130), chunks=(64, 100), output="height", tileable=False)
    assert h.shape == (257, 130) and h.chunksize == (64, 100)
    assert same_bits(h.compute(scheduler="sync"), fbm.bake(130, 257, output="height"))
    # The same bake has the same keys (deterministic names).
    assert h.name == proctex.dask.bake(fbm, shape=(257, 130), chunks=(64, 100), output="height").name


def test_tileable_and_size_dependent_domains():
    tex = proctex.Texture.preset("fbm")
    arr = proctex.dask.bake(tex, shape=(64, 192), chunks=50, tileable=True, output="height")
    assert same_bits(arr.compute(scheduler="sync"), tex.bake(192, 64, tileable=True, output="height"))


def test_arguments_are_checked_at_once():
    tex = proctex.Texture.preset("fbm")
    with pytest.raises(proctex.DescriptionError):
        proctex.dask.bake(tex, shape=(64, 64), output="nope")
    with pytest.raises(proctex.DescriptionError):
        proctex.dask.bake(proctex.Texture.preset("mandelbrot"), shape=(64, 64), tileable=True)
    for bad in (dict(shape=(0, 4)), dict(shape=(4,)), dict(shape=(4, 4), chunks=0), dict(shape=(4, 4), seed=-1)):
        with pytest.raises(ValueError):
            proctex.dask.bake(tex, **bad)
    with pytest.raises(TypeError):
        proctex.dask.bake("fbm", shape=(4, 4))


def test_to_zarr_round_trips(tmp_path):
    tex = proctex.Texture.preset("clouds")
    arr = proctex.dask.bake(tex, shape=(200, 300), chunks=64, seed=1)
    arr.to_zarr(str(tmp_path / "c.zarr"))
    back = da.from_zarr(str(tmp_path / "c.zarr"))
    assert back.chunksize == (64, 64, 3)
    assert same_bits(back.compute(), tex.bake(300, 200, seed=1))


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=40
    )
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_cluster_bake_equals_the_cli_chunk_for_chunk(client, cli, tmp_path):
    n, chunk = (16384, 4096) if BIG else (4096, 1024)
    out = tmp_path / "fbm.npy"
    cli("bake", "fbm", "-o", out, "--size", f"{n}x{n}", "--output-name", "height", "-q")
    expected = np.load(out, mmap_mode="r")
    tex = proctex.Texture.preset("fbm")
    arr = client.persist(proctex.dask.bake(tex, shape=(n, n), chunks=chunk, output="height"))
    ny, nx = arr.numblocks
    for j in range(ny):
        for i in range(nx):
            block = arr.blocks[j, i].compute()
            ref = np.ascontiguousarray(expected[j * chunk:(j + 1) * chunk, i * chunk:(i + 1) * chunk])
            assert same_bits(block, ref), (j, i)
    # Each worker process compiled the description once for all its tiles.
    info = client.run(proctex.cache_info)
    assert all(misses <= 2 for (_, misses, _) in info.values()), info


def test_a_killed_worker_still_gives_the_whole_identical_array(client, cli, tmp_path):
    """Bakes a slow texture, hard-kills the worker holding the most finished
    tiles mid-run (its nanny starts a new one), and checks that Dask
    recomputes the lost tiles into the same bits as the CLI."""
    name, n, chunk = "sparse-convolution", 2048, 256
    out = tmp_path / "s.npy"
    cli("bake", name, "-o", out, "--size", f"{n}x{n}", "-q")
    expected = np.load(out)
    tex = proctex.Texture.preset(name)
    arr = client.persist(proctex.dask.bake(tex, shape=(n, n), chunks=chunk))
    futures = distributed.futures_of(arr)
    deadline = time.monotonic() + 120
    while sum(f.done() for f in futures) < 4 and time.monotonic() < deadline:
        time.sleep(0.02)
    done_at_kill = sum(f.done() for f in futures)
    held = client.has_what()
    victim = max(held, key=lambda w: len(held[w]))
    assert held[victim], "no worker holds a finished tile"
    pid = client.run(os.getpid, workers=[victim])[victim]
    os.kill(pid, signal.SIGKILL)
    while victim in client.scheduler_info()["workers"] and time.monotonic() < deadline:
        time.sleep(0.05)
    assert victim not in client.scheduler_info()["workers"], "the worker was not killed"
    got = arr.compute()
    assert same_bits(got, expected)
    # Killed mid-run: some tiles finished (and some of them lost), others not yet.
    assert 0 < done_at_kill < len(futures)
