"""Bakes of any size on a Dask cluster.

:func:`bake` returns a lazy :class:`dask.array.Array` whose every chunk is a
tile-exact window (:meth:`proctex.Texture.bake` with ``window=``) of one
virtual image, so the assembled array equals the single-machine bake bit
for bit, and ``arr.to_zarr("planet.zarr")`` writes a chunked, compressed
array of any size with the cluster doing the work::

    >>> import proctex, proctex.dask
    >>> tex = proctex.Texture.preset("fbm")
    >>> arr = proctex.dask.bake(tex, shape=(8192, 8192), chunks=2048, output="height")
    >>> arr.chunksize
    (2048, 2048)

Tasks are pure functions of their window: a task lost with a worker is
simply recomputed, giving the same bits. Each worker process unpickles the
texture (its description text) and compiles it once: compiled programs,
with their tables (reaction-diffusion, Fourier synthesis, images), are
cached per process (:func:`proctex.cache_info`).

Needs ``dask[array]`` (and ``dask[distributed]`` for a cluster, ``zarr``
for ``to_zarr``): ``pip install "proctex[dask]"``.
"""

from __future__ import annotations

from typing import Any, Optional, Union

import numpy as np

from . import Texture, _int, _seed

__all__ = ["bake"]


def _block(
    tex: Texture,
    width: int,
    height: int,
    seed: int,
    scale: Optional[float],
    tileable: bool,
    output: Optional[str],
    threads: Optional[int],
    block_info: Any = None,
) -> np.ndarray:
    (y0, y1), (x0, x1) = block_info[None]["array-location"][:2]
    return tex.bake(
        width,
        height,
        seed=seed,
        scale=scale,
        tileable=tileable,
        output=output,
        window=(x0, y0, x1 - x0, y1 - y0),
        threads=threads,
    )


def bake(
    tex: Texture,
    shape: tuple[int, int],
    chunks: Union[int, tuple[int, int]] = 4096,
    seed: int = 0,
    *,
    scale: Optional[float] = None,
    tileable: bool = False,
    output: Optional[str] = None,
    threads: Optional[int] = 1,
) -> "dask.array.Array":  # noqa: F821
    """A lazy ``(H, W)`` (scalar output) or ``(H, W, 3)`` (colour output)
    float32 Dask array of ``tex`` baked at ``shape = (H, W)``, equal to
    ``tex.bake(W, H, seed=seed, scale=scale, tileable=tileable,
    output=output)`` bit for bit.

    ``chunks``: the tile side (an int) or ``(rows, columns)``; edge tiles
    are smaller. ``threads``: evaluation threads per task (default 1: Dask
    supplies the parallelism, one task per worker thread; None uses each
    worker process's proctex pool, see :func:`proctex.set_threads`).

    Invalid arguments raise at once (ValueError, :class:`DescriptionError`),
    not when the graph runs: the description is compiled here once to find
    its output type (which also checks ``tileable``)."""
    import dask.array as da
    from dask.base import tokenize

    if not isinstance(tex, Texture):
        raise TypeError(f"tex must be a proctex.Texture, not {type(tex).__name__}")
    try:
        h, w = (_int("shape", v) for v in shape)
    except (TypeError, ValueError):
        raise ValueError(f"shape must be (height, width), not {shape!r}") from None
    for n, v in (("height", h), ("width", w)):
        if not 1 <= v < (1 << 32):
            raise ValueError(f"{n} = {v} is not in [1, 2**32)")
    if isinstance(chunks, (int, np.integer)):
        ch, cw = int(chunks), int(chunks)
    else:
        try:
            ch, cw = (_int("chunks", v) for v in chunks)
        except (TypeError, ValueError):
            raise ValueError(f"chunks must be an int or (rows, columns), not {chunks!r}") from None
    if ch < 1 or cw < 1:
        raise ValueError(f"chunks must be positive, not {chunks!r}")
    seed = _seed(seed)
    # Validates scale, tileable and output, and tells the output type.
    probe = tex.bake(w, h, seed=seed, scale=scale, tileable=tileable, output=output, window=(0, 0, 1, 1))
    color = probe.ndim == 3
    rows = tuple(min(ch, h - y) for y in range(0, h, ch))
    cols = tuple(min(cw, w - x) for x in range(0, w, cw))
    chunk_spec = (rows, cols, (3,)) if color else (rows, cols)
    name = "proctex-bake-" + tokenize(
        tex.file, tex.source, tex.overrides, (h, w), chunk_spec, seed, scale, tileable, output
    )
    return da.map_blocks(
        _block,
        tex,
        w,
        h,
        seed,
        scale,
        bool(tileable),
        output,
        threads,
        dtype=np.float32,
        chunks=chunk_spec,
        meta=np.empty((0,) * len(chunk_spec), np.float32),
        name=name,
    )
