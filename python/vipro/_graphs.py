"""vipro.load's graph=: a networkx graph, a numpy adjacency or a list of links as the network keys
of a custom topology, and the summary metrics.json records of it in their place (docs/python.md,
"Graphs in and out")."""
from __future__ import annotations

import hashlib
from typing import Any

import numpy as np


def _graph_overrides(graph: Any) -> dict[str, Any]:
    """vipro.load's graph=: a networkx Graph or DiGraph, an N x N numpy adjacency matrix, or a list of
    [from, to] / [from, to, weight] links, as the network keys of a custom topology."""
    if hasattr(graph, "is_directed") and hasattr(graph, "edges"):  # networkx, imported by whoever made it
        return _networkx_overrides(graph)
    if isinstance(graph, np.ndarray):
        if graph.ndim != 2 or graph.shape[0] != graph.shape[1]:
            raise ValueError(f"graph: a numpy array is an adjacency matrix, N x N; this one is {graph.shape}")
        return {"network.topology": "custom", "network.adjacency": graph}
    if isinstance(graph, (list, tuple)):
        if not graph:
            raise ValueError("graph: an empty list of links (a custom graph needs at least one, [from, to])")
        return {"network.topology": "custom", "network.edges": [list(e) for e in graph]}
    raise TypeError("graph: expected a networkx Graph or DiGraph, an N x N numpy adjacency matrix or a list of "
                    "[from, to] or [from, to, weight] links")


def _networkx_overrides(g: Any) -> dict[str, Any]:
    """A networkx graph as network keys: the nodes in sorted order are agents 0..N-1 (nodes 0..N-1
    stay themselves), an edge's `weight` attribute its weight (1 without), its `delay` attribute its
    delay in steps (every edge has one, or none does). An undirected graph's edge is both links."""
    if g.is_multigraph():
        raise ValueError("graph: a multigraph has parallel links, which vipro does not have; "
                         "give a Graph or a DiGraph")
    try:
        nodes = sorted(g.nodes)
    except TypeError as e:
        raise ValueError(f"graph: the nodes must sort (they become agents 0..N-1 in sorted order): {e}") from None
    index = {v: i for i, v in enumerate(nodes)}
    directed = bool(g.is_directed())
    edges, delays = [], []
    for u, v, data in g.edges(data=True):
        edges.append([index[u], index[v], float(data.get("weight", 1.0))])
        delays.append(data.get("delay"))
    keys: dict[str, Any] = {"network.topology": "custom", "network.agents": len(nodes),
                            "network.directed": directed, "network.edges": edges}
    given = [d for d in delays if d is not None]
    if given and len(given) != len(delays):
        raise ValueError(f"graph: {len(given)} of {len(delays)} edges have a delay attribute; give every edge one, "
                         "or none (then network.delay applies)")
    for d in given:
        if isinstance(d, bool) or not float(d).is_integer():
            raise ValueError(f"graph: delay {d!r}: expected a whole number of steps")
    if given and len(set(int(d) for d in given)) == 1:
        keys["network.delay"] = int(given[0])  # one delay for every link: the uniform-delay run
    elif given:  # per-link delays, each direction of an undirected edge alike
        links = []
        for (f, t, _), d in zip(edges, given):
            links.append({"from": f, "to": t, "delay": int(d)})
            if not directed:
                links.append({"from": t, "to": f, "delay": int(d)})
        keys["network.link"] = links
    return keys


# the keys graph= fills with one entry per link or per agent pair: summarised in metrics.json
_GRAPH_LISTS = ("network.edges", "network.adjacency", "network.link")


def _graph_links(graph: Any) -> tuple[str, int, list[tuple]]:
    """graph='s kind, its agents, and its links (from, to, weight[, delay]) as vipro builds them:
    an undirected networkx edge is two links, an adjacency's a_ij != 0 the link j -> i, a list's
    entries are taken as given."""
    if hasattr(graph, "is_directed") and hasattr(graph, "edges"):
        keys = _networkx_overrides(graph)
        delays = {(link["from"], link["to"]): link["delay"] for link in keys.get("network.link", [])}
        uniform = keys.get("network.delay")
        links = []
        for f, t, w in keys["network.edges"]:
            pairs = [(f, t)] if keys["network.directed"] else [(f, t), (t, f)]
            for a, b in pairs:
                d = delays.get((a, b), uniform)
                links.append((a, b, float(w)) if d is None else (a, b, float(w), int(d)))
        kind = "networkx " + type(graph).__name__
        return kind, keys["network.agents"], links
    if isinstance(graph, np.ndarray):
        _graph_overrides(graph)  # its checks
        rows, cols = np.nonzero(graph)
        return "adjacency", graph.shape[0], [(int(j), int(i), float(graph[i, j])) for i, j in zip(rows, cols)]
    entries = [list(e) for e in _graph_overrides(graph)["network.edges"]]
    links = [(int(e[0]), int(e[1]), float(e[2]) if len(e) > 2 else 1.0) for e in entries]
    return "list", 1 + max(max(f, t) for f, t, _ in links), links


def graph_summary(graph: Any) -> str:
    """What metrics.json's `overrides` records of vipro.load's graph= (any of its forms): its kind,
    agents, links, and the SHA-256 of its links sorted, one line `from,to,weight[,delay]` each
    (weight as Python's repr of the float; delay where the edges give one). The same graph gives
    the same summary however it was built; docs/python.md says how to get the graph back."""
    kind, agents, links = _graph_links(graph)
    text = "".join(",".join(repr(v) for v in link) + "\n" for link in sorted(links))
    digest = hashlib.sha256(text.encode()).hexdigest()
    return f"{kind}: {agents} agents, {len(links)} links, sha256 {digest}"
