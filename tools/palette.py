#!/usr/bin/python3
"""Makes the figures' palettes for src/figure/palette.cpp (run it, paste its output there):

- 20 qualitative colours, perceptually spaced: a greedy farthest-point pick in OKLab (Ottosson
  2020) from a grid of sRGB colours of middle lightness, each new colour the one farthest from
  those picked (white, the background, is picked first and dropped), so any prefix of N is
  spread too;
- a continuous colormap for more agents: 9 anchors on a line of rising lightness (0.30 to 0.90)
  and turning hue (from blue through green to yellow) in OKLCh, so that equal steps of t look
  about equally far apart and the map reads in grey too.
"""
import math

import numpy as np


def srgb_to_linear(c):
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c):
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.abs(c) ** (1 / 2.4) - 0.055)


M1 = np.array([[0.4122214708, 0.5363325363, 0.0514459929], [0.2119034982, 0.6806995451, 0.1073969566],
               [0.0883024619, 0.2817188376, 0.6299787005]])
M2 = np.array([[0.2104542553, 0.7936177850, -0.0040720468], [1.9779984951, -2.4285922050, 0.4505937099],
               [0.0259040371, 0.7827717662, -0.8086757660]])


def to_oklab(rgb):
    lms = srgb_to_linear(rgb) @ M1.T
    return np.cbrt(lms) @ M2.T


def from_oklab(lab):
    lms = (lab @ np.linalg.inv(M2).T) ** 3
    return linear_to_srgb(lms @ np.linalg.inv(M1).T)


def qualitative(n=20):
    g = np.linspace(0, 1, 18)
    grid = np.array([[r, gg, b] for r in g for gg in g for b in g])
    lab = to_oklab(grid)
    keep = (lab[:, 0] > 0.45) & (lab[:, 0] < 0.78)  # readable on white, not muddy
    grid, lab = grid[keep], lab[keep]
    picked = [np.array([1.0, 1.0, 1.0])]
    d = np.linalg.norm(lab - to_oklab(picked[0]), axis=1)
    out = []
    for _ in range(n):
        i = int(np.argmax(d))
        out.append(grid[i])
        d = np.minimum(d, np.linalg.norm(lab - lab[i], axis=1))
    return out


def colormap(anchors=9):
    out = []
    for t in np.linspace(0, 1, anchors):
        L = 0.30 + 0.60 * t
        C = 0.11 + 0.04 * math.sin(math.pi * t)
        h = math.radians(265 - 160 * t)
        rgb = from_oklab(np.array([L, C * math.cos(h), C * math.sin(h)]))
        out.append(np.clip(rgb, 0, 1))
    return out


def show(name, colours):
    print(f"{name} = {{")
    for c in colours:
        print(f"    {{{c[0]:.3f}f, {c[1]:.3f}f, {c[2]:.3f}f}},")
    print("}")


if __name__ == "__main__":
    show("qualitative20", qualitative())
    show("continuous", colormap())
