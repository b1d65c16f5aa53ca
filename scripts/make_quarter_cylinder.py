#!/usr/bin/env python3
"""Writes assets/quarter_cylinder.obj: a quarter of the unit cylinder (radius 1,
height 1, axis along +y through the origin), x >= 0 and z >= 0, closed, with
48 segments on its arc. scenes/axisymmetric_column.json scales it to a column
whose -x and -z walls are symmetry planes (slip faces)."""
import math
import pathlib

SEGMENTS = 48
lines = ["# A quarter of the unit cylinder (radius 1, height 1, axis +y through the origin), x >= 0, z >= 0.",
         "# Written by scripts/make_quarter_cylinder.py; closed, for the fill's ray test."]
vertices = [(0.0, 0.0, 0.0), (0.0, 1.0, 0.0)]  # 1: bottom centre, 2: top centre
for k in range(SEGMENTS + 1):
    t = 0.5 * math.pi * k / SEGMENTS
    vertices += [(math.cos(t), 0.0, math.sin(t)), (math.cos(t), 1.0, math.sin(t))]
lines += ["v %.9f %.9f %.9f" % v for v in vertices]


def bottom(k):
    return 3 + 2 * k


def top(k):
    return 4 + 2 * k


faces = []
for k in range(SEGMENTS):
    faces += [(1, bottom(k + 1), bottom(k)), (2, top(k), top(k + 1)),
              (bottom(k), bottom(k + 1), top(k + 1)), (bottom(k), top(k + 1), top(k))]
faces += [(1, bottom(0), top(0)), (1, top(0), 2)]  # the side on z = 0
faces += [(1, 2, top(SEGMENTS)), (1, top(SEGMENTS), bottom(SEGMENTS))]  # the side on x = 0
lines += ["f %d %d %d" % f for f in faces]
out = pathlib.Path(__file__).resolve().parent.parent / "assets" / "quarter_cylinder.obj"
out.write_text("\n".join(lines) + "\n")
print(out)
