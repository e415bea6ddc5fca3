"""Graph families drawn from fixed seeds, so that a new family is one line in FAMILIES."""
import networkx as nx
import numpy as np


def _connected(make, seed):
    for k in range(200):
        g = make(seed * 1000 + k)
        if nx.is_connected(g):
            return g
    raise RuntimeError("no connected draw")


def _directed(n, seed):
    """A ring of arcs i -> i+1 (strongly connected) and random extra arcs, weights 1."""
    rng = np.random.default_rng(seed)
    adj = np.zeros((n, n))
    for i in range(n):
        adj[(i + 1) % n, i] = 1.0  # agent i+1 hears i
    extra = rng.random((n, n)) < 0.2
    np.fill_diagonal(extra, False)
    adj[extra] = 1.0
    return adj


def _adjacency(g):
    return nx.to_numpy_array(g, nodelist=sorted(g.nodes()))


FAMILIES = {
    "erdos-renyi": lambda s, r: _adjacency(_connected(lambda k: nx.gnp_random_graph(int(r.integers(6, 13)), 0.4, seed=k), s)),
    "geometric": lambda s, r: _adjacency(_connected(lambda k: nx.random_geometric_graph(int(r.integers(6, 13)), 0.5, seed=k), s)),
    "barbell": lambda s, r: _adjacency(nx.barbell_graph(int(r.integers(3, 6)), int(r.integers(0, 3)))),
    "star": lambda s, r: _adjacency(nx.star_graph(int(r.integers(3, 11)))),
    "wheel": lambda s, r: _adjacency(nx.wheel_graph(int(r.integers(5, 12)))),
    "grid": lambda s, r: _adjacency(nx.convert_node_labels_to_integers(nx.grid_2d_graph(int(r.integers(2, 5)), int(r.integers(2, 5))))),
    "directed": lambda s, r: _directed(int(r.integers(5, 11)), s),
}


def draw(family, seed):
    """(adjacency, delay, model) of one case."""
    r = np.random.default_rng([hash_of(family), seed])
    adj = FAMILIES[family](seed, r)
    d = int(r.integers(0, 9))
    model = "neighbor" if seed % 2 == 0 else "full"
    return adj, d, model


def hash_of(name):
    return sum((i + 1) * ord(c) for i, c in enumerate(name))
