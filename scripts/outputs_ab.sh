#!/usr/bin/env bash
# Compares what the extra outputs cost in builds of lumina, by interleaved
# rounds: each round renders the scene with every binary, the color alone
# and then with every extra output (depth, normals, both ids, alpha), 20
# frames each on 2 threads (`--bench`, the frame into the framebuffer's
# planes). Prints every round, then per binary the minima over the rounds
# and their ratio, every output ÷ color.
#
#   scripts/outputs_ab.sh ROUNDS SCENE BIN...
#
#   python3 bench/run.py writes the 1080p dragon scene it times; or take
#   bench/dragon.toml.in with its @…@ fields filled in.
set -euo pipefail
[ $# -ge 3 ] || { sed -n '2,12p' "$0"; exit 2; }
rounds=$1 scene=$2
shift 2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
median_min() { grep -oE "median=[0-9.]+ min=[0-9.]+"; }
for r in $(seq "$rounds"); do
    for b in "$@"; do
        c=$("$b" render "$scene" -o "$out/c.png" --bench 20 --threads 2 | median_min)
        e=$("$b" render "$scene" -o "$out/c.png" --bench 20 --threads 2 --alpha \
            --depth "$out/d.npy" --normals "$out/n.npy" --ids "$out/i.npy" --triangle-ids "$out/t.npy" | median_min)
        echo "$r $b color $c every $e" | tee -a "$out/rounds"
    done
done
for b in "$@"; do
    grep -F " $b color " "$out/rounds" | awk -v b="$b" '
        { split($5, c, "="); split($8, e, "="); if (NR == 1 || c[2] < cm) cm = c[2]; if (NR == 1 || e[2] < em) em = e[2] }
        END { printf "%s: minima color %.2f ms, every output %.2f ms, ratio %.3f\n", b, cm, em, em / cm }'
done
