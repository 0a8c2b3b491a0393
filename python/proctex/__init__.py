"""proctex from Python: procedural textures into NumPy arrays.

Descriptions (the TOML node graphs of the ``proctex`` CLI, or its presets)
are baked into float32 arrays bit-identical to ``proctex bake ... -o
out.npy``, sampled at arbitrary points, differentiated, and cut into
tile-exact windows of images of any size (``proctex.dask`` bakes them on a
Dask cluster). The core noises are available without a description in
:mod:`proctex.noise`.

>>> import proctex
>>> tex = proctex.Texture.preset("marble")
>>> img = tex.bake(256, 256, seed=3)          # (256, 256, 3) float32, linear RGB
>>> img.shape, img.dtype
((256, 256, 3), dtype('float32'))

Evaluation releases the GIL and runs on a rayon thread pool
(:func:`set_threads`); results never depend on the thread count.
"""

from __future__ import annotations

import operator
import os
from collections.abc import Mapping, Sequence
from typing import Any, NamedTuple, Optional, Union

import numpy as np

from . import _proctex
from ._proctex import DescriptionError, Problem

__all__ = [
    "DescriptionError",
    "Problem",
    "Preset",
    "Texture",
    "presets",
    "nodes",
    "set_threads",
    "get_threads",
    "cache_info",
    "clear_cache",
    "noise",
    "FD_STEP",
]

__version__ = "0.1.0"

#: Step of the central differences used where a gradient is not analytic.
FD_STEP: float = _proctex.FD_STEP

_U64 = 1 << 64

Overrides = Union[Mapping[str, Any], Sequence[str], None]


class Preset(NamedTuple):
    """A built-in texture: its name, one-line summary and default scale."""

    name: str
    summary: str
    scale: float


def presets() -> list[Preset]:
    """Every built-in preset, in the order of ``proctex list``."""
    return [Preset(*p) for p in _proctex.presets()]


def nodes() -> list[dict[str, Any]]:
    """Every node type of the description format (what ``proctex nodes``
    lists), as dicts: ``name``, ``category``, ``summary``, ``output``
    (``"scalar"``, ``"color"`` or ``"domain"``), ``tiling`` and ``params``, a
    list of dicts with ``name``, ``kind`` (``number``, ``int``, ``bool``,
    ``choice``, ``text``, ``color``, ``vec3``, ``mat3``, ``stops``,
    ``input``), ``default`` (None when required or unused), ``required``,
    ``doc`` and, by kind: ``number``: ``min``, ``max`` (floats, possibly
    infinite), ``min_open``, ``max_open`` (True when that end is excluded:
    ``fbm``'s ``gain`` is in ``(0, 1]``, so ``min = 0.0, min_open =
    True``) and ``varying`` (True when an input node may drive it);
    ``int``: ``min``, ``max``; ``choice``: ``choices``; ``input``:
    ``input`` (the input's type)."""
    return list(_proctex.nodes())


def set_threads(threads: int) -> int:
    """Sets the number of threads evaluations use (0 = all cores) and
    returns the previous setting. Results do not depend on it."""
    return _proctex.set_threads(_count("threads", threads))


def get_threads() -> int:
    """The number of threads evaluations use by default."""
    return _proctex.get_threads()


def cache_info() -> tuple[int, int, int]:
    """``(hits, misses, entries)`` of this process's compiled-program cache.

    Compiling a description builds its tables (reaction-diffusion runs,
    Fourier synthesis, loaded images); compiled programs are kept per
    process (the 16 most recent description/output/seed/tiling
    combinations), so many bakes, windows and samples of one texture
    compute them once."""
    return _proctex.cache_info()


def clear_cache() -> None:
    """Drops every compiled program of this process (and their tables)."""
    _proctex.clear_cache()


# --- argument checks -------------------------------------------------------


def _int(name: str, v: Any) -> int:
    try:
        return operator.index(v)
    except TypeError:
        raise TypeError(f"{name} must be an integer, not {type(v).__name__}") from None


def _count(name: str, v: Any) -> int:
    v = _int(name, v)
    if v < 0:
        raise ValueError(f"{name} = {v} must be >= 0")
    return v


def _seed(seed: Any) -> int:
    s = _int("seed", seed)
    if not 0 <= s < _U64:
        raise ValueError(f"seed = {s} is not in [0, 2**64)")
    return s


def _threads(threads: Any) -> Optional[int]:
    return None if threads is None else _count("threads", threads)


def _points(points: Any) -> np.ndarray:
    """``points`` as a C-contiguous float64 ``(N, 2)`` or ``(N, 3)`` array.

    float64 C-contiguous arrays are used as they are (no copy); other real
    dtypes (float32, integers) and non-contiguous or non-native-endian
    arrays are converted (one copy); anything else is a TypeError."""
    arr = np.asarray(points)
    if arr.dtype.kind not in "fiu":
        raise TypeError(
            f"points must be an array of real numbers (float or int), not dtype {arr.dtype}"
        )
    if arr.ndim != 2 or arr.shape[1] not in (2, 3):
        raise ValueError(
            f"points must have shape (N, 2) or (N, 3), not {arr.shape}"
            " (use points.reshape(-1, 2) for a single point)"
        )
    return np.ascontiguousarray(arr, dtype=np.float64)


def _toml_value(v: Any) -> str:
    """A Python value as TOML (what ``--set key=VALUE`` takes)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        f = float(v)
        if f != f:
            return "nan"
        if f in (float("inf"), float("-inf")):
            return "inf" if f > 0 else "-inf"
        return repr(f)
    if isinstance(v, str):
        out = ['"']
        for c in v:
            if c in '"\\':
                out.append("\\" + c)
            elif ord(c) < 0x20 or ord(c) == 0x7F:
                out.append(f"\\u{ord(c):04x}")
            else:
                out.append(c)
        out.append('"')
        return "".join(out)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, np.ndarray):
        return _toml_value(v.tolist())
    raise TypeError(f"cannot write {type(v).__name__} {v!r} as a TOML value")


def _sets(set: Overrides) -> list[str]:
    if set is None:
        return []
    if isinstance(set, str):
        raise TypeError('set must be a dict {"node.key": value} or a list of "node.key=value" strings')
    if isinstance(set, Mapping):
        out = []
        for k, v in set.items():
            if not isinstance(k, str):
                raise TypeError(f"set keys must be strings like 'node.key', not {k!r}")
            out.append(f"{k}={_toml_value(v)}")
        return out
    out = list(set)
    for s in out:
        if not isinstance(s, str):
            raise TypeError(f"set entries must be 'node.key=value' strings, not {s!r}")
    return out


# --- textures ----------------------------------------------------------------


class Texture:
    """A checked texture description, ready to bake.

    Build one with :meth:`from_file`, :meth:`from_toml` or :meth:`preset`;
    ``set`` overrides parameters exactly like the CLI's ``--set``
    (``{"turb.octaves": 8}`` or ``["turb.octaves=8"]``). Textures are
    immutable, thread-safe and picklable (a pickle carries the description
    text, so a Dask worker rebuilds it).
    """

    __slots__ = ("_native", "_file", "_src", "_sets", "_base_dir")

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        raise TypeError("use Texture.from_file(path), Texture.from_toml(text) or Texture.preset(name)")

    @classmethod
    def _make(cls, file: str, src: str, sets: list[str], base_dir: Optional[str]) -> "Texture":
        self = object.__new__(cls)
        self._native = _proctex.NativeTexture(file, src, sets, base_dir)
        self._file, self._src, self._sets, self._base_dir = file, src, sets, base_dir
        return self

    @classmethod
    def from_toml(
        cls,
        text: str,
        *,
        set: Overrides = None,
        name: str = "<string>.toml",
        base_dir: Union[str, os.PathLike, None] = None,
    ) -> "Texture":
        """A texture from description text. ``name`` is the file name used
        in error messages; relative paths in the description (an ``image``
        node's ``path``) resolve against ``base_dir`` (without one they are
        refused).

        Raises :class:`DescriptionError` listing every problem."""
        if not isinstance(text, str):
            raise TypeError(f"text must be a str, not {type(text).__name__}")
        bd = None if base_dir is None else os.fspath(base_dir)
        return cls._make(str(name), text, _sets(set), bd)

    @classmethod
    def from_file(cls, path: Union[str, os.PathLike], *, set: Overrides = None) -> "Texture":
        """A texture from a description file (``FILE.toml``); relative paths
        in it resolve against the file's folder.

        Raises FileNotFoundError (or another OSError) when the file cannot
        be read, :class:`DescriptionError` when it has problems (with the
        same file, line and column as the CLI)."""
        p = os.fspath(path)
        with open(p, encoding="utf-8") as f:
            src = f.read()
        base = os.path.dirname(p) or "."
        return cls._make(str(p), src, _sets(set), base)

    @classmethod
    def preset(cls, name: str, *, set: Overrides = None) -> "Texture":
        """A built-in preset (see :func:`presets`). An unknown name is a
        ValueError suggesting the closest one."""
        canonical, src = _proctex.preset_source(name)
        return cls._make(f"{canonical}.toml", src, _sets(set), None)

    # -- pickling: rebuilt from the text in the receiving process
    def __reduce__(self) -> tuple:
        return (_rebuild, (self._file, self._src, self._sets, self._base_dir))

    def __repr__(self) -> str:
        return f"<proctex.Texture {self._file!r} outputs={[o for o, _ in self.outputs]}>"

    # -- properties
    @property
    def source(self) -> str:
        """The description text (without the overrides)."""
        return self._src

    @property
    def overrides(self) -> list[str]:
        """The ``node.key=value`` overrides applied to it."""
        return list(self._sets)

    @property
    def file(self) -> str:
        """The file name used in messages."""
        return self._file

    @property
    def name(self) -> Optional[str]:
        """The description's ``name`` key."""
        return self._native.name

    @property
    def summary(self) -> Optional[str]:
        """The description's ``summary`` key."""
        return self._native.summary

    @property
    def scale(self) -> float:
        """The domain extent the image height shows by default."""
        return self._native.scale

    @property
    def z(self) -> float:
        """The slicing plane of 2D bakes and 2D points (the file's ``z``)."""
        return self._native.z

    @property
    def outputs(self) -> list[tuple[str, str]]:
        """``(name, "scalar" | "color")`` of each output, in file order."""
        return list(self._native.outputs)

    @property
    def default_output(self) -> Optional[str]:
        """The output shown when none is named (``color``, else the first)."""
        return self._native.default_output

    def output_type(self, output: Optional[str] = None) -> str:
        """``"scalar"`` or ``"color"`` for ``output`` (None: the default
        output). An unknown name is a ValueError."""
        name = self.default_output if output is None else output
        for n, t in self.outputs:
            if n == name:
                return t
        raise ValueError(f"no output named {name!r}; outputs: {[n for n, _ in self.outputs]}")

    # -- evaluation
    def bake(
        self,
        width: int,
        height: Optional[int] = None,
        *,
        seed: int = 0,
        scale: Optional[float] = None,
        tileable: bool = False,
        output: Optional[str] = None,
        window: Optional[tuple[int, int, int, int]] = None,
        threads: Optional[int] = None,
    ) -> np.ndarray:
        """Bakes a ``width x height`` image (``height`` defaults to
        ``width``) exactly like ``proctex bake NAME -o out.npy --size WxH``
        with the same ``--seed``, ``--scale``, ``--tileable`` and
        ``--output``: a C-contiguous float32 array of shape ``(H, W)`` for a
        scalar output, ``(H, W, 3)`` linear RGB for a colour one, evaluated
        in place (no copy), bit-identical to the CLI's ``.npy``.

        ``window=(x0, y0, w, h)`` bakes only those pixels of the virtual
        ``width x height`` image: an ``(h, w[, 3])`` array bit-identical to
        ``full[y0:y0+h, x0:x0+w]``, for any description (tileable ones and
        those whose domain depends on the image size included), so any
        image can be baked tile by tile on many machines.

        Raises ValueError (bad size, scale, window or thread count),
        :class:`DescriptionError` (unknown output; ``tileable`` on a node
        with no periodic form)."""
        w = _int("width", width)
        h = w if height is None else _int("height", height)
        for n, v in (("width", w), ("height", h)):
            if not 1 <= v < (1 << 32):
                raise ValueError(f"{n} = {v} is not in [1, 2**32)")
        win = None
        if window is not None:
            try:
                x0, y0, ww, wh = window
            except (TypeError, ValueError):
                raise ValueError(f"window must be (x0, y0, width, height), not {window!r}") from None
            win = tuple(_int(n, v) for n, v in zip(("x0", "y0", "width", "height"), (x0, y0, ww, wh)))
            if min(win) < 0 or win[2] < 1 or win[3] < 1 or win[0] + win[2] > w or win[1] + win[3] > h:
                raise ValueError(f"window {win} does not fit a {w}x{h} image")
        sc = None if scale is None else float(scale)
        if not isinstance(tileable, (bool, np.bool_)):
            raise TypeError("tileable must be a bool")
        return self._native.bake(w, h, _seed(seed), sc, bool(tileable), output, win, _threads(threads))

    def sample(
        self,
        points: Any,
        *,
        output: Optional[str] = None,
        seed: int = 0,
        threads: Optional[int] = None,
    ) -> np.ndarray:
        """The output at arbitrary domain points: ``points`` is ``(N, 2)``
        (``x, y``; the description's ``z`` plane, as a bake) or ``(N, 3)``
        (``x, y, z``: the description as a solid texture). Returns ``(N,)``
        float32 for a scalar output, ``(N, 3)`` linear RGB for a colour one.
        Sampling the pixel centres of a bake gives the bake's values bit for
        bit.

        ``points``: float64 C-contiguous arrays are read in place; other
        real dtypes, non-contiguous and non-native-endian arrays are
        converted first (a copy); non-real dtypes are a TypeError, other
        shapes a ValueError. NaN and infinite coordinates are not an error:
        they evaluate as the library defines (every lattice noise treats a
        non-finite coordinate as the lattice origin; gradient noise gives 0
        there)."""
        return self._native.sample(_points(points), _seed(seed), output, _threads(threads))

    def gradient(
        self,
        points: Any,
        *,
        output: Optional[str] = None,
        seed: int = 0,
        threads: Optional[int] = None,
    ) -> np.ndarray:
        """The gradient of a scalar output (None: ``height`` if present, else
        the first scalar output) at ``(N, 2)`` points: ``(N, 2)`` float32
        ``(d/dx, d/dy)`` in domain units, computed as ``proctex normalmap``
        does (the analytic chain rule when every node under the output has
        one, else central differences with step :data:`FD_STEP`). At
        ``(N, 3)`` points: ``(N, 3)``, ``d/dx`` and ``d/dy`` the same way at
        the 3D point and ``d/dz`` by a central difference (step
        :data:`FD_STEP`). Points as for :meth:`sample`. A colour output is a
        :class:`DescriptionError`."""
        return self._native.gradient(_points(points), _seed(seed), output, _threads(threads))


def _rebuild(file: str, src: str, sets: list[str], base_dir: Optional[str]) -> Texture:
    return Texture._make(file, src, sets, base_dir)


from . import noise  # noqa: E402  (needs the helpers above)
