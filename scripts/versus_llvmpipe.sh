#!/usr/bin/env bash
# lumina against Mesa's llvmpipe (the oracle's glref.py) on the same scenes,
# by interleaved rounds: each round renders every scene with lumina and then
# with llvmpipe, back to back, so that a shared machine's drift hits both
# alike. Prints each round's medians and ratio, then per scene the medians
# over the rounds of lumina's frame, llvmpipe's frame and the ratio.
#
#   scripts/versus_llvmpipe.sh ROUNDS BIN SCENE...
#   scripts/versus_llvmpipe.sh 5 target/release/lumina ../shared/oracle/scenes/dragon_full.toml
#
# FRAMES (default 10) sets `--bench` for both; THREADS (default 2) lumina's
# threads and llvmpipe's LP_NUM_THREADS; GLREF the oracle's glref.py
# (default ../shared/oracle/glref.py).
set -euo pipefail
[ $# -ge 3 ] || { sed -n '2,14p' "$0"; exit 2; }
rounds=$1 bin=$2
shift 2
frames=${FRAMES:-10} threads=${THREADS:-2} glref=${GLREF:-../shared/oracle/glref.py}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for round in $(seq "$rounds"); do
    for scene in "$@"; do
        ours=$("$bin" render "$scene" --bench "$frames" --threads "$threads" -o "$out/l.png" | grep -o 'median=[0-9.]*' | cut -d= -f2)
        theirs=$(python3 "$glref" "$scene" --bench "$frames" --threads "$threads" -o "$out/g.png" 2>/dev/null | grep -o 'median=[0-9.]*' | cut -d= -f2)
        echo "$round $(basename "$scene") $ours $theirs"
    done
done | awk '
    function median(s,   a, n, i, j, t) {
        n = split(s, a, " ")
        for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (a[j] + 0 < a[i] + 0) { t = a[i]; a[i] = a[j]; a[j] = t }
        return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
    }
    { printf "round %s  %-28s lumina %8.2f ms  llvmpipe %8.2f ms  %6.2fx\n", $1, $2, $3, $4, $4 / $3
      if (!($2 in seen)) order[++n] = $2
      seen[$2] = 1; l[$2] = l[$2] " " $3; g[$2] = g[$2] " " $4; r[$2] = r[$2] " " ($4 / $3) }
    END { for (i = 1; i <= n; i++) { k = order[i]
              printf "%-28s medians: lumina %.2f ms, llvmpipe %.2f ms, ratio %.2fx (rounds:%s)\n", k, median(l[k]), median(g[k]), median(r[k]), r[k] } }'
