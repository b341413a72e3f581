#!/usr/bin/env bash
# Measures `lumina view` under Xvfb from its --log lines: how long after a
# handled drag event the first frame of that view and its exact frame are
# shown, and how many frames a second a continuous drag gets.
#
#   scripts/view_latency.sh BIN SCENE WxH steps [N]    N separate drags (default 20)
#   scripts/view_latency.sh BIN SCENE WxH follow [N]   one drag of N moves (default 300)
#
# BIN is a lumina built with --features viewer. `steps`: each drag is mouse
# down, one move of 12 pixels, mouse up, 1.5 s apart; prints, per drag, the
# times from the event's line to the first frame and to the exact frame of
# its generation, then min / median / max. `follow`: one left drag of N
# moves of 3 pixels, 10 ms apart; prints the moves handled and the frames
# shown per second between the first and the last move's line.
set -euo pipefail
[ $# -ge 4 ] || { sed -n '2,14p' "$0"; exit 2; }
bin=$1 scene=$2 size=$3 mode=$4
out=$(mktemp -d)
trap 'kill "$view" "$xvfb" 2>/dev/null || true; rm -rf "$out"' EXIT
w=${size%x*} h=${size#*x}
Xvfb -displayfd 3 -screen 0 "$((w + 200))x$((h + 200))x24" -nolisten tcp -noreset 3>"$out/display" 2>/dev/null &
xvfb=$!
until grep -q . "$out/display" 2>/dev/null; do sleep 0.05; done
export DISPLAY=:$(cat "$out/display")
"$bin" view "$scene" --size "$size" --log 2>"$out/log" &
view=$!
until grep -q "frame gen=1 exact" "$out/log"; do sleep 0.05; done
win=$(xdotool search --onlyvisible --name "lumina" | head -1)
xdotool windowfocus --sync "$win"
cx=$((w / 2)) cy=$((h / 2))
case $mode in
steps)
    for i in $(seq "${5:-20}"); do
        dx=$(( i % 2 ? 12 : -12 ))
        xdotool mousemove --window "$win" "$cx" "$cy" mousedown 1 \
            mousemove --window "$win" "$((cx + dx))" "$cy" mouseup 1
        sleep 1.5
    done
    ;;
follow)
    n=${5:-300}
    args=(mousemove --window "$win" 20 "$cy" mousedown 1)
    for i in $(seq "$n"); do args+=(mousemove_relative -- 3 0 sleep 0.01); done
    xdotool "${args[@]}" mouseup 1
    sleep 2
    ;;
*) echo "mode: steps or follow" >&2; exit 2 ;;
esac
kill "$view"
[ -z "${VIEW_LOG:-}" ] || cp "$out/log" "$VIEW_LOG"
python3 - "$mode" "$out/log" <<'EOF'
import re, statistics, sys
mode, log = sys.argv[1], open(sys.argv[2]).read().splitlines()
t = lambda l: float(re.search(r"t_ms=([0-9.]+)", l).group(1))
gen = lambda l: int(re.search(r"gen=(\d+)", l).group(1))
events = [l for l in log if " event drag " in l]
frames = [l for l in log if " frame gen=" in l]
if mode == "steps":
    first, exact = [], []
    for e in events:
        g, te = gen(e), t(e)
        mine = [f for f in frames if gen(f) == g]
        ex = [f for f in mine if " exact" in f]
        if not mine or not ex:
            print(f"gen={g}: no frame"); continue
        first.append(t(mine[0]) - te); exact.append(t(ex[0]) - te)
        kind = "preview" if " preview" in mine[0] else "exact"
        print(f"gen={g} first ({kind}) {first[-1]:.1f} ms, exact {exact[-1]:.1f} ms")
    for name, v in (("first frame", first), ("exact frame", exact)):
        print(f"{name}: n={len(v)} min {min(v):.1f} median {statistics.median(v):.1f} max {max(v):.1f} ms")
else:
    t0, t1 = t(events[0]), t(events[-1])
    shown = [f for f in frames if t0 <= t(f) <= t1]
    gens = {gen(f) for f in shown}
    s = (t1 - t0) / 1000
    print(f"{len(events)} moves handled in {s:.2f} s ({len(events) / s:.1f}/s); "
          f"{len(shown)} frames shown ({len(shown) / s:.1f}/s), {len(gens)} views ({len(gens) / s:.1f}/s)")
    ms = [float(re.search(r"render_ms=([0-9.]+)", f).group(1)) for f in shown]
    if ms:
        print(f"render_ms of those frames: min {min(ms):.1f} median {statistics.median(ms):.1f} max {max(ms):.1f}")
EOF
