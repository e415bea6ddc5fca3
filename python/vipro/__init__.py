"""vipro: networked robots agreeing through delayed consensus, simulated in C++, driven from Python.

    import vipro
    scene = vipro.load("scenes/paper/02-constant-d10.toml", network={"delay": 20})
    result = vipro.run(scene)
    result.states          # (K + 1, N) or (K + 1, N, 2) numpy array
    result.metrics         # metrics.json as a dict

docs/python.md is the guide; every function here has a docstring.
"""
from __future__ import annotations

import json
import math
import os
from typing import Any, Callable, Iterable, Mapping, NamedTuple

import numpy as np

from . import _vipro
from ._graphs import _GRAPH_LISTS, _graph_overrides, graph_summary
from ._vipro import SceneError, Simulation as _EngineSimulation

__all__ = ["SceneError", "Scene", "Result", "Simulation", "SweepResult", "load", "run", "sweep", "analyze", "graph_summary",
           "__version__"]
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
    if isinstance(v, Mapping):  # an inline table ([[network.link]] entries)
        return "{" + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + "}"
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


def load(path_or_text: str | os.PathLike | None = None, graph: Any = None, **overrides: Any) -> Scene:
    """A validated scene from a file, from TOML text, or (no argument) the built-in default.

    Overrides use the command line's dotted keys, as keywords (`**{"network.delay": 20}`) or as
    nested dicts (`network={"delay": 20}`). A bad scene raises SceneError with file, line, column
    and message, as `vipro run` prints them.

    graph: the network as a custom topology, before the overrides: a networkx Graph or DiGraph
    (nodes in sorted order are agents 0..N-1; edge attributes `weight` and `delay`), an N x N
    numpy adjacency matrix (row i: the weights agent i gives each j), or a list of [from, to] or
    [from, to, weight] links.
    """
    graph_sets = _flatten(_graph_overrides(graph)) if graph is not None else []
    sets = graph_sets + _flatten(overrides)
    # metrics.json's `overrides` names the graph by its summary, not by its links (10^5 edges
    # would be megabytes of it); the Scene keeps them all, to be swept or analysed again
    recorded = None
    if graph is not None:
        recorded = [s for s in graph_sets if s.split("=", 1)[0] not in _GRAPH_LISTS]
        recorded += [f"graph={graph_summary(graph)}"] + _flatten(overrides)
    if path_or_text is None:
        return _vipro.load_default(sets, recorded)
    if not isinstance(path_or_text, (str, os.PathLike)):
        raise TypeError(f"load: expected a scene file's path, TOML text or None, got {type(path_or_text).__name__}")
    text = str(path_or_text)
    if isinstance(path_or_text, os.PathLike) or ("\n" not in text and "=" not in text):
        return _vipro.load_file(text, sets, recorded)
    return _vipro.load_string(text, "<text>", sets, recorded)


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

    def to_networkx(self) -> Any:
        """The run's graph in networkx: agents 0..N-1, each link j -> i with its `weight` and `delay`
        (the base delay, jitter on top) and, when the run was traced, `messages` (sent on it) and
        `lost`. An undirected network (every link has its reverse of the same weight and delay) is a
        networkx Graph, an edge per pair whose `messages` and `lost` count both directions; any other
        is a DiGraph, an edge per link. Needs networkx (imported here, not by `import vipro`)."""
        import networkx as nx
        links = {(f, t): (w, d) for f, t, w, d in zip(self.graph["from"].tolist(), self.graph["to"].tolist(),
                                                    self.graph["weight"].tolist(), self.graph["delay"].tolist())}
        undirected = all(links.get((t, f)) == wd for (f, t), wd in links.items())
        g = (nx.Graph if undirected else nx.DiGraph)(name=self.scene.name)
        g.add_nodes_from(range(self.scene.agents))
        for (f, t), (w, d) in links.items():
            g.add_edge(f, t, weight=w, delay=d)
        if self.messages is not None:
            for u, v in g.edges:
                g.edges[u, v].update(messages=0, lost=0)
            for f, t, arrival in zip(self.messages["from"].tolist(), self.messages["to"].tolist(),
                                     self.messages["arrival"].tolist()):
                e = g.edges[f, t]
                e["messages"] += 1
                e["lost"] += arrival < 0
        return g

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
    coordinate with read-only copies of x_c(k) and of x_c(k - d) (it may keep them).
    trace: record every message's fate (per-link networks). progress: called as progress(k, K)
    every 256 steps. Ctrl-C raises KeyboardInterrupt and stops the run within 256 steps.
    record: False keeps only the last step's row (none when the run diverged), not the history.
    """
    if out is not None and os.fspath(out) == "":
        raise ValueError("run: out = '': give a folder to write into, or None to write nothing")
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

# the sweep CSV's and its summary's column types, {name: type}, from the engine's own tables (the
# ones its writers and docs/outputs-reference.md come from); the varied keys' types are guessed
_ROW_TYPES, _SUMMARY_TYPES = (dict(columns) for columns in _vipro.sweep_columns())


def _column(name: str, texts: list[str], varied: bool, types: Mapping[str, str]) -> tuple[np.dtype, list]:
    """One CSV column as numpy values: steps and counts -1 and numbers NaN where empty, a boolean
    that may be empty None there (expected, when the scene expects nothing)."""
    kind = None if varied else types.get(name)
    if kind == "boolean":
        return np.dtype("?"), [t == "true" for t in texts]
    if kind == "boolean or empty":
        return np.dtype("O"), [None if t == "" else t == "true" for t in texts]
    if kind == "text":
        return np.dtype(f"U{max([1] + [len(t) for t in texts])}"), texts
    if kind in ("step", "integer"):
        return np.dtype("<i8"), [-1 if t == "" else int(t) for t in texts]
    if kind == "number":
        return np.dtype("<f8"), [math.nan if t == "" else float(t) for t in texts]
    try:
        if varied and all(t.lstrip("-").isdigit() for t in texts):
            return np.dtype("<i8"), [int(t) for t in texts]
        return np.dtype("<f8"), [math.nan if t == "" else float(t) for t in texts]
    except ValueError:  # a varied key with words (gain.mode = constant, adaptive)
        return np.dtype(f"U{max([1] + [len(t) for t in texts])}"), texts


def _csv_records(text: str, varied: set[str], types: Mapping[str, str]) -> np.ndarray:
    import csv
    import io
    rows = list(csv.reader(io.StringIO(text)))
    header, body = rows[0], rows[1:]
    columns = [_column(name, [r[i] for r in body], name in varied, types) for i, name in enumerate(header)]
    out = np.empty(len(body), dtype=[(name, dt) for name, (dt, _) in zip(header, columns)])
    for name, (_, values) in zip(header, columns):
        out[name] = values
    return out


class SweepResult(NamedTuple):
    """vipro.sweep's result: `rows`, one per run (the sweep CSV's columns), and `summary`, one per
    group of the non-seed keys (the summary CSV's columns)."""
    rows: np.ndarray
    summary: np.ndarray


def _vary_list(key: str, values: Iterable[Any]) -> str:
    """KEY=a,b,c for the sweep's plan; words go bare (a bare word is a string, as on the command line).
    A range goes as the engine's range, LO:HI or LO:HI:step=S: its values are made on demand, and a
    range of seeds is validated at its ends, not value by value."""
    if (isinstance(values, range) and len(values) > 1 and values.step > 0 and len(values) <= 10**7
            and max(abs(values.start), abs(values[-1])) < 2**53):  # the engine reads the ends as doubles
        last = values[-1]
        return f"{key}={values.start}:{last}" if values.step == 1 else f"{key}={values.start}:{last}:step={values.step}"
    if isinstance(values, (str, bytes)):
        raise ValueError(f"sweep: vary[{key!r}] is the text {values!r}; give a list of values ([{values!r}] for one)")
    too_many = (f"sweep: {key} has more than 10^7 values (a sweep's range holds at most 10^7; "
                "10^8 runs in all)")
    if hasattr(values, "__len__") and len(values) > 10**7:
        raise ValueError(too_many)
    items = []
    for v in values:
        if len(items) == 10**7:  # a generator without end, or 10^8 values as strings: gigabytes before any run
            raise ValueError(too_many)
        text = v if isinstance(v, str) else _toml_value(v)
        if "," in text:
            raise ValueError(f"sweep: the value {v!r} of {key} has a comma, which a sweep's list cannot hold")
        items.append(text)
    if not items:
        raise ValueError(f"sweep: {key} has no values")
    return f"{key}={','.join(items)}"


def _reloadable(scene: Scene | str | os.PathLike | None, command: str) -> tuple[str, list[str]]:
    """The source that loads `scene` again and the overrides it was loaded with: without them a
    Scene from vipro.load(name=..., network=...) would be swept or analysed as its bare file (or
    as the built-in default, named ring6-d50-adaptive)."""
    if not isinstance(scene, _vipro.Scene):
        if isinstance(scene, str) and ("\n" in scene or "=" in scene) and not os.path.exists(scene):  # TOML text
            raise ValueError(f"{command}: give the scene as a file (TOML text cannot be loaded again with other values)")
        if scene is not None and not isinstance(scene, (str, os.PathLike)):
            raise TypeError(f"{command}: expected a Scene, a scene file's path or None, got {type(scene).__name__}")
        return ("<default>" if scene is None else os.fspath(scene)), []
    if scene.source.startswith("<") and scene.source != "<default>":
        raise ValueError(f"{command}: give the scene as a file (a Scene from a dict or text cannot be loaded again "
                         "with other values)")
    return scene.file or scene.source, list(scene.overrides)  # the file even after a chdir


def sweep(scene: Scene | str | os.PathLike | None, vary: Mapping[str, Iterable[Any]], jobs: int | None = None,
          **overrides: Any) -> SweepResult:
    """Runs every combination of the values in `vary` (dotted keys, as overrides; the last varies
    fastest) with `vipro sweep`'s engine and returns SweepResult(rows, summary): structured arrays
    with the columns of the sweep CSV and of its summary, the values as the command line writes
    them (steps -1 and numbers NaN where the CSV is empty; expected None when the scene expects
    nothing). jobs: threads, 1 to 4096 (default: the cores); the GIL is released while they run.
    Ctrl-C stops the runs in progress within a step, starts no more, and raises KeyboardInterrupt
    once they have stopped.

    `scene` is a file, a Scene loaded from one, or None for the built-in default. The scene's
    physics is kept (vipro sweep turns it off unless --with-physics: pass physics={"enabled":
    False} for the same). Varying `seed` redraws x(0) and, without network.graph_seed and
    network.link_seed, the random graph and the links' draws too.
    """
    if jobs is not None and (isinstance(jobs, bool) or not isinstance(jobs, (int, np.integer)) or not 1 <= jobs <= 4096):
        raise ValueError(f"sweep: jobs = {jobs!r}: expected a whole number of threads from 1 to 4096 (or None: the cores)")
    source, loaded_with = _reloadable(scene, "sweep")
    # nothing is rendered or written, as in vipro sweep: the scene's output estimates do not apply
    sets = loaded_with + ["render.enabled=false", "output.states=false", "output.robots=false"] + _flatten(overrides)
    plan = [_vary_list(k, vals) for k, vals in vary.items()]
    # the engine runs the pool in this thread and checks for Ctrl-C while it waits: it returns or
    # raises only once every run has stopped
    threads = int(jobs) if jobs is not None else min(os.cpu_count() or 1, 4096)
    csv_text, summary_text = _vipro.sweep_csv(source, sets, plan, threads, _vipro.StopToken())
    varied = set(vary)
    return SweepResult(_csv_records(csv_text, varied, _ROW_TYPES), _csv_records(summary_text, varied, _SUMMARY_TYPES))


def analyze(scene: Scene | str | os.PathLike, **overrides: Any) -> dict:
    """`vipro analyze --json`'s report as a dict: the Laplacian, the stability limit, the predicted
    and the measured convergence, and what the linear analysis ignores."""
    source, loaded_with = _reloadable(scene, "analyze")
    return json.loads(_vipro.analyze_json(source, loaded_with + _flatten(overrides)))
