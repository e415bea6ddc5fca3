"""The load's verdict on [[robot]] goals (reachable by the navigator or refused) against an
independent one: the planner's inflated grid rebuilt here from its definition (plan_grid.hpp: a
cell is blocked when its centre lies closer than the clearance to an obstacle or the arena's wall),
its free cells labelled with scipy.ndimage.label (4-connected: plan()'s diagonal steps need both
side cells free) and the straight line of sight plan() tries first. vipro exposes no grid (only a
debug path could): the grid's definition is the contract, so it is recomputed, not read."""
import math

import numpy as np
import pytest
from scipy import ndimage

import vipro

RES, RADIUS, MARGIN = 0.05, 0.1, 0.05  # a disc chassis: reach 0.1 m, planner clearance 0.15 m
CLEARANCE = RADIUS + MARGIN
ARENA = (-2.0, -1.0, 2.0, 1.0)  # the fixed 4 x 2 m arena, centred on the obstacles' bounds (0, 0)


def walls(gap: float):
    """Segments: a wall at x = 0 with a gap of `gap` m round y = 0.013 (off the cells' symmetry, so
    that no cell centre is exactly `clearance` from a jamb), a closed pen at x 0.8 .. 1.4, y -0.6 ..
    0.2, and two rails at y = ±0.9 that fix the bounds the arena is centred on."""
    c = 0.013
    pen = [(0.8, -0.6), (1.4, -0.6), (1.4, 0.2), (0.8, 0.2), (0.8, -0.6)]
    return [[(0.0, -0.9), (0.0, c - gap / 2)], [(0.0, c + gap / 2), (0.0, 0.9)], pen,
            [(-1.9, 0.9), (1.9, 0.9)], [(-1.9, -0.9), (1.9, -0.9)]]


def scene_text(gap: float, goal) -> str:
    obstacles = "".join(f'[[obstacle]]\nshape = "polyline"\npoints = {[list(p) for p in line]}\n' for line in walls(gap))
    return (f"steps = 5\n[network]\nagents = 2\ntopology = \"path\"\ndimensions = 2\n"
            f"[physics]\narena_width = 4.0\narena_height = 2.0\n"
            f"[robots]\ncontroller = \"navigate\"\nshape = \"disc\"\nradius = {RADIUS}\nsafety_margin = {MARGIN}\n"
            f"plan_resolution = {RES}\n{obstacles}"
            f"[[robot]]\nstart = [-1.51, 0.31]\ngoal = [{goal[0]}, {goal[1]}]\n[[robot]]\nstart = [-1.51, -0.51]\n")


def segment_distance(px, py, a, b):
    (ax, ay), (bx, by) = a, b
    dx, dy = bx - ax, by - ay
    t = np.clip(((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy), 0.0, 1.0)
    return np.hypot(px - (ax + t * dx), py - (ay + t * dy))


def blocked_grid(gap: float):
    min_x, min_y, max_x, max_y = ARENA
    cols, rows = math.ceil((max_x - min_x) / RES), math.ceil((max_y - min_y) / RES)
    px = min_x + (np.arange(cols) + 0.5) * RES
    py = min_y + (np.arange(rows) + 0.5) * RES
    px, py = np.meshgrid(px, py)  # [row, column], rows from the bottom
    near = np.minimum.reduce([px - min_x, max_x - px, py - min_y, max_y - py]) < CLEARANCE
    for line in walls(gap):
        for a, b in zip(line, line[1:]):
            near |= segment_distance(px, py, a, b) < CLEARANCE
    return near


def cell(p):
    return int(math.floor((p[1] - ARENA[1]) / RES)), int(math.floor((p[0] - ARENA[0]) / RES))


def in_sight(blocked, a, b):  # plan_grid.cpp's visible(): a sample every half cell
    n = math.ceil(math.hypot(b[0] - a[0], b[1] - a[1]) / (0.5 * RES))
    for k in range(n + 1):
        t = k / n if n else 0.0
        r, c = cell((a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])))
        if not (0 <= r < blocked.shape[0] and 0 <= c < blocked.shape[1]) or blocked[r, c]:
            return False
    return True


def vipro_reaches(gap: float, goal) -> bool:
    try:
        vipro.load(scene_text(gap, goal))
    except vipro.SceneError as e:
        assert "no path from its start" in e.message, e.message
        return False
    return True


@pytest.mark.parametrize("gap", [0.24, 0.3, 0.34, 0.36, 0.4, 0.5])
def test_the_load_refuses_exactly_the_goals_the_inflated_grid_does_not_connect(gap):
    blocked = blocked_grid(gap)
    labels, _ = ndimage.label(~blocked)  # scipy's default structure in 2-D: the 4-neighbours
    start = (-1.51, 0.31)
    verdicts = []
    for gx in np.arange(-1.73, 1.8, 0.31):
        for gy in np.arange(-0.67, 0.7, 0.23):
            goal = (round(float(gx), 3), round(float(gy), 3))
            r, c = cell(goal)
            if blocked[r, c]:  # plan() would move it to its nearest free cell: not modelled here
                continue
            expected = in_sight(blocked, start, goal) or labels[cell(start)] == labels[r, c]
            assert vipro_reaches(gap, goal) == expected, (gap, goal)
            verdicts.append(expected)
    # every gap: goals in the pen are refused, goals on the start's side accepted
    assert any(verdicts) and not all(verdicts)
    # whether the far side is reached turns on the gap: 2 x 0.15 m and the cells' centres
    far = (1.67, -0.67)
    assert vipro_reaches(gap, far) == (labels[cell(start)] == labels[cell(far)])


def test_the_gap_the_grid_needs_lies_between_the_chassis_and_twice_the_clearance():
    far = (1.67, 0.63)
    assert not vipro_reaches(0.24, far) and not vipro_reaches(0.3, far)
    assert vipro_reaches(0.4, far) and vipro_reaches(0.5, far)


@pytest.mark.parametrize("gap", [0.3, 0.34])
def test_the_run_s_planner_agrees_a_target_held_past_the_gap_fails_to_plan_exactly_when_the_load_refuses(gap):
    # robot 1 tracks the consensus (no goals, so the load checks none for it); held at run time on
    # the target the load judges as robot 0's goal, its plans fail exactly when that goal is refused
    far = (1.67, 0.63)
    sim = vipro.Simulation(vipro.load(scene_text(gap, (-1.0, 0.31))))
    sim.hold_target(1, far)
    sim.step(10)
    navigation = sim.metrics()["physics"]["navigation"]
    assert navigation["plans"] >= 2
    assert (navigation["failed_plans"] == 0) == vipro_reaches(gap, far)
