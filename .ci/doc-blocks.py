#!/usr/bin/env python3
"""Runs every ```sh block of README.md and docs/*.md as a user would paste it.

Each file's blocks run top to bottom in one fresh scratch folder (so a block
may use what an earlier block of the same file wrote), under `bash -euo
pipefail`, with the repository's `docs/`, `python/`, `web/` and `fuzz/`
linked in (the documents use paths relative to the repository root) and the
CLI built by CI on PATH as `proctex`. A failing line fails CI with the file
and block named.

Blocks that show something to read rather than to paste are fenced ```text
in the documents. The lines below are not run here because .ci/run runs them
itself, or because they run for hours by design; each says why.
"""
import os
import pathlib
import re
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent

# Exact lines (comments stripped) run elsewhere or too long to run here.
NOT_HERE = {
    "cargo test --workspace": ".ci/run runs it first",
    "pip install ./python": ".ci/run builds and installs the wheel (ci profile)",
    "(cd web && npm ci && npm run build)": "rewrites web/dist/; .ci/run runs `npm run check` instead",
    "(cd web && npm run check)": ".ci/run runs it",
    "cargo test -p proctex-cli --no-run": ".ci/run builds the same binary (cargo test --workspace --no-run)",
    "cd fuzz && cargo +nightly fuzz build -O -s none": ".ci/run builds the same fuzz targets (stage \"fuzz smoke pass\")",
    "(cd web && npm ci && npm test)": ".ci/run runs the browser tests",
}
# Files whose blocks are benchmark or fuzzing recipes (hours of CPU, numbers
# that are only worth something on a quiet machine).
NOT_HERE_FILES = {
    "docs/bench.md": "benchmark recipes (cargo bench, callgrind): hours, and only meaningful on a quiet machine",
}
NOT_HERE_PREFIX = {
    "cd fuzz && cargo +nightly fuzz run": "a 5-minute fuzzing session on the nightly toolchain",
}


def blocks(text):
    return re.findall(r"^```(?:sh|bash|shell)\n(.*?)^```", text, re.S | re.M)


def command(line):
    return re.sub(r"\s+#.*$", "", line).strip()


def main():
    binary = pathlib.Path(sys.argv[1]).resolve()
    bindir = tempfile.mkdtemp(prefix="proctex-bin-")
    os.symlink(binary, os.path.join(bindir, "proctex"))
    env = dict(os.environ, PATH=bindir + os.pathsep + os.environ["PATH"])
    # `cargo run` lines build into the repository's target folder, as they
    # would for a user at the repository root.
    env.setdefault("CARGO_TARGET_DIR", str(ROOT / "target"))
    files = [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))
    ran = skipped = 0
    for f in files:
        rel = f.relative_to(ROOT).as_posix()
        found = blocks(f.read_text())
        if not found:
            continue
        if rel in NOT_HERE_FILES:
            print(f"-- {rel}: {len(found)} block(s) not run: {NOT_HERE_FILES[rel]}")
            skipped += len(found)
            continue
        work = tempfile.mkdtemp(prefix="proctex-docs-")
        for name in ["docs", "python", "web", "fuzz", "crates", "Cargo.toml", "Cargo.lock"]:
            os.symlink(ROOT / name, os.path.join(work, name))
        for k, block in enumerate(found, 1):
            lines = []
            for line in block.splitlines():
                c = command(line)
                why = NOT_HERE.get(c) or next(
                    (w for p, w in NOT_HERE_PREFIX.items() if c.startswith(p)), None
                )
                if why:
                    print(f"-- {rel} block {k}: not run here ({why}): {c}")
                    skipped += 1
                    continue
                lines.append(line)
            script = "\n".join(lines).strip()
            if not script:
                continue
            print(f"== {rel} block {k}", flush=True)
            r = subprocess.run(
                ["bash", "-euo", "pipefail", "-c", script],
                cwd=work,
                env=env,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.PIPE,
                text=True,
            )
            if r.returncode != 0:
                sys.stderr.write(r.stderr[-4000:])
                sys.exit(f"error: {rel} block {k} failed (exit {r.returncode}):\n{script}")
            ran += 1
    print(f"doc blocks: {ran} ran, {skipped} lines/blocks run elsewhere (listed above)")


if __name__ == "__main__":
    main()
