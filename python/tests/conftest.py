"""Shared fixtures: the real `proctex` CLI binary, to compare against.

The binary is `$PROCTEX_CLI` when set, else `<target>/release/proctex` or
`<target>/debug/proctex` (`<target>` = `$CARGO_TARGET_DIR` or the
repository's `target/`), else it is built with `cargo build -p
proctex-cli`. Not finding or building it is an error, never a skip.
"""

from __future__ import annotations

import os
import pathlib
import subprocess

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def _find_cli() -> pathlib.Path:
    env = os.environ.get("PROCTEX_CLI")
    if env:
        p = pathlib.Path(env)
        if not p.is_file():
            raise RuntimeError(f"PROCTEX_CLI={env} is not a file")
        return p
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    for profile in ("release", "debug"):
        p = target / profile / "proctex"
        if p.is_file():
            return p
    subprocess.run(["cargo", "build", "-q", "-p", "proctex-cli"], cwd=REPO, check=True)
    return target / "debug" / "proctex"


@pytest.fixture(scope="session")
def cli():
    """Runs the proctex CLI: `cli("bake", "fbm", "-o", path, ...)`; returns
    the CompletedProcess (check=False, text output)."""
    exe = _find_cli()

    def run(*args, check=True):
        r = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True, cwd=REPO)
        if check and r.returncode != 0:
            raise AssertionError(f"proctex {' '.join(map(str, args))} failed:\n{r.stderr}")
        return r

    run.exe = exe
    return run


@pytest.fixture(scope="session")
def cli_npy(cli, tmp_path_factory):
    """Bakes with the CLI to a fresh .npy and loads it: `cli_npy(name,
    "--size", "64x48", ...)`."""
    d = tmp_path_factory.mktemp("cli")
    count = [0]

    def bake(name, *args, mmap=False):
        count[0] += 1
        out = d / f"out{count[0]}.npy"
        cli("bake", name, "-o", out, "-q", *args)
        return np.load(out, mmap_mode="r" if mmap else None)

    return bake


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal shape, dtype float32 and identical bits (NaN-safe)."""
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.dtype == b.dtype == np.float32 and np.array_equal(
        a.view(np.uint32), b.view(np.uint32)
    )
