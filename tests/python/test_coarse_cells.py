"""A 5000 m arena's goals against an independent verdict: the planner's inflated grid rebuilt here at
the fine resolution asked for (plan_grid.hpp: a cell is blocked when its centre lies closer than the
clearance to a wall), over a window round the obstacles of our own choosing, its free cells labelled
with scipy.ndimage.label (4-connected: plan()'s diagonal steps need both side cells free). Beyond
the obstacles the arena is open, so the window's outer ring of free cells is the open arena, where
the robot starts.

With the obstacles close together vipro plans on those fine cells too (over their bounds only), so
its verdict is the reference's; with one obstacle 3400 m away the cells coarsen to 1.6 m and are
blocked conservatively: a goal vipro accepts must still be one the fine grid reaches (nothing
vanishes), while a door the chassis passes may be shut (the message says so)."""
import math

import numpy as np
import pytest
from scipy import ndimage

import vipro

RES, RADIUS, MARGIN = 0.05, 0.1, 0.05  # a disc chassis: reach 0.1 m, planner clearance 0.15 m
CLEARANCE = RADIUS + MARGIN
START = (-60.0, 0.0)
WINDOW = (-18.0, -18.0, 44.0, 18.0)  # the reference's cells: the obstacles near (0, 0) and a ring of open floor


def square(cx, cy, h, door=0.0):
    """A closed square of segments round (cx, cy), half-side h, a door of `door` m in its east side."""
    x0, x1, y0, y1 = cx - h, cx + h, cy - h, cy + h
    lines = [[(x1, y0), (x0, y0), (x0, y1), (x1, y1)]]
    if door > 0.0:
        return lines + [[(x1, y0), (x1, cy - door / 2)], [(x1, cy + door / 2), (x1, y1)]]
    return lines + [[(x1, y0), (x1, y1)]]


def walls(door):
    """a closed 2 x 2 m pen at (40.013, 0.007) and a 30 x 30 m room round (0.013, 0.007) with a door
    (off the cells' symmetry, so that no cell centre is exactly the clearance from a wall)"""
    return square(40.013, 0.007, 1.0) + square(0.013, 0.007, 15.0, door)


def scene_text(door, goal, far: bool) -> str:
    lines = walls(door)
    obstacles = "".join(f'[[obstacle]]\nshape = "polyline"\npoints = {[list(p) for p in line]}\n' for line in lines)
    if far:  # one more obstacle, 3400 m from the rest: the obstacles' region no longer fits fine cells
        obstacles += '[[obstacle]]\nshape = "circle"\ncenter = [2400.0, 2400.0]\nradius = 1.0\n'
    return (f"steps = 5\n[network]\nagents = 2\ntopology = \"path\"\ndimensions = 2\n"
            f"[physics]\narena_width = 5000.0\narena_height = 5000.0\n"
            f"[robots]\ncontroller = \"navigate\"\nshape = \"disc\"\nradius = {RADIUS}\nsafety_margin = {MARGIN}\n"
            f"plan_resolution = {RES}\n{obstacles}"
            f"[[robot]]\nstart = {list(START)}\ngoal = [{goal[0]}, {goal[1]}]\n[[robot]]\nstart = [-60.0, -5.0]\n")


def segment_distance(px, py, a, b):
    (ax, ay), (bx, by) = a, b
    dx, dy = bx - ax, by - ay
    t = np.clip(((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy), 0.0, 1.0)
    return np.hypot(px - (ax + t * dx), py - (ay + t * dy))


def wall_distance(px, py, door):
    d = np.full(np.shape(px), np.inf)
    for line in walls(door):
        for a, b in zip(line, line[1:]):
            d = np.minimum(d, segment_distance(px, py, a, b))
    return d


def reference(door):
    """(labels, outside label, cell of a point) of the fine grid over the window"""
    min_x, min_y, max_x, max_y = WINDOW
    cols, rows = math.ceil((max_x - min_x) / RES), math.ceil((max_y - min_y) / RES)
    px, py = np.meshgrid(min_x + (np.arange(cols) + 0.5) * RES, min_y + (np.arange(rows) + 0.5) * RES)
    labels, _ = ndimage.label(wall_distance(px, py, door) >= CLEARANCE)  # default structure: 4-neighbours
    outside = labels[0, 0]
    assert outside > 0 and (labels[0, :] == outside).all() and (labels[:, -1] == outside).all()  # an open ring

    def cell(p):
        return int(math.floor((p[1] - min_y) / RES)), int(math.floor((p[0] - min_x) / RES))

    return labels, outside, cell


def goals():
    """a lattice over the room, the pen and the floor between, off the walls by twice the clearance
    (nearer, the load judges a goal by its nearest free cell, or refuses it as touching a wall)"""
    out = []
    for gx in np.arange(-14.1, 43.0, 8.37):
        for gy in np.arange(-14.3, 14.5, 6.9):
            out.append((round(float(gx), 3), round(float(gy), 3)))
    out += [(40.3, 0.2), (39.6, -0.5), (40.6, 0.7)]  # in the pen
    return [g for g in out if wall_distance(np.array(g[0]), np.array(g[1]), 0.0) > 2 * CLEARANCE]


def verdict(door, goal, far):
    """True: accepted; else the load's message (which must be a "no path" one)"""
    try:
        vipro.load(scene_text(door, goal, far))
    except vipro.SceneError as e:
        assert "no path from its start" in e.message, e.message
        return e.message
    return True


@pytest.mark.parametrize("door", [1.0, 0.0])
def test_fine_cells_over_the_obstacles_give_the_reference_s_verdict(door):
    labels, outside, cell = reference(door)
    expected = {g: labels[cell(g)] == outside for g in goals()}
    assert any(expected.values()) and not all(expected.values())
    for g, reached in expected.items():
        assert (verdict(door, g, far=False) is True) == reached, (door, g)
    pen = verdict(door, (40.3, 0.2), far=False)
    assert "the goal is enclosed by walls / obstacles" in pen and "0.05 m" in pen


def test_coarse_cells_accept_only_goals_the_fine_grid_reaches_and_say_what_they_shut():
    labels, outside, cell = reference(12.0)
    some = goals()[::3] + [(40.3, 0.2), (0.013, 0.007)]
    accepted = 0
    for g in some:
        v = verdict(12.0, g, far=True)
        if v is True:
            accepted += 1
            assert labels[cell(g)] == outside, g  # nothing vanishes: an accepted goal is truly reachable
    assert accepted >= len(some) // 2
    pen = verdict(12.0, (40.3, 0.2), far=True)
    assert pen is not True and "the goal lies in a blocked cell of the planner's 1.6 m cells" in pen
    # a 1 m door: the chassis passes it and the fine grid reaches the room, but 1.6 m cells shut it
    labels, outside, cell = reference(1.0)
    assert labels[cell((0.013, 0.007))] == outside
    shut = verdict(1.0, (0.013, 0.007), far=True)
    assert shut is not True and "a gap narrower than about 4.163 m is shut" in shut


@pytest.mark.parametrize("target, fails", [((40.3, 0.2), True), ((0.013, 0.007), False)])
def test_the_run_s_planner_sees_the_pen_and_passes_the_door(target, fails):
    # robot 1 tracks the consensus (no goals: the load checks none); held in the pen its plans fail
    # (on coarse cells they went straight through the wall), held in the room through the 1 m door they succeed
    sim = vipro.Simulation(vipro.load(scene_text(1.0, (-50.0, 0.0), far=False)))
    sim.hold_target(1, target)
    sim.step(10)
    navigation = sim.metrics()["physics"]["navigation"]
    assert navigation["plans"] >= 2
    assert (navigation["failed_plans"] > 0) == fails
