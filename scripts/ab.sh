#!/usr/bin/env bash
# Compares builds of lumina on one scene by interleaved runs: each round runs
# every binary once, in turn, so that a shared machine's drift hits them
# alike. Prints, per binary, the minimum over the rounds of the frame's
# median and of each stage's median (`--timings`), and every round's frame.
#
#   scripts/ab.sh ROUNDS THREADS SCENE BIN...
#
#   cp target/release/lumina /tmp/before   # then change, build, and:
#   scripts/ab.sh 8 1 ../shared/oracle/scenes/dragon_full.toml /tmp/before target/release/lumina
#
# FRAMES (default 8) sets `--bench`. The minimum is the fair comparison on a
# busy machine; docs/PERFORMANCE.md says how the figures were used.
set -euo pipefail
[ $# -ge 4 ] || { sed -n '2,13p' "$0"; exit 2; }
rounds=$1 threads=$2 scene=$3
shift 3
frames=${FRAMES:-8}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for _ in $(seq "$rounds"); do
    for bin in "$@"; do
        log=$("$bin" render "$scene" --bench "$frames" --threads "$threads" --timings -o "$out/ab.png" 2>&1)
        frame=$(grep -o 'median=[0-9.]*' <<<"$log" | cut -d= -f2)
        line=$(grep 'vertex stage' <<<"$log" | head -1)
        stage() { grep -o "$1 [0-9.]* ms" <<<"$line" | grep -o '[0-9.]*' || echo 0; }
        stages="$(stage 'vertex stage') $(stage 'setup and binning') $(stage 'rasterization') $(stage 'shading') $(stage 'occlusion test')"
        echo "$bin $frame $stages"
    done
done | awk '
    { k = $1; seen[k] = 1; all[k] = all[k] " " $2
      for (j = 2; j <= 7; j++) if (!((k, j) in m) || $j < m[k, j]) m[k, j] = $j }
    END { for (k in seen) printf "%s\n  frame %s ms | vertex %s, setup %s, rasterization %s, shading %s, occlusion test %s ms\n  frames:%s\n",
                                   k, m[k, 2], m[k, 3], m[k, 4], m[k, 5], m[k, 6], m[k, 7], all[k] }'
