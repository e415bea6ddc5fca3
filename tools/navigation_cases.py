#!/usr/bin/env python3
"""Issue 31's navigation cases, set up with Simulation.place_robot / hold_target
(docs/robots-measured.md has the tables these rows go in). Each robot drives to its held goal with
`navigate`; the driver steps one period at a time and records when every robot is within 0.01 m
of its goal, the closest two centres came (period by period), Box2D's robot-robot and wall
contacts and the CPU seconds per simulated second (the driver's own pairwise check included).

    PYTHONPATH=build/release/python python3 tools/navigation_cases.py circle 128 goal
    PYTHONPATH=build/release/python python3 tools/navigation_cases.py circle 64 x
    PYTHONPATH=build/release/python python3 tools/navigation_cases.py doorway 1,2,3 0.001
    PYTHONPATH=build/release/python python3 tools/navigation_cases.py grid 500 0.4

circle N goal|x: N robots on a circle at RVO2's spacing (3.35 footprint radii of arc between
neighbours), facing their goals or +x, swapping to the antipodes. doorway / corridor /
intersection SEEDS [WHEEL_NOISE]: 8 vs 8 through doorway.toml's 0.7 m door; 4 vs 4 through a
1 m x 4 m corridor; 3 robots from each arm of a crossing of two 1 m corridors, straight across.
grid N SPACING [SECONDS]: N robots on a square grid SPACING m apart (ceil(sqrt N) columns, filled row
by row), facing +x, each driving to its cell's mirror image through the grid's centre, so that the
whole crowd crosses in the middle; run for SECONDS (120) and report how many arrived.
"""
import math
import sys
import time

import numpy as np

import vipro

FOOTPRINT = 0.155  # m: the default chassis' reach (0.125) plus safety_margin (0.03)
PERIOD = 0.05      # s: [physics] period's default


def scene_text(n, width, height, seed=1, obstacles="", noise=0.0):
    values = ", ".join("[0.0, 0.0]" for _ in range(n))
    sensing = f"[sensing]\nwheel_noise = {noise}\n" if noise else ""
    return f"""name = "case"
seed = {seed}
steps = 100000
[network]
agents = {n}
dimensions = 2
delay = 1
[initial]
values = [{values}]
[gain]
mode = "constant"
value = 0.001
[physics]
arena_width = {width}
arena_height = {height}
[robots]
controller = "navigate"
formation = "none"
{sensing}{obstacles}"""


def polyline(points):
    return f'[[obstacle]]\nshape = "polyline"\npoints = {points}\n'


def box(cx, cy, w, h):
    return f'[[obstacle]]\nshape = "box"\ncenter = [{cx}, {cy}]\nsize = [{w}, {h}]\n'


def circle(n, facing):
    radius = n * 3.35 * FOOTPRINT / (2 * math.pi)
    starts, goals = [], []
    for i in range(n):
        a = 2 * math.pi * i / n
        x, y = radius * math.cos(a), radius * math.sin(a)
        starts.append((x, y, 0.0 if facing == "x" else a + math.pi))
        goals.append((-x, -y))
    return scene_text(n, 2 * radius + 2, 2 * radius + 2), starts, goals


def two_groups(columns, rows):
    starts, goals = [], []
    for side in (-1, 1):  # west group first (robots 0..), facing east; east group facing west
        for x in columns:
            for y in rows:
                starts.append((side * x, y, 0.0 if side < 0 else math.pi))
                goals.append((-side * x, y))
    return starts, goals


def doorway(seed, noise):
    door = polyline([[0.0, -1.6], [0.0, -0.35]]) + polyline([[0.0, 0.35], [0.0, 1.6]])
    return (scene_text(16, 6.4, 3.2, seed, door, noise),) + two_groups((2.4, 1.8), (-0.9, -0.3, 0.3, 0.9))


def corridor(seed, noise):
    walls = box(0.0, 1.05, 4.0, 1.1) + box(0.0, -1.05, 4.0, 1.1)
    return (scene_text(8, 7.6, 3.2, seed, walls, noise),) + two_groups((2.6, 3.2), (-0.3, 0.3))


def intersection(seed, noise):
    walls = "".join(box(cx, cy, 2.5, 2.5) for cx in (-1.75, 1.75) for cy in (-1.75, 1.75))
    starts, goals = [], []
    for k in range(4):
        c, s = math.cos(k * math.pi / 2), math.sin(k * math.pi / 2)
        for d, off in ((2.0, -0.25), (2.0, 0.25), (2.6, 0.0)):
            starts.append((-d * c - off * s, -d * s + off * c, k * math.pi / 2))
            goals.append((d * c - off * s, d * s + off * c))
    return scene_text(12, 6.0, 6.0, seed, walls, noise), starts, goals


def grid(n, spacing):
    columns = math.ceil(math.sqrt(n))
    rows = math.ceil(n / columns)
    cx, cy = (columns - 1) * spacing / 2, (rows - 1) * spacing / 2
    starts, goals = [], []
    for i in range(n):
        x, y = (i % columns) * spacing - cx, (i // columns) * spacing - cy
        starts.append((x, y, 0.0))
        goals.append((-x, -y))
    return scene_text(n, 2 * cx + 2, 2 * cy + 2), starts, goals


def run(case, limit_s):
    text, starts, goals = case
    sim = vipro.Simulation(vipro.load(text))
    for i, (x, y, theta) in enumerate(starts):
        sim.place_robot(i, x, y, theta=theta)
        sim.hold_target(i, goals[i])
    goal = np.array(goals)
    closest, arrival, k = math.inf, None, 0
    began = time.process_time()
    while k * PERIOD < limit_s and arrival is None:
        sim.step(1)
        k += 1
        r = sim.robots
        p = np.stack([np.asarray(r["x"], float), np.asarray(r["y"], float)], 1)
        d = np.sqrt(((p[:, None, :] - p[None, :, :]) ** 2).sum(-1))
        np.fill_diagonal(d, np.inf)
        closest = min(closest, float(d.min()))
        miss = np.hypot(*(p - goal).T)
        if np.all(miss < 0.01):
            arrival = round(k * PERIOD, 2)
    physics = sim.metrics()["physics"]
    return dict(arrival_s=arrival, arrived=f"{int(np.sum(miss < 0.01))}/{len(goals)}", closest_m=round(closest, 4),
                robot_contacts=physics["robot_collisions"], wall_contacts=physics["wall_collisions"],
                cpu_per_sim_s=round((time.process_time() - began) / (k * PERIOD), 4))


def main(argv):
    if argv[0] == "circle":
        print("circle", argv[1], argv[2], run(circle(int(argv[1]), argv[2]), 200.0))
        return
    if argv[0] == "grid":
        limit = float(argv[3]) if len(argv) > 3 else 120.0
        print("grid", argv[1], argv[2], run(grid(int(argv[1]), float(argv[2])), limit), flush=True)
        return
    make = {"doorway": doorway, "corridor": corridor, "intersection": intersection}[argv[0]]
    noise = float(argv[2]) if len(argv) > 2 else 0.0
    for seed in (int(s) for s in argv[1].split(",")):
        print(argv[0], "seed", seed, "wheel_noise", noise, run(make(seed, noise), 400.0), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
