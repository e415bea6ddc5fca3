"""The robots' chassis clearance, computed here from robots.csv with numpy and checked against
vipro's own min_robot_distance / min_robot_clearance and Box2D's contact count (metrics.json).

The chassis is the default box (docs/robots.md: length 0.20 m along the heading, width 0.15 m), so
each row's exact distance between two robots is the distance between two rectangles: zero when
they overlap (a separating-axis test on the four edge normals finds no gap), otherwise the least
distance from a corner of one to an edge of the other. Box2D gives each polygon a 1 cm skin, so two
boxes touch (a contact begins) once that distance is under 2 cm.

Rows are once a period and a touch can begin and end between two of them, so the rows decide one
way only: a row closer than the skins means Box2D counted a contact; a run Box2D counted none in has
every row at least the skins apart. (The reverse, contacts with every row clear, is possible and
not asserted.) The crowd is small and short: 16 robots on a 4 x 4 grid 0.35 m apart, each driving
to its cell's mirror image through the centre, with `navigate` (no contact expected) and with
`direct`, which drives straight through the others and must show both a touching row and contacts.
"""
import csv
import json
import math

import numpy as np
import pytest

import vipro

HALF_LENGTH, HALF_WIDTH = 0.10, 0.075
SKINS = 0.02  # m: Box2D's two 1 cm polygon skins
FLOAT32 = 1e-5  # m: the poses are Box2D's float32 (about 1e-7 m at 1 m; wide margin)


def crowd(controller: str, spacing: float = 0.35, side: int = 4, seconds: float = 8.0) -> str:
    tables = []
    for i in range(side * side):
        x, y = (i % side - (side - 1) / 2) * spacing, (i // side - (side - 1) / 2) * spacing
        tables.append(f"[[robot]]\nstart = [{x:.6f}, {y:.6f}]\ngoal = [{-x:.6f}, {-y:.6f}]\n")
    return (f'name = "crowd"\nsteps = {round(seconds / 0.05)}\n[network]\nagents = {side * side}\ntopology = "ring"\n'
            f'dimensions = 2\ndelay = 0\n[physics]\narena_width = 4.0\narena_height = 4.0\n'
            f'[robots]\ncontroller = "{controller}"\nformation = "none"\n[render]\nenabled = false\n' + "".join(tables))


def corners(x, y, theta):
    """(rows, robots, 4, 2): the chassis' corners, counter-clockwise"""
    c, s = np.cos(theta), np.sin(theta)
    out = [np.stack([x + u * c - v * s, y + u * s + v * c], -1)
           for u, v in ((HALF_LENGTH, HALF_WIDTH), (-HALF_LENGTH, HALF_WIDTH), (-HALF_LENGTH, -HALF_WIDTH), (HALF_LENGTH, -HALF_WIDTH))]
    return np.stack(out, -2)


def point_segment(p, a, b):
    ab = b - a
    t = np.clip(((p - a) * ab).sum(-1) / (ab * ab).sum(-1), 0.0, 1.0)
    return np.linalg.norm(p - (a + t[..., None] * ab), axis=-1)


def rectangle_distance(ca, cb):
    """the exact distance between rectangles of corners ca, cb (..., 4, 2); 0 where they overlap"""
    apart = np.full(ca.shape[:-2], -np.inf)  # separating axes: the largest gap of the projections
    for box in (ca, cb):
        for e in (0, 1):
            n = box[..., e + 1, :] - box[..., e, :]
            n = n / np.linalg.norm(n, axis=-1, keepdims=True)
            pa, pb = (ca * n[..., None, :]).sum(-1), (cb * n[..., None, :]).sum(-1)
            apart = np.maximum(apart, np.maximum(pb.min(-1) - pa.max(-1), pa.min(-1) - pb.max(-1)))
    nearest = np.full(ca.shape[:-2], np.inf)
    for p, q in ((ca, cb), (cb, ca)):
        for v in range(4):
            for e in range(4):
                nearest = np.minimum(nearest, point_segment(p[..., v, :], q[..., e, :], q[..., (e + 1) % 4, :]))
    return np.where(apart < 0.0, 0.0, nearest)


def run(tmp_path, controller):
    out = tmp_path / controller
    vipro.run(vipro.load(crowd(controller)), out=out, render=False)
    with open(out / "robots.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    robots = 1 + max(int(r["robot"]) for r in rows)
    pose = {k: np.array([float(r[k]) for r in rows]).reshape(-1, robots) for k in ("x", "y", "theta")}
    return pose, json.loads((out / "metrics.json").read_text())["physics"]


def clearances(pose):
    """per row: the least centre distance and the least chassis distance over all pairs"""
    i, j = np.triu_indices(pose["x"].shape[1], 1)
    centre = np.hypot(pose["x"][:, i] - pose["x"][:, j], pose["y"][:, i] - pose["y"][:, j]).min(1)
    box = corners(pose["x"], pose["y"], pose["theta"])
    return centre, rectangle_distance(box[:, i], box[:, j]).min(1)


def test_rectangle_distance_against_known_layouts():
    # side by side 0.2 m apart: 0.05; nose to tail 0.3 m: 0.1; corner to corner at 45 degrees
    layouts = [((0, 0, 0), (0, 0.2, 0), 0.05), ((0, 0, 0), (0.3, 0, 0), 0.1), ((0, 0, 0), (0.05, 0.1, 0), 0.0),
               ((0, 0, 0), (0.3, 0.25, 0), math.hypot(0.1, 0.1))]
    for a, b, want in layouts:
        ca = corners(*(np.array([[v]]) for v in a))
        cb = corners(*(np.array([[v]]) for v in b))
        assert rectangle_distance(ca, cb)[0, 0] == pytest.approx(want, abs=1e-12)


@pytest.mark.parametrize("controller", ["navigate", "direct"])
def test_chassis_clearance_matches_the_metrics_and_the_contacts(tmp_path, controller):
    pose, physics = run(tmp_path, controller)
    centre, box = clearances(pose)
    diagonal = 2.0 * math.hypot(HALF_LENGTH, HALF_WIDTH)
    # vipro's centre metrics are the rows' (true poses, as robots.csv writes them)
    assert physics["min_robot_distance"] == pytest.approx(centre.min(), abs=FLOAT32)
    assert physics["min_robot_clearance"] == pytest.approx(centre.min() - diagonal, abs=FLOAT32)
    # the chassis are never nearer than their bounding discs allow
    assert box.min() >= physics["min_robot_clearance"] - FLOAT32
    touching_row = box.min() < SKINS - FLOAT32
    if touching_row:
        assert physics["robot_collisions"] > 0
    if physics["robot_collisions"] == 0:
        assert box.min() >= SKINS - FLOAT32
    if controller == "navigate":
        assert physics["robot_collisions"] == 0
        assert box.min() > SKINS
    else:  # the check can fail: robots driving through each other touch, in the rows and in Box2D
        assert touching_row and physics["robot_collisions"] > 0
