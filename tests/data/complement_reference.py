#!/usr/bin/env python3
"""Regenerates complement_reference.txt, the reference table of tests/color_reference.rs.

Run with CPython 3.11 (`python3 tests/data/complement_reference.py > tests/data/complement_reference.txt`).
Each line: the color r g b, then its complement white minus the color (RGB), then through
colorsys's HSV with the hue turned by half a turn, then through colorsys's HLS likewise, back
in RGB: twelve numbers, as Python's repr (shortest round trip).
"""
import colorsys
import random

random.seed(20261223)
special = [(0.8, 0.6, 0.4), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0), (0.5, 0.5, 0.5),
           (0, 0, 0), (1, 1, 1), (0.2, 0.4, 0.6), (1, 0.5, 0.5), (0.25, 0.75, 0.25)]
colors = [tuple(map(float, c)) for c in special] + [
    (random.random(), random.random(), random.random()) for _ in range(2000)]
for r, g, b in colors:
    rgb = (1 - r, 1 - g, 1 - b)
    h, s, v = colorsys.rgb_to_hsv(r, g, b)
    hsv = colorsys.hsv_to_rgb((h + 0.5) % 1.0, s, v)
    h, l, s = colorsys.rgb_to_hls(r, g, b)
    hls = colorsys.hls_to_rgb((h + 0.5) % 1.0, l, s)
    print(*map(repr, (r, g, b, *rgb, *hsv, *hls)))
