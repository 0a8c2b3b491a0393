"""Type stubs of the native module `proctex._proctex` (PyO3). The public
API is `proctex` (Texture, presets, nodes, ...), `proctex.noise` and
`proctex.dask`; this module is its implementation."""

from typing import Any, Optional

import numpy as np
import numpy.typing as npt

FD_STEP: float

class DescriptionError(ValueError):
    """Problems in a description: `problems` (each with file, line, column),
    `report` (the CLI's annotated report), `file`."""

    problems: list[Problem]
    report: str
    file: str

class Problem:
    """One problem of a description, located as the CLI locates it."""

    kind: str
    location: str
    file: str
    line: int
    column: int
    message: str
    label: str
    help: Optional[str]

class NativeTexture:
    def __init__(self, file: str, src: str, sets: list[str], base_dir: Optional[str] = None) -> None: ...
    @property
    def scale(self) -> float: ...
    @property
    def z(self) -> float: ...
    @property
    def name(self) -> Optional[str]: ...
    @property
    def summary(self) -> Optional[str]: ...
    @property
    def file(self) -> str: ...
    @property
    def outputs(self) -> list[tuple[str, str]]: ...
    @property
    def default_output(self) -> Optional[str]: ...
    def bake(
        self,
        width: int,
        height: int,
        seed: int,
        scale: Optional[float],
        tileable: bool,
        output: Optional[str],
        window: Optional[tuple[int, int, int, int]],
        threads: Optional[int],
    ) -> npt.NDArray[np.float32]: ...
    def sample(
        self, points: npt.NDArray[np.float64], seed: int, output: Optional[str], threads: Optional[int]
    ) -> npt.NDArray[np.float32]: ...
    def gradient(
        self, points: npt.NDArray[np.float64], seed: int, output: Optional[str], threads: Optional[int]
    ) -> npt.NDArray[np.float32]: ...

class NativeNoise:
    def __init__(
        self,
        kind: str,
        frequency: float,
        seed: int,
        period: int,
        value_amplitude: float,
        interp: str,
        basis: str,
        octaves: int,
        lacunarity: float,
        gain: float,
        offsets: bool,
        ridge_offset: float,
        ridge_weight: float,
    ) -> None: ...
    @property
    def kind(self) -> str: ...
    def sample(self, points: npt.NDArray[np.float64], threads: Optional[int]) -> npt.NDArray[np.float32]: ...
    def gradient(self, points: npt.NDArray[np.float64], threads: Optional[int]) -> npt.NDArray[np.float32]: ...
    def grid(
        self,
        width: int,
        height: int,
        origin: tuple[float, float],
        step: tuple[float, float],
        z: Optional[float],
        threads: Optional[int],
    ) -> npt.NDArray[np.float32]: ...

def presets() -> list[tuple[str, str, float]]: ...
def preset_source(name: str) -> tuple[str, str]: ...
def nodes() -> list[dict[str, Any]]: ...
def set_threads(threads: int) -> int: ...
def get_threads() -> int: ...
def cache_info() -> tuple[int, int, int]: ...
def clear_cache() -> None: ...
