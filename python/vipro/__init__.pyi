# Type hints for the vipro package (docs/python.md is the guide).
from os import PathLike
from typing import Any, Callable, Iterable, Mapping, NamedTuple

import numpy as np
import numpy.typing as npt

__version__: str

Law = Callable[[int, npt.NDArray[np.float64], npt.NDArray[np.float64], float], npt.ArrayLike]

class SceneError(ValueError):
    file: str
    line: int      # 1-based; 0 when the error has no position
    column: int
    message: str

class Scene:
    name: str
    source: str    # the file, "<text>", "<dict>" or "<default>"
    overrides: list[str]  # the KEY=VALUE overrides it was loaded with (vipro.sweep and vipro.analyze apply them)
    file: str | None      # the scene file, made absolute when loaded (None for text, a dict, the default)
    seed: int
    steps: int
    agents: int
    dimensions: int
    order: int     # 1: x; 2: x and v (protocol.law = "second-order")
    delay: int | None  # d, every message's delay; None when they differ (per-link delays, jitter)
    every: int     # output.every: the rows kept
    physics: bool
    per_link: bool
    warnings: list[str]
    description: str
    @staticmethod
    def from_dict(d: Mapping[str, Any], **overrides: Any) -> Scene: ...

class Result:
    scene: Scene
    steps: npt.NDArray[np.int64]                  # (R,)
    states: npt.NDArray[np.float64]               # (R, N) or (R, N, 2)
    velocities: npt.NDArray[np.float64] | None    # second-order laws: like states
    gain: npt.NDArray[np.float64]                 # (R,)
    disagreement: npt.NDArray[np.float64]         # (R,)
    robots: dict[str, npt.NDArray[np.float64]] | None  # x, y, theta, v, omega, target_x, target_y: (R, N)
    messages: np.ndarray | None                   # sent, arrival, from, to, value, used
    graph: np.ndarray                             # from, to, weight, delay
    metrics: dict[str, Any]                       # metrics.json
    passed: bool
    exit_code: int
    @property
    def verdict(self) -> str: ...
    def to_networkx(self) -> Any: ...  # networkx.DiGraph: weight, delay (and messages, lost when traced) per link

class Simulation:
    scene: Scene
    def __init__(self, scene: Scene, law: Law | None = ..., adjustable_loss: bool = ...) -> None: ...
    def step(self, n: int = ...) -> int: ...
    @property
    def k(self) -> int: ...
    @property
    def finished(self) -> bool: ...
    @property
    def state(self) -> npt.NDArray[np.float64]: ...             # (N,) or (N, 2), read-only view
    @property
    def velocity(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def delayed(self) -> npt.NDArray[np.float64] | None: ...    # x(k - d); None per link
    @property
    def gain(self) -> float: ...
    @property
    def disagreement(self) -> float: ...
    @property
    def robots(self) -> dict[str, npt.NDArray[np.float64]] | None: ...  # x, y, theta, v, omega, target_x, target_y: (N,)
    def set_state(self, values: npt.ArrayLike) -> None: ...
    def place_robot(self, i: int, x: float, y: float, theta: float = ...) -> None: ...
    def hold_target(self, i: int, target: tuple[float, float] | None) -> None: ...
    def set_link_loss(self, from_: int, to: int, rate: float) -> None: ...
    def metrics(self) -> dict[str, Any]: ...

def load(path_or_text: str | PathLike[str] | None = ..., graph: Any = ..., **overrides: Any) -> Scene: ...
def graph_summary(graph: Any) -> str: ...
def run(scene: Scene, out: str | PathLike[str] | None = ..., render: bool = ..., law: Law | None = ...,
        trace: bool = ..., progress: Callable[[int, int], None] | None = ..., record: bool = ...) -> Result: ...
class SweepResult(NamedTuple):
    rows: np.ndarray       # one per run: the sweep CSV's columns
    summary: np.ndarray    # one per group of the non-seed keys: the summary CSV's columns

def sweep(scene: Scene | str | PathLike[str] | None, vary: Mapping[str, Iterable[Any]], jobs: int | None = ...,
          **overrides: Any) -> SweepResult: ...
def analyze(scene: Scene | str | PathLike[str], **overrides: Any) -> dict[str, Any]: ...
