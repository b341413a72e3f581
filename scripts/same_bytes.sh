#!/usr/bin/env bash
# Checks that a build renders every scene of a folder to the same bytes as
# another build, with and without the AVX2 kernels (LUMINA_NO_AVX2=1): for
# changes meant to be pure speed.
#
#   scripts/same_bytes.sh BEFORE AFTER [SCENES_FOLDER]
#
#   scripts/same_bytes.sh /tmp/before target/release/lumina ../shared/oracle/scenes
set -euo pipefail
[ $# -ge 2 ] || { sed -n '2,8p' "$0"; exit 2; }
before=$1 after=$2 folder=${3:-examples}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
renders=0 differ=0
for scene in "$folder"/*.toml; do
    for kernels in avx2 baseline; do
        env=()
        [ "$kernels" = baseline ] && env=(LUMINA_NO_AVX2=1)
        env "${env[@]}" "$before" render "$scene" -o "$out/a.png" 2>/dev/null || { echo "before failed: $scene"; continue; }
        env "${env[@]}" "$after" render "$scene" -o "$out/b.png" 2>/dev/null || { echo "after failed: $scene"; differ=$((differ + 1)); continue; }
        renders=$((renders + 1))
        cmp -s "$out/a.png" "$out/b.png" || { echo "differs: $scene ($kernels)"; differ=$((differ + 1)); }
    done
done
echo "$renders renders compared, $differ differ"
[ "$differ" -eq 0 ]
