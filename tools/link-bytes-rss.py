#!/usr/bin/env python3
"""What a link costs in peak RSS, per exchange kind: the measurement behind src/scene/link_bytes.cpp.

Each kind runs twice at the same agents with few and with many links (a random graph's p, a disk's
radio range): (RSS difference) / (link difference) is the bytes a link takes, whatever the agents
cost. docs/limits.md ("What a link costs") holds these numbers beside the estimate memory_limit_gib
uses (link_bytes.cpp); rerun this after changing an exchange's arrays. A measurement, not a test.

  tools/link-bytes-rss.py build/release/vipro          # every kind (a few minutes on a loaded machine)
  tools/link-bytes-rss.py build/release/vipro disk     # the kinds whose name contains "disk"
"""
import json
import os
import re
import subprocess
import sys
import tempfile

FIXED = """name = "link-bytes-fixed"
seed = 41
steps = 30
[network]
agents = 20000
topology = "random"
p = 0.0025
delay = 3
loss = 0.1
[gain]
mode = "constant"
value = 0.001
[physics]
enabled = false
[output]
every = 10
states = false
"""

DISK = """name = "link-bytes-disk"
seed = 41
steps = 30
[network]
agents = 20000
topology = "disk"
dimensions = 2
delay = 2
[network.radio]
range = 10.0
[initial]
low = -100.0
high = 100.0
[gain]
mode = "constant"
value = 0.00001
[physics]
enabled = false
[output]
every = 10
states = false
"""

# name, scene, the key that sets the links, its two values, further --set overrides
KINDS = [
    ("windowed (loss 0.1, d = 3)", FIXED, "network.p", (0.0025, 0.01), []),
    ("windowed, D = 2", FIXED, "network.p", (0.0025, 0.01), ["network.dimensions=2"]),
    ("general (jitter 0..10, d = 3)", FIXED, "network.p", (0.0025, 0.01),
     ["network.jitter=uniform", "network.jitter_max=10"]),
    ("disk, no jitter, neighbor", DISK, "network.radio.range", (10, 30), []),
    ("disk, no jitter, full", DISK, "network.radio.range", (10, 30), ["network.model=full"]),
    ("disk, jitter 0..3, neighbor", DISK, "network.radio.range", (10, 30),
     ["network.jitter=uniform", "network.jitter_max=3"]),
    ("disk, jitter 0..3, full", DISK, "network.radio.range", (10, 30),
     ["network.jitter=uniform", "network.jitter_max=3", "network.model=full"]),
]


def run(vipro, scene, sets, folder):
    """peak RSS in bytes and the most links held at once"""
    cmd = ["/usr/bin/time", "-f", "%M", vipro, "run", scene, "--no-render", "-q", "--out", folder]
    for s in sets:
        cmd += ["--set", s]
    done = subprocess.run(cmd, capture_output=True, text=True, check=True)
    rss = int(done.stderr.strip().splitlines()[-1]) * 1024
    network_csv = os.path.join(folder, "network.csv")
    if os.path.exists(network_csv):  # a disk: its links per measured step
        with open(network_csv) as f:
            rows = [line.split(",") for line in f.read().splitlines()[1:]]
        return rss, max(int(r[1]) for r in rows)
    with open(os.path.join(folder, "metrics.json")) as f:  # fixed links: every one sends each step
        m = json.load(f)
    return rss, m["network"]["messages"] // (m["steps_run"] + 1)


def main():
    vipro = sys.argv[1] if len(sys.argv) > 1 else "build/release/vipro"
    only = sys.argv[2] if len(sys.argv) > 2 else ""
    print(f"{'kind':34} {'links':>19} {'peak RSS MiB':>17} {'B a link':>9}")
    with tempfile.TemporaryDirectory() as tmp:
        for name, text, key, values, sets in KINDS:
            if only not in name:
                continue
            scene = os.path.join(tmp, re.sub(r"\W+", "-", name) + ".toml")
            with open(scene, "w") as f:
                f.write(text)
            points = [run(vipro, scene, sets + [f"{key}={v}"], os.path.join(tmp, f"out{i}"))
                      for i, v in enumerate(values)]
            (r0, e0), (r1, e1) = points
            print(f"{name:34} {e0:>9} {e1:>9} {r0 / 2**20:>8.1f} {r1 / 2**20:>8.1f} {(r1 - r0) / (e1 - e0):>9.1f}")


if __name__ == "__main__":
    main()
