#!/usr/bin/env python3
"""Regenerates spectral_reference.txt, the reference values of tests/spectral.rs, with
colour-science (which lumina's own code does not use):

    python3 -m venv /tmp/cs && /tmp/cs/bin/pip install colour-science==0.4.6
    /tmp/cs/bin/python tests/data/spectral_reference.py > tests/data/spectral_reference.txt

Every color is colour.sd_to_XYZ (method "Integration", the spectra and observer aligned to
360-830 nm by 5 nm, as lumina's default grid) of a perfect or tabulated reflector under the
light, normalized to Y = 1 for the perfect reflector, then colour's XYZ to linear sRGB.
Lines: `light NAME r g b` (a light's normalized color), `reflectance NAME LIGHT r g b`, and
`table NAME nm:value,...` (the spectra the test renders).
"""
import warnings

warnings.filterwarnings("ignore")
import colour  # noqa: E402
import numpy as np  # noqa: E402

SHAPE = colour.SpectralShape(360, 830, 5)
CMFS = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"].copy().align(SHAPE)
SRGB = colour.RGB_COLOURSPACES["sRGB"]
WL = SHAPE.wavelengths


def rgb_under(reflectance, light):
    xyz = colour.sd_to_XYZ(reflectance.copy().align(SHAPE), CMFS, light.copy().align(SHAPE), method="Integration")
    return colour.XYZ_to_RGB(xyz / 100, SRGB, apply_cctf_encoding=False)


def sd(values, name):
    return colour.SpectralDistribution(dict(zip(WL, values)), name=name)


ONE = sd(np.ones(len(WL)), "one")
LIGHTS = {n: colour.SDS_ILLUMINANTS[k] for n, k in
          [("D65", "D65"), ("D50", "D50"), ("A", "A"), ("E", "E"), ("F2", "FL2"), ("F7", "FL7"), ("F11", "FL11")]}
LIGHTS["blackbody2856"] = colour.sd_blackbody(2856, colour.SpectralShape(300, 900, 1))
for name, light in LIGHTS.items():
    print("light", name, *map(repr, rgb_under(ONE, light)))

# A smooth orange reflectance, tabulated every 10 nm.
orange_wl = np.arange(360, 831, 10)
orange = 0.1 + 0.75 / (1 + np.exp(-(orange_wl - 580) / 25.0))
tables = {"orange": (orange_wl, orange)}

# A metameric pair: a smooth reflectance, and it plus a metameric black (a wave projected
# out of the span of D65 times the observer), both within 0..1.
d65 = LIGHTS["D65"].copy().align(SHAPE).values
basis = (CMFS.values * d65[:, None]).T
base = 0.45 + 0.1 * np.sin((WL - 360) / 470 * np.pi)
wave = np.sin((WL - 360) / 470 * 6 * np.pi) + 0.5 * np.cos((WL - 360) / 470 * 10 * np.pi)
black = wave - basis.T @ np.linalg.solve(basis @ basis.T, basis @ wave)
black *= 0.4 / np.abs(black).max()
tables["metamer1"] = (WL, base)
tables["metamer2"] = (WL, base + black)
# The shipped conductors' normal-incidence reflectance F0 = ((n-1)^2 + k^2) / ((n+1)^2 + k^2).
import pathlib  # noqa: E402

metals = pathlib.Path(__file__).resolve().parent.parent.parent / "data" / "metals"
for name, file in [("gold", "au.csv"), ("copper", "cu.csv"), ("silver", "ag.csv")]:
    rows = np.array([[float(x) for x in line.split(",")] for line in (metals / file).read_text().splitlines()
                     if line and not line.startswith("#") and not line.startswith("wavelength")])
    nm, n, k = rows.T
    f0 = ((n - 1) ** 2 + k ** 2) / ((n + 1) ** 2 + k ** 2)
    sdf = colour.SpectralDistribution(dict(zip(nm, f0)), name=name)
    sdf.interpolator = colour.LinearInterpolator
    sdf.extrapolator_kwargs = {"method": "Constant", "left": 0, "right": 0}
    for light in ["D65", "A"]:
        print("conductor", name, light, *map(repr, rgb_under(sdf, LIGHTS[light])))

for name, (wl, values) in tables.items():
    print("table", name, ",".join(f"{w:g}:{v!r}" for w, v in zip(wl, values)))
    refl = colour.SpectralDistribution(dict(zip(wl, values)), name=name)
    for light in ["D65", "A"]:
        print("reflectance", name, light, *map(repr, rgb_under(refl, LIGHTS[light])))
