#!/usr/bin/env python3
"""Regenerates colorsys_reference.txt, the reference table of tests/color_reference.rs.

Run once with CPython 3.11 (`python3 tests/data/colorsys_reference.py > tests/data/colorsys_reference.txt`).
Each line: kind, the three inputs, the three outputs, all as Python's repr (shortest round trip).
Kinds: rgb>hsv, rgb>hls, rgb>yiq (inputs r g b), hsv>rgb, hls>rgb (inputs H in degrees, then
S V or L S). colorsys hue is a fraction of a turn: the table holds it times 360.
"""
import colorsys
import random
import sys

assert sys.version_info[:2] == (3, 11), "the YIQ coefficients are CPython 3.11's"
random.seed(20261212)
special = [(0, 0, 0), (1, 1, 1), (0.5, 0.5, 0.5), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0),
           (0, 1, 1), (1, 0, 1), (0.2, 0.4, 0.6), (0.6, 0.4, 0.2), (1, 0.5, 0.5), (0.25, 0.75, 0.25),
           (0.9999999, 1, 1), (0.1, 0.1, 0.1000001)]
colors = [tuple(map(float, c)) for c in special] + [
    (random.random(), random.random(), random.random()) for _ in range(200)]
for r, g, b in colors:
    h, s, v = colorsys.rgb_to_hsv(r, g, b)
    print("rgb>hsv", repr(r), repr(g), repr(b), repr(h * 360), repr(s), repr(v))
    h, l, s = colorsys.rgb_to_hls(r, g, b)
    print("rgb>hls", repr(r), repr(g), repr(b), repr(h * 360), repr(l), repr(s))
    y, i, q = colorsys.rgb_to_yiq(r, g, b)
    print("rgb>yiq", repr(r), repr(g), repr(b), repr(y), repr(i), repr(q))
polar = [(0.0, 1.0, 1.0), (60.0, 1.0, 0.5), (359.9, 0.5, 0.5), (180.0, 0.0, 0.3)] + [
    (random.random() * 360, random.random(), random.random()) for _ in range(200)]
for hd, a, b in polar:
    print("hsv>rgb", repr(hd), repr(a), repr(b), *map(repr, colorsys.hsv_to_rgb(hd / 360, a, b)))
    print("hls>rgb", repr(hd), repr(a), repr(b), *map(repr, colorsys.hls_to_rgb(hd / 360, a, b)))
