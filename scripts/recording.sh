#!/usr/bin/env bash
# The README's recording of `lumina view`: opens the bunny (examples/) in a
# window under Xvfb, orbits it, selects flat, Gouraud and Phong shading
# (1 2 3), splits the window into the three (s), moves the light (l, then
# drag), screenshots the window after each step has settled (its exact
# frame shown), and makes an animated GIF of the screenshots with
# ImageMagick.
#
#   scripts/recording.sh BIN [OUT.gif]    (default docs/view.gif)
#
# BIN is a lumina built with --features viewer; the script builds nothing.
# Needs Xvfb, xdotool and ImageMagick (import, convert).
set -euo pipefail
[ $# -ge 1 ] || { sed -n '2,12p' "$0"; exit 2; }
bin=$(realpath "$1")
root=$(cd "$(dirname "$0")/.." && pwd)
gif=$(realpath -m "${2:-$root/docs/view.gif}")
size=480x360
out=$(mktemp -d)
trap 'kill "$view" "$xvfb" 2>/dev/null || true; rm -rf "$out"' EXIT
Xvfb -displayfd 3 -screen 0 800x600x24 -nolisten tcp -noreset 3>"$out/display" 2>/dev/null &
xvfb=$!
until grep -q . "$out/display" 2>/dev/null; do sleep 0.05; done
export DISPLAY=:$(cat "$out/display")
(cd "$out" && exec "$bin" view "$root/examples/bunny.toml" --size "$size" --log 2>"$out/log") &
view=$!
until grep -q "frame gen=1 exact" "$out/log" 2>/dev/null; do sleep 0.05; done
win=$(xdotool search --onlyvisible --name 'bunny\.toml' | head -1)
xdotool windowfocus --sync "$win"
eval "$(xdotool getwindowgeometry --shell "$win")"
crop=${WIDTH}x${HEIGHT}+$X+$Y

# Waits until the events after log line $1 are handled and the exact frame
# of the last view they asked for is shown.
settle() {
    local g=""
    until [ -n "$g" ]; do
        sleep 0.05
        g=$(tail -n +"$(($1 + 1))" "$out/log" | grep -oE "event .* gen=[0-9]+" | tail -1 | grep -oE "[0-9]+$" || true)
    done
    until grep -q "frame gen=$g exact" "$out/log"; do sleep 0.02; done
    # The X server draws what the window sent in its own time.
    sleep 0.15
}
n=0
shot() { # DELAY (1/100 s)
    n=$((n + 1))
    import -window root -crop "$crop" +repage "$out/$(printf %03d $n)-$1.png"
}
mark() { wc -l <"$out/log"; }
press() { # KEY: waits for its frame, no screenshot
    local m
    m=$(mark)
    xdotool key "$1"
    settle "$m"
}
key() { # KEY DELAY
    press "$1"
    shot "$2"
}
drag() { # DX DY STEPS DELAY: a left drag from the middle in STEPS moves
    local m i x=$((WIDTH / 2)) y=$((HEIGHT / 2))
    xdotool mousemove --window "$win" "$x" "$y" mousedown 1
    for i in $(seq "$3"); do
        m=$(mark)
        x=$((x + $1)) y=$((y + $2))
        xdotool mousemove --window "$win" "$x" "$y"
        settle "$m"
        shot "$4"
    done
    xdotool mouseup 1
}

shot 100
drag 15 0 8 8
drag 0 8 3 8
drag -15 -8 5 8
key 1 120
key 2 120
key 3 120
key s 150
press l
drag 12 -5 6 10
drag -12 5 9 10
press s
press l
key r 150

convert -loop 0 $(for f in "$out"/[0-9]*.png; do d=${f##*-}; echo "-delay ${d%.png} $f"; done) \
    -colors 128 -layers Optimize "$gif"
echo "$gif: $n frames, $(stat -c %s "$gif") bytes"
