#!/usr/bin/env bash
# Counts the instructions of each stage of a frame with cachegrind: exact and
# free of a shared machine's drift, unlike times. One thread, `--bench N`,
# so N + 2 frames (the image, a warm-up and N timed ones); prints millions
# of instructions per frame for the fast path's kernels, and apart the
# 8-bit encoding that only the image's frame does. Needs valgrind.
#
#   scripts/instructions.sh BIN [SCENE] [N]
#
#   scripts/instructions.sh target/release/lumina ../shared/oracle/scenes/dragon_full.toml
set -euo pipefail
[ $# -ge 1 ] || { sed -n '2,10p' "$0"; exit 2; }
bin=$1 scene=${2:-examples/dragon.toml} n=${3:-3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file="$out/cg" \
    "$bin" render "$scene" --bench "$n" --threads 1 -o "$out/x.png" >/dev/null 2>&1
cg_annotate --auto=no --show-percs=no --threshold=0 "$out/cg" | FRAMES=$((n + 2)) python3 -c '
import collections, os, re, sys
per_fn = collections.Counter()
for line in sys.stdin:
    m = re.match(r"\s*([\d,]+)\s+\S.*?:(.*)$", line)
    if m:
        per_fn[m.group(2).split(" [")[0]] += int(m.group(1).replace(",", ""))
# The shading includes its batch lighting, out of line in the AVX2 build.
stages = [("shading", ("shade_tile", "Batch::light", "Batch<_>::light")), ("finding the visible", ("find_visible",)),
          ("grouping samples", ("group_samples",)), ("rasterization", ("tile::rasterize",)),
          ("setup and binning", ("set_up_chunk",)), ("vertex stage", ("vertex::",))]
frames = int(os.environ["FRAMES"])
for name, keys in stages:
    total = sum(v for f, v in per_fn.items() if any(k in f for k in keys))
    print(f"{name:30s} {total / frames / 1e6:8.1f} M per frame")
encode = sum(v for f, v in per_fn.items() if "encode_sample" in f)
label = "8-bit encoding, image only"
print(f"{label:30s} {encode / 1e6:8.1f} M")
whole = "whole run"
print(f"{whole:30s} {sum(per_fn.values()) / 1e6:8.1f} M")
'
