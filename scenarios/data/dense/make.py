#!/usr/bin/env python3
"""Writes the dense-shape benchmark's points (scenarios/dense_square.yaml, dense_disc.yaml).

Goals fill a square or a disc on a square lattice 2 r (1 + margin) = 0.55 apart (r = 0.25,
the default 10 % margin): settled robots then sit exactly one avoidance diameter apart, the
case where filled letters jam. Starts are packed on a grid 0.6 apart, all to the left of the
shape, in a block taller and narrower than it, so that robots cross and reorder on the way.
"""
import math

GOAL = 0.5501  # 2 r (1 + margin) = 0.55, rounded up: the file keeps 4 decimals
START = 0.6


def write(name, rows):
    with open(name, "w") as f:
        f.write("x,y\n")
        for x, y in rows:
            f.write(f"{x:.4f},{y:.4f}\n")


def block(cols, n, x0, spacing):
    rows = -(-n // cols)
    out = []
    for k in range(n):
        c, r = k // rows, k % rows
        out.append((x0 + c * spacing, (r - (rows - 1) / 2) * spacing))
    return out


square = [(15 + i * GOAL, (j - 9.5) * GOAL) for i in range(20) for j in range(20)]
write("square_goals.csv", square)
write("square_starts.csv", block(10, len(square), 0, START))

disc = []
for i in range(-12, 13):
    for j in range(-12, 13):
        if math.hypot(i, j) * GOAL <= 5.3:
            disc.append((20 + i * GOAL, j * GOAL))
write("disc_goals.csv", disc)
write("disc_starts.csv", block(10, len(disc), 0, START))
print(len(square), len(disc))
