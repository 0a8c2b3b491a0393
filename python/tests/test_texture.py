"""proctex.Texture: bakes bit-identical to the CLI's .npy, tile-exact
windows, point sampling and gradients, threads, errors and argument rules."""

from __future__ import annotations

import pickle
import re
import sys
import threading

import numpy as np
import pytest

import proctex
from conftest import REPO, same_bits

EXAMPLES = REPO / "docs" / "examples"


# --- catalogue -----------------------------------------------------------


def test_presets_match_proctex_list(cli):
    listed = [line.split()[0] for line in cli("list").stdout.splitlines() if line.strip()]
    names = [p.name for p in proctex.presets()]
    assert names == listed
    assert all(isinstance(p.summary, str) and p.scale > 0 for p in proctex.presets())


def test_nodes_describe_every_node_type(cli):
    nodes = {n["name"]: n for n in proctex.nodes()}
    text = cli("nodes").stdout
    for name in nodes:
        assert name in text
    fbm = nodes["fbm"]
    assert fbm["category"] == "fractal" and fbm["output"] == "scalar"
    params = {p["name"]: p for p in fbm["params"]}
    assert params["octaves"]["kind"] == "int" and params["octaves"]["default"] == 6
    assert (params["octaves"]["min"], params["octaves"]["max"]) == (1, 16)
    assert params["basis"]["kind"] == "choice" and "perlin" in params["basis"]["choices"]
    assert params["domain"]["default"] == "coordinates"
    # Number ranges with their ends: gain is in (0, 1], frequency in [1e-6, 1e6].
    gain = params["gain"]
    assert gain["kind"] == "number" and (gain["min"], gain["max"]) == (0.0, 1.0)
    assert (gain["min_open"], gain["max_open"]) == (True, False) and gain["varying"] is False
    freq = params["frequency"]
    assert (freq["min"], freq["min_open"], freq["max_open"], freq["varying"]) == (1e-6, False, False, True)
    for n in nodes.values():
        for p in n["params"]:
            if p["kind"] == "number":
                assert {"min", "max", "min_open", "max_open", "varying"} <= p.keys(), (n["name"], p)


# --- bakes equal the CLI ----------------------------------------------------

CASES = [
    ("fbm", {}, ["--output-name", "height"], dict(output="height")),
    ("fbm", {}, ["--seed", "9", "--size", "70x40"], dict(seed=9, width=70, height=40)),
    ("marble", {}, ["--seed", "3"], dict(seed=3)),
    ("wood", {}, ["--scale", "2.5"], dict(scale=2.5)),
    ("clouds", {}, ["--size", "33x65"], dict(width=33, height=65)),
    ("fbm", {}, ["--tileable", "--size", "64x32"], dict(tileable=True, width=64, height=32)),
    ("reaction-spots", {}, ["--tileable", "--scale", "1"], dict(tileable=True, scale=1.0)),
    ("spectral", {}, [], {}),
    ("sparse-convolution-tileable", {}, [], {}),
    ("table-bicubic", {}, [], {}),
    ("julia", {}, ["--size", "50x30"], dict(width=50, height=30)),
    ("turbulence", {"fractal.octaves": 3, "fractal.gain": 0.6},
     ["--set", "fractal.octaves=3", "--set", "fractal.gain=0.6"], {}),
]


@pytest.mark.parametrize("name,sets,args,kw", CASES, ids=[f"{c[0]}-{i}" for i, c in enumerate(CASES)])
def test_bake_is_bit_identical_to_the_cli_npy(cli_npy, name, sets, args, kw):
    kw = dict(kw)
    width, height = kw.pop("width", 48), kw.pop("height", 48)
    if "--size" not in args:
        args = [*args, "--size", f"{width}x{height}"]
    expected = cli_npy(name, *args)
    got = proctex.Texture.preset(name, set=sets).bake(width, height, **kw)
    assert got.flags.c_contiguous and got.flags.owndata and got.flags.writeable
    assert same_bits(got, expected)


def test_description_files_and_overrides_match_the_cli(cli_npy):
    path = EXAMPLES / "marble.toml"
    sets = {"turb.octaves": 8, "layer.b.a": 4}
    expected = cli_npy(str(path), "--size", "40x40", "--set", "turb.octaves=8", "--set", "layer.b.a=4")
    tex = proctex.Texture.from_file(path, set=sets)
    assert same_bits(tex.bake(40, 40), expected)
    assert same_bits(proctex.Texture.from_file(str(path), set=["turb.octaves=8", "layer.b.a=4"]).bake(40), expected)
    # A different override gives a different image.
    assert not same_bits(proctex.Texture.from_file(path).bake(40, 40), expected)
    # The same text from a string.
    text = path.read_text()
    assert same_bits(proctex.Texture.from_toml(text, set=sets).bake(40, 40), expected)


def test_shapes_and_outputs():
    tex = proctex.Texture.preset("fbm")
    assert tex.outputs == [("color", "color"), ("height", "scalar")]
    assert tex.default_output == "color" and tex.output_type("height") == "scalar"
    rgb = tex.bake(20, 10)
    assert rgb.shape == (10, 20, 3) and rgb.dtype == np.float32
    h = tex.bake(20, 10, output="height")
    assert h.shape == (10, 20) and h.dtype == np.float32
    assert tex.bake(16).shape == (16, 16, 3)
    assert tex.scale == 4.0 and tex.name == "fbm" and tex.file == "fbm.toml"


# --- windows ---------------------------------------------------------------


@pytest.mark.parametrize("preset", [p.name for p in proctex.presets()])
def test_windows_equal_the_full_bake_for_every_preset(preset):
    tex = proctex.Texture.preset(preset)
    for (vw, vh) in [(64, 64), (45, 29)]:
        for tileable in (False, True):
            try:
                full = tex.bake(vw, vh, seed=2, tileable=tileable)
            except proctex.DescriptionError as e:
                assert tileable and any(p.kind == "not_tileable" for p in e.problems), e
                continue
            xs, ys = [0, vw // 3, vw // 3 + vw // 4 + 1, vw], [0, vh // 2, vh]
            for j in range(2):
                for i in range(3):
                    x0, y0, w, h = xs[i], ys[j], xs[i + 1] - xs[i], ys[j + 1] - ys[j]
                    win = tex.bake(vw, vh, seed=2, tileable=tileable, window=(x0, y0, w, h))
                    assert same_bits(win, np.ascontiguousarray(full[y0:y0 + h, x0:x0 + w])), (vw, vh, tileable, i, j)


def test_windows_equal_the_cli_window(cli_npy):
    expected = cli_npy("marble", "--window", "1000,3000,40,24", "--virtual-size", "65536x32768", "--seed", "4")
    got = proctex.Texture.preset("marble").bake(65536, 32768, seed=4, window=(1000, 3000, 40, 24))
    assert same_bits(got, expected)


def test_table_nodes_are_computed_once_per_process():
    tex = proctex.Texture.preset("reaction-stripes")
    tex.bake(32, 32, seed=11, window=(0, 0, 8, 8))
    hits, misses, _ = proctex.cache_info()
    for k in range(4):
        proctex.Texture.preset("reaction-stripes").bake(32, 32, seed=11, window=(8 * k, 8, 8, 8))
    hits2, misses2, _ = proctex.cache_info()
    assert misses2 == misses and hits2 == hits + 4


# --- points ---------------------------------------------------------------


def pixel_centres(tex, w, h, scale=None):
    """The points a w x h bake samples, computed as the bake computes them."""
    s = tex.scale if scale is None else scale
    sx, sy = s * w / h / w, s / h
    j, i = np.mgrid[0:h, 0:w].astype(np.float64)
    x0 = (0 + 0.5) * sx
    x = x0 + i * sx
    y = (j + 0.5) * sy
    return np.stack([x.ravel(), y.ravel()], axis=1)


@pytest.mark.parametrize("preset,output", [("fbm", "height"), ("marble", None), ("table-bspline", None), ("wood", None)])
def test_sampling_pixel_centres_gives_the_bake(preset, output):
    tex = proctex.Texture.preset(preset)
    img = tex.bake(37, 23, seed=5, output=output)
    got = tex.sample(pixel_centres(tex, 37, 23), seed=5, output=output)
    assert same_bits(got.reshape(img.shape), img)


def test_solid_points_read_their_z():
    tex = proctex.Texture.from_toml('version = 1\nz = 0.25\noutput = "z"\n[nodes.z]\ntype = "coordinate"\naxis = "z"\n')
    p3 = np.array([[0.1, 0.2, -1.5], [3.0, 4.0, 2.0]])
    assert tex.sample(p3).tolist() == [-1.5, 2.0]
    assert tex.sample(p3[:, :2]).tolist() == [0.25, 0.25]  # 2D points: the file's z
    g = tex.gradient(p3)
    assert g.shape == (2, 3) and np.allclose(g, [[0, 0, 1], [0, 0, 1]], atol=1e-4)


def test_gradients_agree_with_finite_differences():
    tex = proctex.Texture.preset("fbm")
    rng = np.random.default_rng(1)
    p = rng.random((200, 2)) * 4
    g = tex.gradient(p)
    assert g.shape == (200, 2) and g.dtype == np.float32
    h = 1e-4
    f = lambda q: tex.sample(q, output="height").astype(np.float64)  # noqa: E731
    fd = np.stack([(f(p + [h, 0]) - f(p - [h, 0])) / (2 * h), (f(p + [0, h]) - f(p - [0, h])) / (2 * h)], axis=1)
    assert np.allclose(g, fd, rtol=1e-2, atol=1e-2)


def test_gradients_are_the_normal_maps_gradients(cli, tmp_path):
    """`proctex normalmap` encodes normalize(-s gx, s gy, 1) / 2 + 1/2 of the
    same gradients: rebuilt here in float32 with glam's operation order, it
    matches the CLI's .npy bit for bit."""
    tex = proctex.Texture.preset("fbm")
    out = tmp_path / "n.npy"
    cli("normalmap", "fbm", "-o", out, "--size", "40x24", "--strength", "2", "-q")
    expected = np.load(out)
    g = tex.gradient(pixel_centres(tex, 40, 24)).reshape(24, 40, 2)
    s = np.float32(2.0)
    x, y, z = -s * g[..., 0], s * g[..., 1], np.ones_like(g[..., 0])
    rcp = np.float32(1.0) / np.sqrt((x * x + y * y) + z * z)
    n = np.stack([x * rcp, y * rcp, z * rcp], axis=-1)
    n = n * np.float32(0.5) + np.float32(0.5)
    assert same_bits(n.astype(np.float32), expected)


def test_gradient_of_a_colour_output_is_an_error():
    with pytest.raises(proctex.DescriptionError, match="colour"):
        proctex.Texture.preset("fbm").gradient([[0.0, 0.0]], output="color")


# --- point arrays: dtypes, shapes, layout, NaN ---------------------------------


def test_point_dtypes_shapes_and_layouts():
    tex = proctex.Texture.preset("fbm")
    p = np.random.default_rng(2).random((64, 3)) * 3
    ref = tex.sample(p, output="height")
    assert ref.shape == (64,)
    # float32 points are converted exactly (same values as float64 of them).
    p32 = p.astype(np.float32)
    assert same_bits(tex.sample(p32, output="height"), tex.sample(p32.astype(np.float64), output="height"))
    # integers, lists, Fortran order, non-contiguous views, big-endian
    ints = np.arange(12).reshape(6, 2)
    assert same_bits(tex.sample(ints, output="height"), tex.sample(ints.astype(float), output="height"))
    assert same_bits(tex.sample(p.tolist(), output="height"), ref)
    assert same_bits(tex.sample(np.asfortranarray(p), output="height"), ref)
    wide = np.zeros((64, 6))
    wide[:, ::2] = p
    assert same_bits(tex.sample(wide[:, ::2], output="height"), ref)
    assert same_bits(tex.sample(p.astype(">f8"), output="height"), ref)
    assert same_bits(tex.sample(p[::-1], output="height"), ref[::-1].copy())
    # Empty input, empty output.
    assert tex.sample(np.zeros((0, 2))).shape == (0, 3)
    assert tex.sample(np.zeros((0, 2)), output="height").shape == (0,)
    # Wrong shapes and dtypes.
    for bad in (np.zeros(2), np.zeros((5, 4)), np.zeros((2, 2, 2)), np.zeros((3, 1))):
        with pytest.raises(ValueError, match=r"\(N, 2\) or \(N, 3\)"):
            tex.sample(bad)
    for bad in (np.zeros((2, 2), complex), np.array([["a", "b"]]), np.zeros((2, 2), bool), [[None, 1]]):
        with pytest.raises(TypeError, match="real numbers"):
            tex.sample(bad)


def test_nan_and_infinite_points_are_defined():
    tex = proctex.Texture.preset("fbm")
    bad = np.array([[np.nan, 0.5], [np.inf, -np.inf], [0.5, np.nan]])
    v = tex.sample(bad, output="height")
    assert np.all(np.isfinite(v))
    assert same_bits(v, tex.sample(bad, output="height"))  # deterministic
    # Plain gradient noise at a non-finite coordinate is its lattice-origin value, 0.
    assert proctex.noise.perlin(bad).tolist() == [0.0, 0.0, 0.0]
    assert np.all(np.isfinite(tex.sample(bad)))  # colour output


# --- threads and the GIL -------------------------------------------------------


def test_results_do_not_depend_on_the_thread_count():
    tex = proctex.Texture.preset("marble")
    p = np.random.default_rng(3).random((5000, 2))
    prev = proctex.set_threads(1)
    try:
        assert proctex.get_threads() == 1
        a, pa = tex.bake(96, 64), tex.sample(p)
    finally:
        proctex.set_threads(prev)
    assert same_bits(a, tex.bake(96, 64, threads=2))
    assert same_bits(a, tex.bake(96, 64, threads=3))
    assert same_bits(pa, tex.sample(p, threads=2))
    with pytest.raises(ValueError):
        tex.bake(8, 8, threads=-1)
    with pytest.raises(ValueError):
        proctex.set_threads(100000)


def test_the_gil_is_released_during_evaluation():
    """With a huge switch interval the interpreter never preempts a thread:
    the main thread can run again before the bake returns only if the bake
    released the GIL."""
    tex = proctex.Texture.preset("marble")
    tex.bake(8, 8)  # compiled (and cached) beforehand
    started, state = threading.Event(), {"done": False}

    def work():
        started.set()
        tex.bake(1024, 1024, threads=1)
        state["done"] = True

    old = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    try:
        t = threading.Thread(target=work)
        t.start()
        started.wait()
        ran_during_bake = not state["done"]
    finally:
        sys.setswitchinterval(old)
    t.join()
    assert ran_during_bake and state["done"]


def test_concurrent_bakes_from_python_threads_agree():
    tex = proctex.Texture.preset("clouds")
    ref = tex.bake(64, 64)
    out = [None] * 4
    ts = [threading.Thread(target=lambda k=k: out.__setitem__(k, tex.bake(64, 64))) for k in range(4)]
    [t.start() for t in ts]
    [t.join() for t in ts]
    assert all(same_bits(o, ref) for o in out)


# --- errors -------------------------------------------------------------------

BAD = 'version = 1\noutput = "n"\n\n[nodes.n]\ntype = "perlin"\noctavs = 3\nfrequency = -2\n'


def test_description_errors_carry_the_cli_locations(cli, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(BAD)
    r = cli("bake", path, "-o", tmp_path / "x.npy", check=False)
    assert r.returncode == 2
    cli_locs = re.findall(re.escape(str(path)) + r":(\d+):(\d+)", r.stderr)
    with pytest.raises(proctex.DescriptionError) as ei:
        proctex.Texture.from_file(path)
    e = ei.value
    assert isinstance(e, ValueError)
    locs = [(p.line, p.column) for p in e.problems]
    assert locs == [(6, 1), (7, 13)]
    assert set(locs) == {(int(a), int(b)) for a, b in cli_locs}
    assert e.problems[0].kind == "unknown_key"
    assert e.problems[1].kind == "out_of_range"
    assert all(p.file == str(path) for p in e.problems)
    assert f"{path}:6:1" in str(e) and "unknown key `octavs`" in str(e)
    assert "╭─" in e.report and "unknown key" in e.report  # the CLI's annotated report


def test_override_errors_point_at_the_override():
    with pytest.raises(proctex.DescriptionError) as ei:
        proctex.Texture.preset("fbm", set={"fractal.octaves": 99})
    (p,) = ei.value.problems
    assert p.kind == "out_of_range" and "--set" in ei.value.report
    with pytest.raises(proctex.DescriptionError):
        proctex.Texture.preset("fbm", set=["nope.key=1"])


def test_argument_errors():
    tex = proctex.Texture.preset("fbm")
    with pytest.raises(FileNotFoundError):
        proctex.Texture.from_file(REPO / "no-such-file.toml")
    with pytest.raises(ValueError, match="did you mean 'marble'"):
        proctex.Texture.preset("marbel")
    with pytest.raises(proctex.DescriptionError, match="no output named `nope`"):
        tex.bake(8, 8, output="nope")
    with pytest.raises(proctex.DescriptionError) as ei:
        proctex.Texture.preset("mandelbrot").bake(8, 8, tileable=True)
    assert ei.value.problems[0].kind == "not_tileable"
    for kw in (dict(width=0), dict(width=-3), dict(width=2**32), dict(scale=0.0), dict(scale=float("nan")),
               dict(scale=-1.0), dict(seed=-1), dict(seed=2**64), dict(window=(0, 0, 9, 1)),
               dict(window=(0, 0, 0, 1)), dict(window=(-1, 0, 2, 2)), dict(window=(1, 2, 3))):
        args = dict(width=8, height=8)
        args.update(kw)
        with pytest.raises(ValueError):
            tex.bake(args.pop("width"), args.pop("height"), **args)
    with pytest.raises(TypeError):
        tex.bake(8.0, 8)
    with pytest.raises(TypeError):
        tex.bake(8, 8, seed=1.5)
    with pytest.raises(TypeError):
        proctex.Texture("x")
    with pytest.raises(TypeError):
        proctex.Texture.preset("fbm", set="fractal.octaves=3")
    with pytest.raises(proctex.DescriptionError, match="relative"):
        proctex.Texture.from_toml('version = 1\noutput = "t"\n[nodes.t]\ntype = "image"\npath = "x.png"\n').bake(4, 4)


def test_huge_bakes_fail_cleanly():
    tex = proctex.Texture.preset("fbm")
    with pytest.raises((MemoryError, ValueError)):
        tex.bake(2**32 - 1, 2**32 - 1)


# --- pickling ----------------------------------------------------------------


def test_textures_pickle_with_their_overrides(tmp_path):
    path = tmp_path / "m.toml"
    path.write_text((EXAMPLES / "marble.toml").read_text())
    for tex in (proctex.Texture.preset("fbm", set={"fractal.octaves": 2}), proctex.Texture.from_file(path)):
        back = pickle.loads(pickle.dumps(tex))
        assert back.overrides == tex.overrides and back.file == tex.file
        assert same_bits(back.bake(32, 16), tex.bake(32, 16))
