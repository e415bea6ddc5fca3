"""vipro: networked robots agreeing through delayed consensus, simulated in C++, driven from Python.

    import vipro
    scene = vipro.load("scenes/paper/02-constant-d10.toml", network={"delay": 20})
    result = vipro.run(scene)
    result.states          # (K + 1, N) or (K + 1, N, 2) numpy array
    result.metrics         # metrics.json as a dict

docs/python.md is the guide; every function here has a docstring.
"""
from __future__ import annotations

import concurrent.futures
import itertools
import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping

import numpy as np

from . import _vipro
from ._vipro import SceneError, Simulation as _EngineSimulation

__all__ = ["SceneError", "Scene", "Result", "Simulation", "load", "run", "sweep", "analyze", "__version__"]
__version__ = _vipro.__version__

Scene = _vipro.Scene


# --- scenes -----------------------------------------------------------------------------------

def _toml_value(v: Any) -> str:
    """A Python value as the TOML value `--set KEY=VALUE` takes."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        f = float(v)
        if math.isnan(f):
            return "nan"
        if math.isinf(f):
            return "inf" if f > 0 else "-inf"
        return repr(f)
    if isinstance(v, str):
        return json.dumps(v)  # a TOML basic string: JSON's escapes are TOML's
    if isinstance(v, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {type(v).__name__} {v!r} as a scene value")


def _flatten(overrides: Mapping[str, Any], prefix: str = "") -> list[str]:
    """{"network": {"delay": 20}} and {"network.delay": 20} both give ["network.delay=20"]."""
    out = []
    for key, value in overrides.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            out += _flatten(value, name + ".")
        else:
            out.append(f"{name}={_toml_value(value)}")
    return out


def _flatten_dict(overrides: Mapping[str, Any]) -> dict:
    """{"network": {"delay": 20}} -> {"network.delay": 20}"""
    out = {}
    for key, value in overrides.items():
        if isinstance(value, Mapping):
            out.update({f"{key}.{k}": v for k, v in _flatten_dict(value).items()})
        else:
            out[key] = value
    return out


def load(path_or_text: str | os.PathLike | None = None, **overrides: Any) -> Scene:
    """A validated scene from a file, from TOML text, or (no argument) the built-in default.

    Overrides use the command line's dotted keys, as keywords (`**{"network.delay": 20}`) or as
    nested dicts (`network={"delay": 20}`). A bad scene raises SceneError with file, line, column
    and message, as `vipro run` prints them.
    """
    sets = _flatten(overrides)
    if path_or_text is None:
        return _vipro.load_default(sets)
    text = str(path_or_text)
    if isinstance(path_or_text, os.PathLike) or ("\n" not in text and "=" not in text):
        return _vipro.load_file(text, sets)
    return _vipro.load_string(text, "<text>", sets)


def _scene_toml(d: Mapping[str, Any]) -> str:
    """A dict of sections as scene TOML: top-level keys, then [section] and [section.sub] tables,
    and [[obstacle]] for a list of tables."""
    lines: list[str] = []
    tables: list[tuple[str, Mapping[str, Any]]] = []
    arrays: list[tuple[str, list]] = []
    for key, value in d.items():
        if isinstance(value, Mapping):
            tables.append((key, value))
        elif isinstance(value, list) and value and all(isinstance(x, Mapping) for x in value):
            arrays.append((key, value))
        else:
            lines.append(f"{key} = {_toml_value(value)}")

    def table(name: str, t: Mapping[str, Any]) -> None:
        lines.append(f"\n[{name}]")
        subs = []
        for key, value in t.items():
            if isinstance(value, Mapping):
                subs.append((f"{name}.{key}", value))
            else:
                lines.append(f"{key} = {_toml_value(value)}")
        for sub_name, sub in subs:
            table(sub_name, sub)

    for name, t in tables:
        table(name, t)
    for name, items in arrays:
        for item in items:
            lines.append(f"\n[[{name}]]")
            lines += [f"{k} = {_toml_value(v)}" for k, v in item.items()]
    return "\n".join(lines) + "\n"


def _from_dict(d: Mapping[str, Any], **overrides: Any) -> Scene:
    """A validated scene from a dict shaped like a scene file ({"network": {"agents": 6}, ...})."""
    return _vipro.load_string(_scene_toml(d), "<dict>", _flatten(overrides))


Scene.from_dict = staticmethod(_from_dict)  # type: ignore[attr-defined]


# --- runs -------------------------------------------------------------------------------------

def _graph_records(columns: Mapping[str, np.ndarray]) -> np.ndarray:
    g = np.empty(len(columns["from"]), dtype=[("from", "<i4"), ("to", "<i4"), ("weight", "<f8"), ("delay", "<i4")])
    for name in g.dtype.names:
        g[name] = columns[name]
    return g


class Result:
    """One run: numpy arrays of the rows states.csv keeps (every output.every-th step and the last).

    steps (R,), states (R, N) or (R, N, 2), velocities (second-order laws, else None), gain and
    disagreement (R,), robots (a dict of (R, N) arrays: x, y, theta, v, omega, target_x, target_y;
    None without physics), messages (a structured array when traced), graph (a structured array
    of from, to, weight, delay), metrics (metrics.json as a dict), passed (the [expect] checks).
    """

    def __init__(self, scene: Scene, raw: dict):
        self.scene = scene
        self.steps: np.ndarray = raw["steps"]
        self.states: np.ndarray = raw["states"]
        self.velocities: np.ndarray | None = raw["velocities"]
        self.gain: np.ndarray = raw["gain"]
        self.disagreement: np.ndarray = raw["disagreement"]
        self.robots: dict[str, np.ndarray] | None = raw["robots"]
        # fields sent, arrival (-1: lost), from, to, value (coordinate 0), used
        self.messages: np.ndarray | None = raw["messages"]
        self.graph: np.ndarray = _graph_records(raw["graph"])
        self.metrics: dict = json.loads(raw["metrics_json"])
        self.passed: bool = raw["passed"]
        self.exit_code: int = raw["exit_code"]

    @property
    def verdict(self) -> str:
        return self.metrics["verdict"]

    def __repr__(self) -> str:
        m = self.metrics
        first = m.get("convergence_step")
        return (f"<vipro.Result '{self.scene.name}': {len(self.steps)} rows of {self.states.shape[1]} agents, "
                f"verdict {m['verdict']}, first-hit {first if first is not None else 'none'}, "
                f"final δ {m['final_disagreement']:.3g}>")


def run(scene: Scene, out: str | os.PathLike | None = None, render: bool = False,
        law: Callable[[int, np.ndarray, np.ndarray, float], np.ndarray] | None = None,
        trace: bool = False, progress: Callable[[int, int], None] | None = None, record: bool = True) -> Result:
    """Runs a scene and returns its Result; the GIL is released while the engine runs.

    out: a folder to write `vipro run`'s files into (one transaction: an error or Ctrl-C leaves it
    as it was); none are written without it. render: frames and video too (with out).
    law: f(k, x, held, gain) -> x_next, a first-order law in Python, called once per step and
    coordinate with read-only views of x_c(k) and of x_c(k - d); views must not be kept.
    trace: record every message's fate (per-link networks). progress: called as progress(k, K)
    every 256 steps. Ctrl-C raises KeyboardInterrupt and stops the run within 256 steps.
    record: False keeps only the last step's row (none when the run diverged), not the history.
    """
    raw = _vipro.run(scene, None if out is None else os.fspath(out), render, law, trace, progress, record)
    return Result(scene, raw)


class Simulation(_EngineSimulation):
    """A run driven a step at a time: step(n), and read-only zero-copy views of the state.

    state: x(k) as (N,) or (N, 2); velocity (second-order laws); delayed: x(k - d) under the
    uniform delay (None on a per-link network); gain, disagreement, k, finished; robots: a dict
    of the robots' poses and targets now; set_state(values): replace x(k), as a measurement would;
    place_robot(i, x, y, theta=0): move robot i there, at rest; hold_target(i, (x, y) or None):
    drive robot i there instead of where its state maps, until released; set_link_loss(j, i, p):
    messages on link j -> i are lost with probability p from the next step on (needs
    adjustable_loss=True, which runs the per-link machinery: the same bits, at its speed);
    metrics(): metrics.json of the run so far. A view shows the row it was taken at until that
    row's slot in the delay history is reused (d + 1 steps later): copy it to keep it.
    """

    def __init__(self, scene: Scene, law: Callable | None = None, adjustable_loss: bool = False):
        super().__init__(scene, law, adjustable_loss)
        self.scene = scene

    def metrics(self) -> dict:
        return json.loads(self.metrics_json())

    def __repr__(self) -> str:
        return (f"<vipro.Simulation '{self.scene.name}': step {self.k} of {self.scene.steps}, "
                f"δ {self.disagreement:.3g}{', finished' if self.finished else ''}>")


# --- sweeps and analysis ----------------------------------------------------------------------

def _sweep_row(metrics: dict, dimensions: int) -> tuple:
    value = metrics.get("consensus_value")
    values = value if isinstance(value, list) else [value]
    per_coordinate = tuple(math.nan if c >= len(values) or values[c] is None else values[c] for c in range(dimensions))
    nan_if_none = lambda v: math.nan if v is None else v  # noqa: E731
    minus_if_none = lambda v: -1 if v is None else v  # noqa: E731
    return ((metrics.get("convergence_step") is not None, minus_if_none(metrics.get("convergence_step")),
             metrics.get("settling_step") is not None, minus_if_none(metrics.get("settling_step")),
             nan_if_none(metrics.get("final_disagreement"))) + per_coordinate +
            (bool(metrics.get("diverged")), metrics.get("verdict", ""),
             metrics.get("expectations_met") if metrics.get("expectations") else None))


def _sweep_fields(dimensions: int) -> list:
    values = [("consensus_value", "<f8")] if dimensions == 1 else [("consensus_value_x", "<f8"), ("consensus_value_y", "<f8")]
    return ([("converged", "?"), ("convergence_step", "<i8"), ("settled", "?"), ("settling_step", "<i8"),
             ("final_disagreement", "<f8")] + values +
            [("diverged", "?"), ("verdict", "U16"), ("expected", "O")])  # expected: None when nothing is expected


def sweep(scene: Scene | str | os.PathLike, vary: Mapping[str, Iterable[Any]], jobs: int | None = None,
          **overrides: Any) -> np.ndarray:
    """Runs every combination of the values in `vary` (dotted keys, as overrides) and returns one
    row per run as a structured array: the varied keys, then converged, convergence_step (-1:
    none), settled, settling_step, final_disagreement, consensus_value (2-D: consensus_value_x and
    consensus_value_y), diverged, verdict and expected (None for a scene with no [expect]).
    jobs: threads (default: the cores), which the engine runs side by side. Ctrl-C stops the runs
    in progress within a step, starts no more, and raises KeyboardInterrupt.

    `scene` is a path or TOML text (each run loads it with its overrides) or a Scene loaded from a
    file. Varying `seed` redraws x(0) and, for a random graph without network.graph_seed, the
    graph too.
    """
    if isinstance(scene, _vipro.Scene):
        source = scene.source
        if source in ("<default>",) or source.startswith("<"):
            raise ValueError("sweep: give the scene as a path or TOML text (a Scene from a dict or text "
                             "cannot be loaded again with other values)")
    else:
        source = os.fspath(scene)
    keys = list(vary)
    combos = list(itertools.product(*(list(vary[k]) for k in keys)))
    # nothing is rendered or written (as `vipro sweep`): the scene's output estimates do not apply
    base = {"render.enabled": False, "output.states": False, "output.robots": False}
    base.update(_flatten_dict(overrides))

    stop = _vipro.StopToken()

    def one(values: tuple) -> tuple:
        sets = dict(base)
        sets.update(zip(keys, values))
        s = load(source, **sets)
        return _sweep_row(json.loads(_vipro.run_summary(s, stop)), s.dimensions)

    workers = jobs or os.cpu_count() or 1
    pool = concurrent.futures.ThreadPoolExecutor(max_workers=workers)
    try:
        futures = [pool.submit(one, c) for c in combos]
        rows = [f.result() for f in futures]  # the main thread waits here, where Ctrl-C lands
    except BaseException:
        stop.stop()  # the runs in progress stop within a step; the others never start
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    pool.shutdown(wait=True)
    key_fields = []
    for i, k in enumerate(keys):
        column = np.asarray([c[i] for c in combos])
        key_fields.append((k, column.dtype if column.dtype.kind != "U" else f"U{max(1, column.dtype.itemsize // 4)}"))
    dimensions = load(source, **base).dimensions
    out = np.empty(len(combos), dtype=key_fields + _sweep_fields(dimensions))
    for r, (values, row) in enumerate(zip(combos, rows)):
        out[r] = tuple(values) + row
    return out


def analyze(scene: Scene | str | os.PathLike, **overrides: Any) -> dict:
    """`vipro analyze --json`'s report as a dict: the Laplacian, the stability limit, the predicted
    and the measured convergence, and what the linear analysis ignores."""
    source = scene.source if isinstance(scene, _vipro.Scene) else os.fspath(scene)
    return json.loads(_vipro.analyze_json(source, _flatten(overrides)))
