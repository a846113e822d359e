"""Type stubs of the stragen package (the extension module stragen._stragen)."""

from os import PathLike
from typing import Any, Literal, Mapping, Sequence, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, PathLike[str]]
_Column = Union[str, tuple[str, str]]
_Group = Union[str, int]
_Query = Union[Mapping[str, float], Sequence[float], npt.NDArray[np.float64]]
_Data = Any  # an L × D float64 C-contiguous numpy array, or a pandas DataFrame

__version__: str

class StragenError(Exception): ...

class DataError(StragenError):
    path: str | None
    line: int | None
    row: int | None
    column: str | None

class ParameterError(StragenError):
    parameter: str

class NoRouteError(StragenError):
    start: int
    target: int
    start_component: int
    target_component: int

class MapFileError(StragenError):
    path: str | None

class CollisionError(StragenError):
    which: str | None
    pair: str | None
    start: int | None
    target: int | None

class Layout:
    def __init__(self, groups: Mapping[str, Mapping[str, Sequence[_Column]]]) -> None: ...
    @staticmethod
    def from_json(path: _Path) -> Layout: ...
    def to_json(self) -> str: ...
    @property
    def columns(self) -> list[str]: ...
    @property
    def units(self) -> list[str]: ...
    @property
    def groups(self) -> list[str]: ...
    def group_columns(self, group: str | int) -> list[str]: ...
    def __len__(self) -> int: ...
    def __eq__(self, other: object) -> bool: ...

class Trajectory:
    @property
    def rows(self) -> npt.NDArray[np.float64]: ...
    @property
    def nodes(self) -> npt.NDArray[np.uint32]: ...
    @property
    def hops(self) -> int: ...
    @property
    def costs(self) -> dict[str, float]: ...
    @property
    def planner(self) -> str: ...
    @property
    def columns(self) -> list[str]: ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def unknown(self) -> dict[str, Any] | None: ...
    @property
    def hop_kinds(self) -> list[str]: ...
    @property
    def smoothing(self) -> dict[str, Any] | None: ...
    @property
    def row_kinds(self) -> list[str]: ...
    @property
    def robot(self) -> str | None: ...
    @property
    def computed_columns(self) -> list[str]: ...
    @property
    def start(self) -> dict[str, Any] | None: ...
    @property
    def target(self) -> dict[str, Any] | None: ...
    @property
    def learned_differences(self) -> list[dict[str, Any]]: ...
    def motor_angles(self) -> npt.NDArray[np.float64]: ...
    @property
    def motor_columns(self) -> list[str]: ...
    def to_csv(self, path: _Path) -> None: ...
    def to_json(self, path: _Path) -> None: ...
    def to_bytes(self) -> bytes: ...
    @staticmethod
    def from_bytes(data: bytes) -> Trajectory: ...
    def __eq__(self, other: object) -> bool: ...
    def __len__(self) -> int: ...

class Map:
    @property
    def layout(self) -> Layout: ...
    @property
    def nodes(self) -> npt.NDArray[np.float64]: ...
    @property
    def normalized_nodes(self) -> npt.NDArray[np.float64]: ...
    @property
    def edges(self) -> npt.NDArray[np.uint32]: ...
    def components(self) -> tuple[npt.NDArray[np.uint32], int]: ...
    def inspect(self) -> dict[str, Any]: ...
    def prune(
        self, data: _Data, *, preserve_connectivity: bool | None = None, iterations: int | None = None
    ) -> dict[str, Any]: ...
    def validate(self, data: _Data, *, iterations: int | None = None) -> dict[str, Any]: ...
    def learn(self, rows: _Data) -> int: ...
    def train_more(
        self,
        data: _Data,
        *,
        iterations: int | None = None,
        strict: bool = False,
        extra: Literal["error", "ignore"] = "error",
    ) -> dict[str, int]: ...
    def known_rows(self, rows: _Data) -> dict[str, Any]: ...
    def save(self, path: _Path) -> None: ...
    def to_bytes(self) -> bytes: ...
    @staticmethod
    def from_bytes(data: bytes) -> Map: ...
    def plan(
        self,
        start: _Query,
        target: _Query,
        *,
        planner: str = "diffusion",
        criterion: _Group | None = None,
        k: int | None = None,
        tolerance: float | None = None,
        shortcut: bool = False,
        smooth: bool | Literal["length", "corners"] = False,
        strict: bool = False,
        keep_rest: bool = True,
        collisions: bool = False,
        scene: _Path | None = None,
        srdf: _Path | None = None,
        package_paths: Sequence[_Path] = (),
        collision_margin: float = 1e-3,
    ) -> Trajectory: ...
    def plan_batch(
        self,
        pairs: Sequence[tuple[_Query, _Query]],
        *,
        planner: str = "diffusion",
        criterion: _Group | None = None,
        k: int | None = None,
        tolerance: float | None = None,
        shortcut: bool = False,
        smooth: bool | Literal["length", "corners"] = False,
        strict: bool = False,
        keep_rest: bool = True,
        collisions: bool = False,
        scene: _Path | None = None,
        srdf: _Path | None = None,
        package_paths: Sequence[_Path] = (),
        collision_margin: float = 1e-3,
    ) -> list[Trajectory]: ...
    def collisions(
        self,
        rows: npt.NDArray[np.float64] | Sequence[Sequence[float]],
        *,
        scene: _Path | None = None,
        srdf: _Path | None = None,
        package_paths: Sequence[_Path] = (),
    ) -> list[list[dict[str, Any]]]: ...
    def complete(self, partial: _Query) -> dict[str, float]: ...
    @property
    def roadmaps(self) -> list[int]: ...
    def __len__(self) -> int: ...

def train(
    data: _Data,
    layout: Layout,
    *,
    p: float = 0.01,
    zeta: _Group | None = None,
    eta: _Group | None = None,
    epsilon_b: float = 0.2,
    alpha_f: float = 0.1,
    sigma_f: float | None = None,
    q: int = 10,
    t_max: int | None = None,
    noise: float = 0.001,
    iterations: int = 3000,
    seed: int = 0,
    preserve_connectivity: bool = False,
    extra: Literal["error", "ignore"] = "error",
) -> Map: ...
def load(path: _Path, *, urdf: _Path | None = None) -> Map: ...
def read_csv(
    path: _Path, layout: Layout, *, extra: Literal["error", "ignore"] = "error"
) -> npt.NDArray[np.float64]: ...
def generate(
    mode: str = "sequential",
    n: int = 1000,
    seed: int = 0,
    *,
    start: int = 0,
    stop: int | None = None,
    **options: Any,
) -> tuple[npt.NDArray[np.float64], Layout]: ...
def read_bag(
    path: _Path,
    topic: str = "/joint_states",
    *,
    urdf: _Path | None = None,
    tips: Sequence[str] | None = None,
    gravity: Sequence[float] | None = None,
    joints: Sequence[str] | None = None,
    chain: tuple[str, str] | None = None,
    hold: Mapping[str, float] | None = None,
    rate: float | None = None,
) -> tuple[npt.NDArray[np.float64], Layout, npt.NDArray[np.int64]]: ...
def generate_urdf(
    path: _Path,
    tips: Sequence[str] | None = None,
    mode: str = "babble",
    n: int = 1000,
    seed: int = 0,
    gravity: Sequence[float] | None = None,
    period: float | None = None,
    collision_free: bool = False,
    scene: _Path | None = None,
    srdf: _Path | None = None,
    package_paths: Sequence[_Path] = (),
    *,
    start: int = 0,
    stop: int | None = None,
    joints: Sequence[str] | None = None,
    chain: tuple[str, str] | None = None,
    hold: Mapping[str, float] | None = None,
) -> tuple[npt.NDArray[np.float64], Layout]: ...
