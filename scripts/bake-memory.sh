#!/usr/bin/env bash
# Peak resident memory of a huge streamed bake (issue: 32768 x 32768 16-bit
# PNG in well under 1 GiB). Not a test: it takes minutes. Usage:
#   scripts/bake-memory.sh [SIZE] [OUT_DIR] [EXT]
# EXT is png (16-bit, default), exr (32-bit float) or npy (f32); the scalar
# output is baked. Prints the peak RSS reported by /usr/bin/time -v.
set -euo pipefail
size=${1:-32768}
out=${2:-${TMPDIR:-/tmp}}
ext=${3:-png}
depth=()
if [ "$ext" = png ]; then depth=(--depth 16); fi
cd "$(dirname "$0")/.."
cargo build --release -q -p proctex-cli
desc="$out/bake-memory.toml"
cat > "$desc" <<'TOML'
version = 1
scale = 64.0
output = "height"

[nodes.n]
type = "perlin"

[nodes.height]
type = "remap"
input = "n"
TOML
/usr/bin/time -v target/release/proctex bake "$desc" -o "$out/bake-memory.$ext" \
  --size "${size}x${size}" "${depth[@]}" --quiet 2> "$out/bake-memory.time"
grep -E 'Maximum resident|Elapsed' "$out/bake-memory.time"
ls -l "$out/bake-memory.$ext"
rm -f "$out/bake-memory.$ext"
