"""`lumina.color.convert` and `mix` are `lumina color convert` and `lumina
color mix`, element for element."""

import subprocess

import numpy as np
import pytest

import lumina
from lumina.color import MODELS

SAMPLES = np.array(
    [[0.2, 0.4, 0.6], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [0.5, 0.5, 0.5], [0.9, 0.1, 0.7]]
)


def cli_lines(cli, *args, stdin=None):
    p = subprocess.run([str(cli), "color", *args], input=stdin, capture_output=True, text=True, check=True)
    return p.stdout.split("\n")


@pytest.mark.parametrize("to", MODELS)
def test_convert_matches_the_command_line(cli, to):
    stdin = "\n".join(" ".join(repr(float(x)) for x in c) for c in SAMPLES)
    lines = [l for l in cli_lines(cli, "convert", "--from", "rgb", "--to", to, stdin=stdin) if l]
    want = np.array([[float(x) for x in l.split()] for l in lines])
    got = lumina.color.convert(SAMPLES, "rgb", to)
    assert got.shape == SAMPLES.shape
    assert np.array_equal(got, want)
    back = lumina.color.convert(got, to, "rgb")
    assert np.allclose(back, SAMPLES, atol=1e-9)


def test_convert_keeps_the_shape():
    grid = np.random.default_rng(1).random((4, 5, 3))
    out = lumina.color.convert(grid, "rgb", "oklch")
    assert out.shape == (4, 5, 3)
    assert np.array_equal(out[2, 3], lumina.color.convert(grid[2, 3], "rgb", "oklch"))


@pytest.mark.parametrize("model", ["rgb", "hsv", "hls", "oklch", "lab"])
@pytest.mark.parametrize("hue", ["shorter", "longer"])
def test_mix_matches_the_command_line(cli, model, hue):
    a, b = [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]
    lines = cli_lines(cli, "mix", "rgb:1,0,0", "rgb:0,0,1", "--space", model, "--hue", hue, "--steps", "5")
    # Two lines per step: the model's coordinates, then the RGB.
    pairs = [l for l in lines if l][0::2]
    assert all(l.startswith(model + " ") for l in pairs)
    want = np.array([[float(x) for x in l.split()[1:]] for l in pairs])
    got = lumina.color.mix(a, b, np.linspace(0, 1, 5), model, hue=hue)
    assert got.shape == (5, 3)
    assert np.array_equal(got, want)


def test_mix_the_lectures_example():
    red, green = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    assert np.array_equal(lumina.color.mix(red, green, 0.5, "rgb"), [0.5, 0.5, 0.0])
    assert np.array_equal(lumina.color.mix(red, green, 0.5, "hsv"), [60.0, 1.0, 1.0])


def test_clamp():
    lab = np.array([[50.0, 120.0, -120.0]])
    raw = lumina.color.convert(lab, "lab", "rgb")
    assert (raw > 1).any() or (raw < 0).any()
    clamped = lumina.color.convert(lab, "lab", "rgb", clamp=True)
    assert np.array_equal(clamped, np.clip(raw, 0, 1))
