"""proctex.noise: the core noises at points and on grids, equal to the
description format's nodes, with their ranges, periods, gradients and
argument rules."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import proctex
from proctex import noise
from conftest import same_bits

RNG = np.random.default_rng(42)
P2 = RNG.random((3000, 2)) * 20 - 10
P3 = RNG.random((3000, 3)) * 20 - 10


def node_texture(kind, **params):
    lines = [f"{k} = {proctex._toml_value(v)}" for k, v in params.items()]
    return proctex.Texture.from_toml(
        'version = 1\noutput = "n"\n[nodes.n]\ntype = "%s"\n%s\n' % (kind, "\n".join(lines))
    )


CONFIGS = [
    ("perlin", dict(frequency=2.5)),
    ("perlin", dict(frequency=1.0, value_amplitude=0.5)),
    ("improved", dict(frequency=0.7)),
    ("value", dict(frequency=3.0, interp="bspline")),
    ("value", dict(frequency=3.0, interp="nearest")),
    ("white", dict(frequency=4.0)),
    ("white_table", dict(frequency=4.0)),
    ("fbm", dict(frequency=0.5, octaves=5, gain=0.6)),
    ("turbulence", dict(frequency=0.5, octaves=4, basis="improved")),
    ("ridged", dict(frequency=0.5, octaves=3, ridge_offset=0.8, offsets=False)),
    ("fbm", dict(frequency=1.0, octaves=3, basis="value", interp="linear", lacunarity=3.0)),
]


@pytest.mark.parametrize("kind,params", CONFIGS, ids=[f"{c[0]}-{i}" for i, c in enumerate(CONFIGS)])
@pytest.mark.parametrize("dims", [2, 3])
def test_noises_equal_the_description_nodes(kind, params, dims):
    seed = 77
    tex = node_texture(kind, dims=dims, **params)
    pts = P2 if dims == 2 else P3
    expected = tex.sample(pts if dims == 3 else pts, seed=seed)
    got = noise.Noise(kind, seed=seed, **params).sample(pts)
    assert same_bits(got, expected)
    # the function form
    assert same_bits(getattr(noise, kind)(pts, seed=seed, **params), expected)


RANGES = {"perlin": (-1, 1), "improved": (-1, 1), "value": (-1, 1), "white": (-1, 1),
          "white_table": (-1, 1), "fbm": (-1, 1), "turbulence": (0, 1), "ridged": (0, 1)}


@pytest.mark.parametrize("kind", noise.KINDS)
def test_ranges_and_dtypes(kind):
    for pts in (P2, P3):
        v = noise.Noise(kind, frequency=1.3, seed=5).sample(pts)
        lo, hi = RANGES[kind]
        assert v.dtype == np.float32 and v.shape == (len(pts),)
        assert v.min() >= lo and v.max() <= hi
        assert v.std() > 0.01  # not constant


def test_seeds_change_the_field_and_repeat_it():
    a = noise.perlin(P2, seed=1)
    assert same_bits(a, noise.perlin(P2, seed=1))
    b = noise.perlin(P2, seed=2)
    assert abs(np.corrcoef(a, b)[0, 1]) < 0.1


def test_periods_repeat_exactly():
    n = noise.Noise("fbm", frequency=2.0, period=8, octaves=4)  # repeats every 4 units
    assert same_bits(n.sample(P2 % 4.0), n.sample(P2 % 4.0 + [4.0, -8.0]))


def test_grid_equals_sample_at_its_points():
    for z in (None, 0.37):
        n = noise.Noise("fbm", frequency=0.01, octaves=5)
        g = n.grid(130, 70, origin=(3.5, -2.0), step=(1.0, 0.5), z=z)
        assert g.shape == (70, 130) and g.flags.c_contiguous
        j, i = np.mgrid[0:70, 0:130].astype(np.float64)
        pts = [3.5 + i * 1.0, -2.0 + j * 0.5] + ([] if z is None else [np.full_like(i, z)])
        assert same_bits(g, n.sample(np.stack([c.ravel() for c in pts], axis=1)).reshape(70, 130))
    assert n.grid(0, 5).shape == (5, 0)


@pytest.mark.parametrize("kind", ["perlin", "improved", "value", "fbm", "turbulence", "ridged"])
def test_analytic_gradients_match_finite_differences(kind):
    n = noise.Noise(kind, frequency=0.8, octaves=3, seed=3)
    for pts in (P2[:300], P3[:300]):
        g = n.gradient(pts)
        assert g.shape == pts.shape and g.dtype == np.float32
        h = 1e-4
        fd = np.stack([(n.sample(pts + h * e) - n.sample(pts - h * e)).astype(np.float64) / (2 * h)
                       for e in np.eye(pts.shape[1])], axis=1)
        # turbulence and ridged have kinks (|n| at n = 0): compare where smooth
        close = np.isclose(g, fd, rtol=2e-2, atol=2e-2).all(axis=1)
        assert close.mean() > 0.97, kind


def test_white_noise_gradient_is_zero():
    assert not noise.Noise("white", frequency=3).gradient(P2).any()


def test_bad_parameters_are_value_errors():
    for kw in (dict(frequency=0.0), dict(frequency=-1.0), dict(frequency=float("inf")), dict(octaves=0),
               dict(octaves=17), dict(seed=-1), dict(period=-2), dict(period=2**31), dict(interp="cubic"),
               dict(basis="simplex"), dict(lacunarity=0.5), dict(gain=0.0)):
        with pytest.raises(ValueError):
            noise.Noise("fbm", **kw)
    with pytest.raises(ValueError, match="unknown noise"):
        noise.Noise("simplex")
    with pytest.raises(ValueError):
        noise.perlin(np.zeros((3, 4)))
    with pytest.raises(TypeError):
        noise.perlin(np.zeros((3, 2), dtype=complex))


def test_nan_points():
    bad = np.array([[np.nan, 1.5], [np.inf, 2.0], [np.nan, np.nan, ], [-np.inf, 0.25]])
    for kind in ("perlin", "improved"):
        assert noise.Noise(kind).sample(bad).tolist() == [0.0] * 4
    v = noise.fbm(bad)
    assert np.isfinite(v).all()
    assert np.isfinite(noise.Noise("fbm").gradient(bad)).all()


def test_noises_pickle():
    n = noise.Noise("ridged", frequency=0.3, octaves=4, seed=9)
    assert same_bits(pickle.loads(pickle.dumps(n)).sample(P2), n.sample(P2))
