"""The lifted matrix of docs/model.md built in numpy, and vipro driven on a custom graph.

Nothing here calls vipro's code except through its command line: the references are numpy's.
x(k+1) = B0 x(k) + Bd x(k-d), with, for a graph of adjacency A (row i: the weights agent i gives
its neighbours) and degrees D = diag(A 1):
    neighbor: B0 = I - a D, Bd = a A          full: B0 = I, Bd = -a (D - A)
(with d = 0 the two blocks add up). X(k) = [x(k); ...; x(k-d)], X(k+1) = M X(k).
"""
import json
import os
import subprocess

import numpy as np


def lifted(adj, a, d, model):
    n = adj.shape[0]
    deg = np.diag(adj.sum(axis=1))
    if model == "neighbor":
        b0, bd = np.eye(n) - a * deg, a * adj
    else:
        b0, bd = np.eye(n), -a * (deg - adj)
    m = np.zeros((n * (d + 1), n * (d + 1)))
    m[:n, :n] += b0
    m[:n, n * d:] += bd
    for s in range(1, d + 1):
        m[n * s:n * (s + 1), n * (s - 1):n * s] = np.eye(n)
    return m


def rho(adj, a, d, model):
    """The largest |z| over the eigenvalues whose eigenvector's first block (x(k)) is not a
    multiple of 1: the modes that show in δ = max x - min x."""
    n = adj.shape[0]
    z, v = np.linalg.eig(lifted(adj, a, d, model))
    best = 0.0
    for i in np.argsort(-np.abs(z)):
        head = v[:n, i]
        if np.linalg.norm(head - head.mean()) > 1e-6 * np.linalg.norm(v[:, i]):
            return float(abs(z[i]))
    return best


def critical(adj, d, model, start, step=1.01):
    """The smallest gain above `start` (ρ < 1 there) with ρ >= 1: up in steps of 1 %, then bisection."""
    lo = start
    if not rho(adj, lo, d, model) < 1.0:
        return None
    while True:
        hi = lo * step
        if rho(adj, hi, d, model) >= 1.0:
            break
        lo = hi
        if lo > 1e3 * start:
            return None
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if rho(adj, mid, d, model) < 1.0:
            lo = mid
        else:
            hi = mid
    return hi


def simulate(adj, a, d, model, x0, steps):
    """δ(k) of the update itself (history rule: x(m) = x(0) for m < 0)."""
    n = adj.shape[0]
    deg = adj.sum(axis=1)
    hist = [np.array(x0, dtype=float)] * (d + 1)  # hist[-1] is x(k), hist[0] x(k-d)
    out = [float(np.ptp(hist[-1]))]
    for _ in range(steps):
        x, xd = hist[-1], hist[0]
        if model == "neighbor":
            nxt = x + a * (adj @ xd - deg * x)
        else:
            nxt = x - a * (deg * xd - adj @ xd)
        hist = hist[1:] + [nxt]
        out.append(float(np.ptp(nxt)))
    return np.array(out)


def scene(adj, d, model, gain, x0, steps, directed=False, name="validation"):
    rows = ",\n".join("  [" + ", ".join(repr(float(w)) for w in row) + "]" for row in adj)
    return (f'name = "{name}"\nsteps = {steps}\n\n[network]\ntopology = "custom"\nmodel = "{model}"\n'
            f'delay = {d}\ndirected = {"true" if directed else "false"}\nadjacency = [\n{rows},\n]\n\n'
            f'[initial]\nvalues = [{", ".join(repr(float(v)) for v in x0)}]\n\n'
            f'[gain]\nmode = "constant"\nvalue = {gain!r}\n\n[physics]\nenabled = false\n\n[render]\nenabled = false\n')


def analyze(tmp_path, text, extra=()):
    path = tmp_path / "scene.toml"
    path.write_text(text)
    exe = os.environ.get("VIPRO_EXE", "vipro")
    out = subprocess.run([exe, "analyze", "--json", str(path), *extra], capture_output=True, text=True,
                         timeout=600)
    assert out.returncode in (0, 1), out.stderr
    return json.loads(out.stdout)
