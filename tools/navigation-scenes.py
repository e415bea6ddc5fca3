#!/usr/bin/env python3
"""Writes the benchmark scenes of scenes/navigation/ made of [[robot]] tables: the antipodal
circles at RVO2's spacing (van den Berg et al.'s Circle example: neighbours 3.35 footprint radii
apart), counterflow through a door, a corridor crossing and a four-way intersection. Run from the repository's root: tools/navigation-scenes.py"""
import math
from pathlib import Path

FOOTPRINT = 0.155  # m: the chassis' reach (half the 0.20 x 0.15 box's diagonal) + safety_margin 0.03
SPACING = 3.35 * FOOTPRINT  # m between neighbours' centres on the circle


def number(v):
    return f"{v:.6f}".rstrip("0").rstrip(".") if v != 0 else "0.0"


def circle(n, facing, seconds, claim):
    radius = SPACING / (2.0 * math.sin(math.pi / n))
    comment = [f"{n} robots on a circle of radius {radius:.4f} m, neighbours {SPACING:.5f} m apart (3.35 footprint",
               "radii, RVO2's spacing), each driving to the antipode; the consensus runs on, uncoupled (every",
               f"robot has a goal). They start facing {facing}."]
    lines = header(f"circle-{n}", comment, n, seconds, claim, [], [])
    for i in range(n):
        a = 2.0 * math.pi * i / n
        x, y = radius * math.cos(a), radius * math.sin(a)
        heading = 0.0 if facing == "+x" else math.degrees(a + math.pi)
        heading = math.remainder(heading, 360.0)
        lines += ["[[robot]]", f"start = [{number(x)}, {number(y)}]", f"heading = {number(heading)}",
                  f"goal = [{number(-x)}, {number(-y)}]", ""]
    return "\n".join(lines)


def header(name, comment, n, seconds, claim, physics, obstacles):
    lines = [f"# {line}" for line in comment] + [
        "# Written by tools/navigation-scenes.py.",
        f'name = "{name}"',
        f"steps = {int(round(seconds / 0.05))}",
        "",
        "[network]",
        f"agents = {n}",
        'topology = "ring"',
        "dimensions = 2",
        "delay = 0",
        "",
    ] + (["[physics]"] + physics + [""] if physics else []) + [
        "[render]",
        "enabled = false",
        "",
        "[expect]",
        f'claim = "{claim}"',
        "all_arrived = true",
        "max_robot_contacts = 0",
        "min_clearance_above = 0.0",
        'physical_verdict = "settled"',
        "",
    ]
    for shape, keys in obstacles:
        lines += ["[[obstacle]]", f'shape = "{shape}"'] + keys + [""]
    return lines


def robot(start, goal):
    heading = math.degrees(math.atan2(goal[1] - start[1], goal[0] - start[0]))
    return ["[[robot]]", f"start = [{number(start[0])}, {number(start[1])}]", f"heading = {number(heading)}",
            f"goal = [{number(goal[0])}, {number(goal[1])}]", ""]


def swap(pairs):
    """each start's robot goes to the mirrored point, and a robot starts on each mirrored point"""
    lines = []
    for a, b in pairs:
        lines += robot(a, b) + robot(b, a)
    return lines


def doorway():
    ys = [-0.9, -0.3, 0.3, 0.9]
    pairs = [((-x, y), (x, y)) for x in (2.4, 1.6) for y in ys]
    comment = ["Counterflow through the door of doorway.toml (0.7 m, in the wall at x = 0): eight robots in",
               "each room, each driving to the other room's mirror point, so the groups meet in the door."]
    return "\n".join(header("doorway-counterflow", comment, 16, 150.0,
                             "8 robots a side cross a 0.7 m door against each other: all arrive, no two touch",
                             ["arena_width = 6.4", "arena_height = 3.2"],
                             [("polyline", ["points = [[0.0, -1.6], [0.0, -0.35]]"]),
                              ("polyline", ["points = [[0.0, 0.35], [0.0, 1.6]]"])]) + swap(pairs))


def corridor():
    pairs = [((-3.0, y), (3.0, y)) for y in (-0.6, -0.2, 0.2, 0.6)]
    comment = ["A corridor crossing: a 1 m wide, 4 m long corridor between two rooms; four robots in each",
               "room drive through it to the other room, the two files passing each other inside."]
    return "\n".join(header("corridor-crossing", comment, 8, 90.0,
                             "two files of four pass each other in a 1 m corridor: all arrive, none touch",
                             ["arena_width = 8.0", "arena_height = 3.0"],
                             [("polyline", ["points = [[-2.0, 0.5], [2.0, 0.5]]"]),
                              ("polyline", ["points = [[-2.0, -0.5], [2.0, -0.5]]"])]) + swap(pairs))


def intersection():
    blocks = [("box", [f"center = [{sx * 2.0}, {sy * 2.0}]", "size = [2.8, 2.8]"]) for sx in (-1, 1) for sy in (-1, 1)]
    west = [(-3.0, -0.25), (-2.4, 0.25), (-1.8, -0.25)]
    south = [(y, x) for x, y in west]
    pairs = [(p, (-p[0], -p[1])) for p in west] + [(p, (-p[0], -p[1])) for p in south]
    comment = ["A four-way intersection: two 1.2 m corridors crossing in a 7 x 7 m arena; three robots at the",
               "end of each arm drive to the opposite arm (north and south, east and west swap)."]
    return "\n".join(header("intersection", comment, 12, 90.0,
                             "three robots from each arm of a crossing drive to the opposite arm: all arrive, none touch",
                             ["arena_width = 7.0", "arena_height = 7.0"], blocks) + swap(pairs))


def main():
    out = Path("scenes/navigation")
    out.joinpath("circle-16.toml").write_text(circle(
        16, "their goals", 40.0, "16 robots swap to the antipodes at RVO2's spacing: all arrive, none touch"))
    out.joinpath("circle-64.toml").write_text(circle(
        64, "+x", 60.0, "64 robots facing +x swap to the antipodes at RVO2's spacing: all arrive, no contact, "
        "centres never closer than the chassis' diagonal"))
    out.joinpath("doorway-counterflow.toml").write_text(doorway())
    out.joinpath("corridor-crossing.toml").write_text(corridor())
    out.joinpath("intersection.toml").write_text(intersection())
    out.joinpath("circle-128.toml").write_text(circle(
        128, "their goals", 90.0, "128 robots swap to the antipodes at RVO2's spacing: all arrive, no contact, "
        "centres never closer than the chassis' diagonal"))


if __name__ == "__main__":
    main()
