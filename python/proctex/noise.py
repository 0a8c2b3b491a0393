"""The core noises and fractal sums, without a description file.

Each function evaluates one noise at arbitrary points::

    >>> import numpy as np, proctex
    >>> pts = np.random.default_rng(0).random((1000, 2)) * 10
    >>> v = proctex.noise.perlin(pts, frequency=2.0, seed=7)       # (1000,) float32
    >>> h = proctex.noise.fbm(pts, frequency=0.5, octaves=5)        # in [-1, 1]

``points`` is ``(N, 2)`` (the 2D noise) or ``(N, 3)`` (the 3D noise), under
the rules of :meth:`proctex.Texture.sample` (float64 C-contiguous read in
place; other real dtypes converted; NaN or infinite coordinates evaluate at
the lattice origin: 0 for gradient noise). :class:`Noise` keeps one
configured noise for repeated use, with :meth:`Noise.gradient` (analytic)
and :meth:`Noise.grid` (regular grids through the SIMD row kernels).

Parameters mirror the description format's nodes (``proctex nodes perlin``,
``proctex nodes fbm``): same names, defaults and ranges, and the same
values: ``fbm(p, frequency=f, seed=s)`` equals an ``fbm`` node with
``frequency = f`` baked with ``--seed s``.

Ranges (each documented by the library): ``perlin``, ``improved``,
``value``, ``white``, ``white_table`` and ``fbm`` in [-1, 1];
``turbulence`` and ``ridged`` in [0, 1].
"""

from __future__ import annotations

from typing import Any, Optional

import numpy as np

from . import _count, _int, _points, _proctex, _seed, _threads

__all__ = [
    "Noise",
    "KINDS",
    "perlin",
    "improved",
    "value",
    "white",
    "white_table",
    "fbm",
    "turbulence",
    "ridged",
]

#: Every noise kind :class:`Noise` accepts.
KINDS = ("perlin", "improved", "value", "white", "white_table", "fbm", "turbulence", "ridged")
#: Interpolation kernels of value noise.
INTERPS = ("nearest", "linear", "smoothstep", "quintic", "catmull_rom", "bspline")
#: Basis noises of the fractal sums.
BASES = ("perlin", "improved", "value", "white", "white_table")


class Noise:
    """One configured noise or fractal sum.

    ``kind`` is one of :data:`KINDS`. Common parameters: ``frequency``
    (lattice cells per domain unit), ``seed`` (0 <= seed < 2**64),
    ``period`` (lattice period in cells on every axis, 0 = none: the field
    repeats every ``period / frequency`` units). Perlin noise (and a Perlin
    basis): ``value_amplitude`` (the lecture's node values d; 0 = classic
    gradient noise; default 0, except 0.5 for ``ridged``, as the description
    node: classic gradient noise gives ridged sums straight lattice-aligned
    creases). Value noise (and a value basis): ``interp`` (one of
    :data:`INTERPS`). Fractal sums (``fbm``, ``turbulence``, ``ridged``):
    ``basis`` (one of :data:`BASES`), ``octaves`` (1-16), ``lacunarity``,
    ``gain``, ``offsets`` (per-octave shifts), ``ridge_offset`` and
    ``ridge_weight`` (ridged only). Invalid values are a ValueError.
    """

    __slots__ = ("_native", "params")

    def __init__(
        self,
        kind: str,
        *,
        frequency: float = 1.0,
        seed: int = 0,
        period: int = 0,
        value_amplitude: Optional[float] = None,
        interp: str = "quintic",
        basis: str = "perlin",
        octaves: int = 6,
        lacunarity: float = 2.0,
        gain: float = 0.5,
        offsets: bool = True,
        ridge_offset: float = 1.0,
        ridge_weight: float = 2.0,
    ) -> None:
        if kind not in KINDS:
            raise ValueError(f"unknown noise {kind!r}: one of {KINDS}")
        if value_amplitude is None:
            value_amplitude = 0.5 if kind == "ridged" else 0.0
        period = _count("period", period)
        if period > 1 << 30:
            raise ValueError(f"period = {period} is not in [0, 2**30]")
        octaves = _count("octaves", octaves)
        if not 1 <= octaves <= 16 and kind in ("fbm", "turbulence", "ridged"):
            raise ValueError(f"octaves = {octaves} is not in [1, 16]")
        octaves = min(max(octaves, 1), 16)
        for name, v in (("frequency", frequency), ("lacunarity", lacunarity), ("gain", gain)):
            if not np.isfinite(float(v)):
                raise ValueError(f"{name} = {v} must be finite")
        self.params = dict(
            kind=kind,
            frequency=float(frequency),
            seed=_seed(seed),
            period=period,
            value_amplitude=float(value_amplitude),
            interp=str(interp),
            basis=str(basis),
            octaves=octaves,
            lacunarity=float(lacunarity),
            gain=float(gain),
            offsets=bool(offsets),
            ridge_offset=float(ridge_offset),
            ridge_weight=float(ridge_weight),
        )
        self._native = _proctex.NativeNoise(**self.params)

    def __repr__(self) -> str:
        return f"proctex.noise.Noise({self.params!r})"

    def __reduce__(self) -> tuple:
        p = dict(self.params)
        kind = p.pop("kind")
        return (_rebuild, (kind, p))

    @property
    def kind(self) -> str:
        """The noise kind."""
        return self.params["kind"]

    def sample(self, points: Any, *, threads: Optional[int] = None) -> np.ndarray:
        """Values at ``(N, 2)`` or ``(N, 3)`` points: ``(N,)`` float32."""
        return self._native.sample(_points(points), _threads(threads))

    __call__ = sample

    def gradient(self, points: Any, *, threads: Optional[int] = None) -> np.ndarray:
        """Gradients at ``(N, D)`` points (D = 2 or 3): ``(N, D)`` float32,
        analytic for every kind except white noise (piecewise constant:
        zero)."""
        return self._native.gradient(_points(points), _threads(threads))

    def grid(
        self,
        width: int,
        height: Optional[int] = None,
        *,
        origin: tuple[float, float] = (0.0, 0.0),
        step: Any = 1.0,
        z: Optional[float] = None,
        threads: Optional[int] = None,
    ) -> np.ndarray:
        """A ``(height, width)`` float32 grid ``out[j, i] = f(origin + (i *
        step_x, j * step_y))`` (at height ``z`` with the 3D noise when ``z``
        is given), through the row kernels. ``step`` is a number or
        ``(step_x, step_y)``. Equals :meth:`sample` at the same points bit
        for bit (the row origin is rounded once per row, as the library's
        ``fill_grid``)."""
        w = _count("width", width)
        h = w if height is None else _count("height", height)
        sx, sy = (step, step) if np.ndim(step) == 0 else tuple(step)
        ox, oy = origin
        return self._native.grid(
            w, h, (float(ox), float(oy)), (float(sx), float(sy)),
            None if z is None else float(z), _threads(threads),
        )


def _rebuild(kind: str, params: dict) -> Noise:
    return Noise(kind, **params)


def _one(kind: str, points: Any, threads: Optional[int], params: dict) -> np.ndarray:
    return Noise(kind, **params).sample(points, threads=threads)


def perlin(points: Any, *, frequency: float = 1.0, seed: int = 0, period: int = 0,
           value_amplitude: float = 0.0, threads: Optional[int] = None) -> np.ndarray:
    """The lecture's Perlin noise (unit gradients plus node values ``d``
    scaled by ``value_amplitude``), in [-1, 1]."""
    return _one("perlin", points, threads, dict(frequency=frequency, seed=seed, period=period,
                                                 value_amplitude=value_amplitude))


def improved(points: Any, *, frequency: float = 1.0, seed: int = 0, period: int = 0,
             threads: Optional[int] = None) -> np.ndarray:
    """Improved Perlin noise (Perlin 2002: quintic fade, 12 edge gradients),
    in [-1, 1]."""
    return _one("improved", points, threads, dict(frequency=frequency, seed=seed, period=period))


def value(points: Any, *, frequency: float = 1.0, seed: int = 0, period: int = 0,
          interp: str = "quintic", threads: Optional[int] = None) -> np.ndarray:
    """Lattice value noise interpolated by ``interp``, in [-1, 1]."""
    return _one("value", points, threads, dict(frequency=frequency, seed=seed, period=period,
                                                interp=interp))


def white(points: Any, *, frequency: float = 1.0, seed: int = 0, period: int = 0,
          threads: Optional[int] = None) -> np.ndarray:
    """White noise from the integer lattice hash (one value per cell), in
    [-1, 1]."""
    return _one("white", points, threads, dict(frequency=frequency, seed=seed, period=period))


def white_table(points: Any, *, frequency: float = 1.0, seed: int = 0, period: int = 0,
                threads: Optional[int] = None) -> np.ndarray:
    """The lecture's table white noise (repeats every 256 cells), in
    [-1, 1]."""
    return _one("white_table", points, threads, dict(frequency=frequency, seed=seed, period=period))


def _fractal(kind: str, points: Any, threads: Optional[int], **params: Any) -> np.ndarray:
    return _one(kind, points, threads, params)


def fbm(points: Any, *, frequency: float = 1.0, seed: int = 0, octaves: int = 6,
        lacunarity: float = 2.0, gain: float = 0.5, basis: str = "perlin", offsets: bool = True,
        period: int = 0, value_amplitude: float = 0.0, interp: str = "quintic",
        threads: Optional[int] = None) -> np.ndarray:
    """Fractional Brownian motion: the signed sum of ``octaves`` octaves of
    ``basis`` noise, normalised to [-1, 1]."""
    return _fractal("fbm", points, threads, frequency=frequency, seed=seed, octaves=octaves,
                    lacunarity=lacunarity, gain=gain, basis=basis, offsets=offsets, period=period,
                    value_amplitude=value_amplitude, interp=interp)


def turbulence(points: Any, *, frequency: float = 1.0, seed: int = 0, octaves: int = 6,
               lacunarity: float = 2.0, gain: float = 0.5, basis: str = "perlin",
               offsets: bool = True, period: int = 0, value_amplitude: float = 0.0,
               interp: str = "quintic", threads: Optional[int] = None) -> np.ndarray:
    """Perlin's turbulence: the sum of ``|noise|`` over octaves, in [0, 1]."""
    return _fractal("turbulence", points, threads, frequency=frequency, seed=seed,
                    octaves=octaves, lacunarity=lacunarity, gain=gain, basis=basis,
                    offsets=offsets, period=period, value_amplitude=value_amplitude, interp=interp)


def ridged(points: Any, *, frequency: float = 1.0, seed: int = 0, octaves: int = 6,
           lacunarity: float = 2.0, gain: float = 0.5, basis: str = "perlin",
           offsets: bool = True, ridge_offset: float = 1.0, ridge_weight: float = 2.0,
           period: int = 0, value_amplitude: float = 0.5, interp: str = "quintic",
           threads: Optional[int] = None) -> np.ndarray:
    """Musgrave's ridged multifractal, in [0, 1]. Its Perlin basis has node
    values (``value_amplitude``) 0.5 by default, as the description node."""
    return _fractal("ridged", points, threads, frequency=frequency, seed=seed, octaves=octaves,
                    lacunarity=lacunarity, gain=gain, basis=basis, offsets=offsets,
                    ridge_offset=ridge_offset, ridge_weight=ridge_weight, period=period,
                    value_amplitude=value_amplitude, interp=interp)
