"""Every example of docs/python.md and of README.md's "From Python" section
runs as written.

- ```python blocks run as scripts (each in a fresh interpreter, from a
  scratch folder that has the repository's ``docs/`` beside it, as from the
  repository root; the Dask example starts its own process-based cluster);
- ```sh blocks run under bash with the CLI under test first on PATH, except
  ``pip install ./python``: that is the command .ci/run builds the package
  under test with (checked here), and rebuilding the wheel inside a test
  would take minutes;
- the Slurm and Kubernetes one-liners (```text blocks: they need a
  scheduler) run under stand-in ``sbatch`` and ``kubectl`` commands that
  start every array task / indexed pod the way the scheduler does: once
  with a stand-in ``proctex`` that records its arguments (the 64 windows
  must tile the 65536^2 image exactly), and once scaled down by 1024 with
  the real CLI writing .npy tiles, which must assemble into the full bake.
"""

from __future__ import annotations

import json
import os
import pathlib
import re
import shlex
import subprocess
import sys

import numpy as np
import pytest

import proctex
from conftest import REPO, same_bits

FENCE = re.compile(r"^```(\w+)\n(.*?)^```", re.S | re.M)


def blocks(text: str, lang: str) -> list[str]:
    return [body for (kind, body) in FENCE.findall(text) if kind == lang]


def readme_python_section() -> str:
    text = (REPO / "README.md").read_text()
    start = text.index("\n## From Python\n")
    end = text.index("\n## ", start + 1)
    return text[start:end]


DOC = (REPO / "docs" / "python.md").read_text()
SOURCES = {"docs/python.md": DOC, "README.md": readme_python_section()}
PYTHON = [(f"{src}#{k}", b) for src, t in SOURCES.items() for k, b in enumerate(blocks(t, "python"))]
SH = [(f"{src}#{k}", b) for src, t in SOURCES.items() for k, b in enumerate(blocks(t, "sh"))]
PIP = "pip install ./python"


def test_the_docs_have_examples():
    assert len(PYTHON) >= 6 and len(SH) >= 3
    assert any("proctex.dask.bake" in b for _, b in PYTHON)


@pytest.fixture
def scratch(tmp_path):
    """A folder that looks like the repository root to the examples."""
    (tmp_path / "docs").symlink_to(REPO / "docs")
    return tmp_path


def env_with_cli(cli, extra_path=()):
    env = dict(os.environ)
    env["PATH"] = os.pathsep.join([*map(str, extra_path), str(pathlib.Path(cli.exe).parent), env["PATH"]])
    return env


@pytest.mark.parametrize("where,code", PYTHON, ids=[w for w, _ in PYTHON])
def test_python_examples_run(where, code, scratch, cli):
    script = scratch / "example.py"
    script.write_text(code)
    r = subprocess.run([sys.executable, str(script)], cwd=scratch, capture_output=True, text=True,
                       env=env_with_cli(cli), timeout=600)
    assert r.returncode == 0, f"{where} failed:\n{code}\n--- stderr:\n{r.stderr}"
    # Values the text shows in comments next to print() calls.
    if "DescriptionError" in code:
        assert "5 1 unknown_key node `n` (perlin): unknown key `octavs`" in r.stdout, r.stdout
        assert "did you mean 'marble'?" in r.stdout, r.stdout
    # Nothing left behind (the Dask example removes its planet.zarr).
    assert sorted(p.name for p in scratch.iterdir()) == ["docs", "example.py"]


@pytest.mark.parametrize("where,code", SH, ids=[w for w, _ in SH])
def test_sh_examples_run(where, code, scratch, cli):
    lines = [line.split("#")[0].strip() for line in code.splitlines()]
    lines = [line for line in lines if line]
    runnable = [line for line in lines if line != PIP]
    if len(runnable) < len(lines):
        # The package under test was installed by exactly this command.
        ci = (REPO / ".ci" / "run").read_text()
        assert re.search(r'pip" install -q \./python\n', ci), "CI no longer runs `pip install ./python`"
        assert proctex.__version__ in (REPO / "python" / "pyproject.toml").read_text()
    for line in runnable:
        r = subprocess.run(["bash", "-euo", "pipefail", "-c", line], cwd=scratch, capture_output=True,
                           text=True, env=env_with_cli(cli), timeout=600)
        assert r.returncode == 0, f"{where}: `{line}` failed:\n{r.stderr}"
    if "-o tile.png" in code:
        png = (scratch / "tile.png").read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n"
        w, h = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
        assert (w, h) == (512, 512)


# --- the Slurm and Kubernetes one-liners ----------------------------------------

SCHEDULER_LINES = [line for b in blocks(DOC, "text") for line in b.splitlines()
                   if line.startswith(("sbatch ", "kubectl "))]

# `sbatch --array=A-B --wrap CMD`: runs CMD once per task with SLURM_ARRAY_TASK_ID.
FAKE_SBATCH = r'''
import os, subprocess, sys
args = sys.argv[1:]
lo, hi = next(a for a in args if a.startswith("--array=")).split("=")[1].split("-")
cmd = args[args.index("--wrap") + 1]
for i in range(int(lo), int(hi) + 1):
    subprocess.run(["sh", "-c", cmd], env={**os.environ, "SLURM_ARRAY_TASK_ID": str(i)}, check=True)
'''

# `kubectl apply -f -`: an Indexed Job from stdin; runs each pod's command with
# JOB_COMPLETION_INDEX (and the /out volume mapped to $FAKE_OUT).
FAKE_KUBECTL = r'''
import json, os, subprocess, sys
assert sys.argv[1:] == ["apply", "-f", "-"], sys.argv
job = json.load(sys.stdin)
assert job["apiVersion"] == "batch/v1" and job["kind"] == "Job", job
spec = job["spec"]
assert spec["completionMode"] == "Indexed" and spec["template"]["spec"]["restartPolicy"] == "Never"
(container,) = spec["template"]["spec"]["containers"]
for i in range(spec["completions"]):
    cmd = [c.replace("/out/", os.environ["FAKE_OUT"] + "/") for c in container["command"]]
    subprocess.run(cmd, env={**os.environ, "JOB_COMPLETION_INDEX": str(i)}, check=True)
'''

# Records its arguments, one JSON line per call.
FAKE_PROCTEX = r'''
import json, os, sys
with open(os.environ["PROCTEX_LOG"], "a") as f:
    f.write(json.dumps(sys.argv[1:]) + "\n")
'''


def stand_ins(d: pathlib.Path, with_proctex: bool) -> pathlib.Path:
    d.mkdir()
    tools = {"sbatch": FAKE_SBATCH, "kubectl": FAKE_KUBECTL}
    if with_proctex:
        tools["proctex"] = FAKE_PROCTEX
    for name, body in tools.items():
        p = d / name
        p.write_text(f"#!{sys.executable}\n{body}")
        p.chmod(0o755)
    return d


def test_there_is_one_slurm_and_one_kubernetes_line():
    assert [line.split()[0] for line in SCHEDULER_LINES] == ["sbatch", "kubectl"]


@pytest.mark.parametrize("line", SCHEDULER_LINES, ids=["slurm", "kubernetes"])
def test_scheduler_lines_tile_the_image(line, tmp_path, cli):
    # 1. As written: 64 calls whose windows tile the 65536^2 image exactly.
    log = tmp_path / "calls.jsonl"
    env = env_with_cli(cli, [stand_ins(tmp_path / "bin", True)])
    env.update(PROCTEX_LOG=str(log), FAKE_OUT=str(tmp_path))
    subprocess.run(["bash", "-c", line], cwd=tmp_path, env=env, check=True, timeout=120)
    calls = [json.loads(c) for c in log.read_text().splitlines()]
    assert len(calls) == 64
    cover = np.zeros((8, 8), np.int32)
    outs = set()
    for args in calls:
        assert args[:2] == ["bake", "marble"]
        opt = dict(zip(args[2::2], args[3::2]))
        assert opt["--virtual-size"] == "65536x65536"
        x0, y0, w, h = map(int, opt["--window"].split(","))
        assert (w, h) == (8192, 8192) and x0 % 8192 == 0 and y0 % 8192 == 0
        cover[y0 // 8192, x0 // 8192] += 1
        outs.add(opt["-o"])
    assert (cover == 1).all() and len(outs) == 64

    # 2. Scaled down by 1024 (8x8 tiles of a 64x64 image) with the real CLI
    # writing .npy tiles: they assemble into the full bake.
    small = line.replace("65536", "64").replace("8192", "8").replace(".png", ".npy")
    env = env_with_cli(cli, [stand_ins(tmp_path / "bin2", False)])
    env.update(FAKE_OUT=str(tmp_path / "out"))
    (tmp_path / "out").mkdir()
    subprocess.run(["bash", "-c", small], cwd=tmp_path / "out", env=env, check=True, timeout=600,
                   capture_output=True)
    full = tmp_path / "full.npy"
    cli("bake", "marble", "--size", "64x64", "-o", full, "-q")
    expected = np.load(full)
    got = np.zeros_like(expected)
    for i in range(64):
        y, x = i // 8 * 8, i % 8 * 8
        got[y:y + 8, x:x + 8] = np.load(tmp_path / "out" / f"tile-{i}.npy")
    assert same_bits(got, expected)


def test_scheduler_lines_are_single_lines():
    """What the text calls one line is one shell line (no continuation)."""
    for line in SCHEDULER_LINES:
        assert not line.endswith("\\") and shlex.split(line)
