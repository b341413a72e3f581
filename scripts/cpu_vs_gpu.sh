#!/usr/bin/env bash
# Renders every scene of the given folders with --backend cpu and --backend
# gpu (a build with --features gpu) and prints, per scene, the share of
# pixels within ±1 and the largest difference (compare.py: numpy + Pillow).
#
#   scripts/cpu_vs_gpu.sh BIN COMPARE_PY FOLDER...
#
#   scripts/cpu_vs_gpu.sh target/release/lumina ../shared/oracle/compare.py ../shared/oracle/scenes examples
set -euo pipefail
[ $# -ge 3 ] || { sed -n '2,9p' "$0"; exit 2; }
bin=$1 compare=$2
shift 2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
worst=100
for folder in "$@"; do
    for scene in "$folder"/*.toml; do
        "$bin" render "$scene" -o "$out/cpu.png"
        "$bin" render "$scene" -o "$out/gpu.png" --backend gpu
        line=$(python3 "$compare" "$out/cpu.png" "$out/gpu.png" --tol 1)
        printf '%-50s %s\n' "$scene" "$line"
        share=$(sed 's/.*within_tol=\([0-9.]*\)%.*/\1/' <<<"$line")
        worst=$(python3 -c "print(min($worst, $share))")
    done
done
echo "lowest share within ±1: $worst %"
