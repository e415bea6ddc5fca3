"""References for test_events.py, test_laws.py and test_robots.py, written from the equations of
docs/model.md with numpy and networkx; nothing here reads vipro's code. A case is drawn from a
fixed seed, so a new family of cases is one more line in a test file's table."""
import networkx as nx
import numpy as np

import vipro


def graph(kind, n, seed):
    """An undirected connected graph from networkx: 'ring', 'path', 'star', 'complete' or 'er'."""
    if kind == "ring":
        return nx.cycle_graph(n)
    if kind == "path":
        return nx.path_graph(n)
    if kind == "star":
        return nx.star_graph(n - 1)
    if kind == "complete":
        return nx.complete_graph(n)
    rng = np.random.default_rng(seed)
    while True:
        g = nx.gnp_random_graph(n, 0.3, seed=int(rng.integers(1 << 31)))
        if nx.is_connected(g):
            return g


def initial(n, seed, low=-5.0, high=5.0):
    return np.random.default_rng(seed).uniform(low, high, n)


def scene_text(g, x0, delay, gain, model="neighbor", steps=1000, extra="", physics=False):
    """A custom-topology scene of g's edges (both directions), x0 given, every row recorded."""
    edges = ", ".join(f"[{a}, {b}]" for a, b in g.edges())
    values = ", ".join(repr(float(v)) for v in x0)
    return (f'name = "validation"\nsteps = {steps}\n[network]\nagents = {g.number_of_nodes()}\n'
            f'topology = "custom"\nedges = [{edges}]\ndelay = {delay}\nmodel = "{model}"\n'
            f'[initial]\nvalues = [{values}]\n[gain]\nmode = "constant"\nvalue = {gain}\n'
            f'[output]\nevery = 1\n[physics]\nenabled = {"true" if physics else "false"}\n{extra}')


def run(text):
    return vipro.run(vipro.load(text))


def adjacency(g):
    n = g.number_of_nodes()
    a = np.zeros((n, n))
    for i, j in g.edges():
        a[i, j] = a[j, i] = 1.0
    return a


def settling_step(delta, tau):
    """The smallest k with δ(j) <= τ for every j >= k (None when the last δ is above τ)."""
    above = np.nonzero(~(delta <= tau))[0]
    if len(above) == 0:
        return 0
    last = above[-1]
    return None if last == len(delta) - 1 else int(last + 1)


def broadcasts(x, c0, c1, alpha):
    """Replays the trigger on recorded states x (K+1, N): who broadcasts at each step, and x̂(k).
    Everyone at k = 0; at k >= 1 agent i when |x_i(k) - x̂_i| > c0 + c1 exp(-α k)."""
    steps, n = x.shape
    sent = np.zeros((steps, n), dtype=bool)
    hat = np.empty_like(x)
    last = x[0].copy()
    sent[0] = True
    hat[0] = last
    for k in range(1, steps):
        fire = np.abs(x[k] - last) > c0 + c1 * np.exp(-alpha * k)
        last = np.where(fire, x[k], last)
        sent[k] = fire
        hat[k] = last
    return sent, hat
