# Type stubs of the silo module (python/bindings.cpp, python/study_bindings.cpp). Lengths in disk diameters.
# tests/python/test_stubs.py checks that every signature here matches the module.
import os
import pathlib
from typing import Any, Callable, Iterable, Literal, Mapping, Optional, Sequence, SupportsIndex, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
SUPPORT_NONE: int
SUPPORT_BASE: int
SUPPORT_LEFT: int
SUPPORT_RIGHT: int
SUPPORT_HOPPER_LEFT: int
SUPPORT_HOPPER_RIGHT: int
SUPPORT_OBSTACLE_0: int
CELL_TOP: int

_Path = Union[str, os.PathLike[str]]
_Int = SupportsIndex  # int, NumPy integers (bool is refused)
_Index = Literal["grid", "delaunay"]
_Numeric = Literal["filtered", "double", "extended"]
_Family = Literal["rings", "sectors", "cone-rings", "semicircle-sectors", "column"]

class Packing:
    """A packing: disk centers, radii and supports in a container (immutable)."""

    @property
    def x(self) -> npt.NDArray[np.float64]: ...
    @property
    def y(self) -> npt.NDArray[np.float64]: ...
    @property
    def r(self) -> npt.NDArray[np.float64]: ...
    @property
    def s1(self) -> npt.NDArray[np.int32]: ...
    @property
    def s2(self) -> npt.NDArray[np.int32]: ...
    @property
    def positions(self) -> npt.NDArray[np.float64]: ...
    @property
    def n(self) -> int: ...
    @property
    def width(self) -> float: ...
    @property
    def aperture(self) -> float: ...
    @property
    def periodic(self) -> bool: ...
    @property
    def wall_angle(self) -> float: ...
    @property
    def hopper_outlet(self) -> float: ...
    @property
    def aperture_x(self) -> float: ...
    @property
    def obstacles(self) -> list[Tuple[float, float, float]]: ...
    @property
    def origin(self) -> Tuple[float, float]: ...
    @property
    def metadata(self) -> dict[str, str]: ...
    def __len__(self) -> int: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...
    def write(self, path: _Path) -> None: ...
    @staticmethod
    def from_arrays(
        x: npt.ArrayLike,
        y: npt.ArrayLike,
        r: npt.ArrayLike,
        width: float,
        *,
        aperture: float = 0.0,
        periodic: bool = False,
        s1: Optional[npt.ArrayLike] = None,
        s2: Optional[npt.ArrayLike] = None,
        metadata: Optional[Mapping[str, str]] = None,
    ) -> Packing: ...

def read_packing(path: _Path) -> Packing: ...
def deposit(
    n: _Int,
    width: float,
    delta: float = 0.0062,
    seed: _Int = 1,
    *,
    distribution: Optional[Literal["mono", "bidisperse", "uniform", "gaussian"]] = None,
    radius: float = 0.5,
    radius2: float = 0.0,
    fraction2: float = 0.0,
    radius_min: float = 0.0,
    radius_max: float = 0.0,
    sigma: float = 0.0,
    fill_fraction: float = 0.3,
    periodic: bool = False,
    index: _Index = "grid",
    numeric: _Numeric = "filtered",
    eager: bool = False,
    wall_angle: float = 0.0,
    hopper_outlet: Optional[float] = None,
    aperture_x: Optional[float] = None,
    obstacles: Optional[Sequence[Tuple[float, float, float]]] = None,
) -> Packing: ...
def tap(
    packing: Packing,
    amplitude: float,
    taps: _Int,
    mc_sweeps: Optional[_Int] = None,
    seed: Optional[_Int] = 1,
    *,
    delta: Optional[float] = None,
    index: Optional[_Index] = None,
    numeric: Optional[_Numeric] = None,
    eager: Optional[bool] = None,
    report: bool = False,
    callback: Optional[Callable[[dict[str, Any]], object]] = None,
    bulk_margin: float = 2.0,
) -> Union[Packing, Tuple[Packing, dict[str, npt.NDArray[np.float64]]]]: ...
def discharge(
    packing: Packing,
    aperture: float,
    seed: _Int = 1,
    *,
    delta: float = 0.0062,
    index: _Index = "grid",
    numeric: _Numeric = "filtered",
    eager: bool = False,
    aperture_x: Optional[float] = None,
) -> Tuple[Packing, dict[str, Any]]: ...
def avalanches(
    packing: Packing,
    aperture: float,
    unclog: Literal["tap", "local"] = "tap",
    unclog_amplitude: float = 1.5,
    *,
    unclog_radius: Optional[float] = None,
    unclog_sweeps: _Int = 20,
    max_avalanches: _Int = 100,
    max_attempts: _Int = 100,
    seed: _Int = 1,
    save_states: bool = False,
    out: Optional[_Path] = None,
    delta: float = 0.0062,
    index: _Index = "grid",
    numeric: _Numeric = "filtered",
    eager: bool = False,
) -> dict[str, Any]: ...
def check(packing: Packing, tolerance: float = 1e-09) -> dict[str, Any]: ...
def arches(packing: Packing) -> dict[str, Any]: ...
def density(
    packings: Union[Packing, Iterable[Packing]],
    family: _Family,
    rho: Optional[float] = None,
    dtheta: Optional[float] = None,
    aperture: Optional[float] = None,
    height: Optional[float] = None,
    unit: Literal["d", "au"] = "d",
) -> dict[str, npt.NDArray[Any]]: ...
def packing_fraction(
    packing: Packing,
    window: Union[Literal["bulk", "global"], Sequence[float]] = "bulk",
    margin: float = 2.0,
) -> float: ...
def bulk_window(packing: Packing, margin: float = 2.0) -> Tuple[float, float, float, float]: ...
def structure(
    packing: Packing,
    psi6: Literal["cell-edges", "cell-neighbors", "contacts"] = "cell-edges",
    *,
    y_top: Optional[float] = None,
    contact_tolerance: float = 1e-09,
    wall_band: float = 2.0,
    bulk_margin: float = 2.0,
) -> dict[str, Any]: ...
def write_gsd(
    path: _Path,
    packings: Union[Packing, Iterable[Packing]],
    *,
    height: Optional[float] = None,
    margin: float = 2.0,
    phi_bulk: Optional[Sequence[float]] = None,
    amplitude: Optional[Sequence[float]] = None,
    bonds: Literal["supports", "contacts"] = "supports",
) -> None: ...

class Scene:
    """A scene: everything `silo run` needs to reproduce a study (valid by construction)."""

    @staticmethod
    def from_toml(text: str, source: str = "<scene>") -> Scene: ...
    @staticmethod
    def from_dict(scene: Mapping[str, Mapping[str, Any]], source: str = "<dict>") -> Scene: ...
    def to_toml(self) -> str: ...
    def to_dict(self) -> dict[str, dict[str, Any]]: ...
    def replace(self, changes: Mapping[str, Optional[Mapping[str, Any]]]) -> Scene: ...
    @property
    def name(self) -> str: ...
    def __eq__(self, other: object) -> bool: ...

class Study:
    """The results of silo.run: the study in its output folder."""

    @property
    def scene(self) -> Scene: ...
    @property
    def out(self) -> pathlib.Path: ...
    @property
    def summary(self) -> dict[str, Any]: ...
    @property
    def figures(self) -> list[pathlib.Path]: ...
    @property
    def results(self) -> list[dict[str, Any]]: ...
    def deposits(self, amplitude: _Int = 0) -> list[Packing]: ...
    def discharged(self, amplitude: _Int = 0, aperture: _Int = 0) -> list[Packing]: ...

class Sweep:
    """The results of silo.run for a scene file with [[sweep]] tables."""

    @property
    def name(self) -> str: ...
    @property
    def out(self) -> pathlib.Path: ...
    @property
    def summary(self) -> dict[str, Any]: ...
    @property
    def axes(self) -> list[dict[str, Any]]: ...
    @property
    def points(self) -> list[dict[str, Any]]: ...
    @property
    def figures(self) -> list[pathlib.Path]: ...
    def __len__(self) -> int: ...

def load_scene(path: _Path) -> Scene: ...
def run(
    scene: Union[Scene, _Path],
    out: Optional[_Path] = None,
    *,
    progress: Optional[Callable[[dict[str, Any]], object]] = None,
    threads: _Int = 0,
) -> Union[Study, Sweep]: ...
