#!/usr/bin/env python3
"""Writes bottle.obj, the object of the Bullet example: a closed surface of revolution about z
(metres) with a flat bottom, a straight body, a shoulder, a concave neck and a lip, 48 segments
around. Sized for the box gripper of ffi-tests/data (10 cm opening, 5 cm fingers).

    python3 make_bottle.py > bottle.obj
"""
import math

SEGMENTS = 48
# (radius, height) from the bottom centre up the outside to the top centre.
PROFILE = [
    (0.0, 0.0),
    (0.032, 0.0),
    (0.032, 0.035),
    (0.032, 0.070),
    (0.028, 0.080),
    (0.020, 0.090),
    (0.014, 0.098),
    (0.013, 0.104),
    (0.017, 0.108),
    (0.017, 0.116),
    (0.0, 0.116),
]


def main():
    vertices = []
    ring_start = []
    for radius, height in PROFILE:
        ring_start.append(len(vertices))
        if radius == 0.0:
            vertices.append((0.0, 0.0, height))
            continue
        for j in range(SEGMENTS):
            angle = 2.0 * math.pi * j / SEGMENTS
            vertices.append((radius * math.cos(angle), radius * math.sin(angle), height))

    def at(ring, j):
        if PROFILE[ring][0] == 0.0:
            return ring_start[ring]
        return ring_start[ring] + j % SEGMENTS

    triangles = []
    for ring in range(len(PROFILE) - 1):
        for j in range(SEGMENTS):
            a, b = at(ring, j), at(ring, j + 1)
            c, d = at(ring + 1, j + 1), at(ring + 1, j)
            # Counter-clockwise seen from outside: the profile runs outward then up, the angle
            # grows counter-clockwise about +z.
            for triangle in ((a, b, c), (a, c, d)):
                if len(set(triangle)) == 3:
                    triangles.append(triangle)

    volume = 0.0
    for i, j, k in triangles:
        p, q, r = vertices[i], vertices[j], vertices[k]
        volume += (p[0] * (q[1] * r[2] - q[2] * r[1]) - p[1] * (q[0] * r[2] - q[2] * r[0])
                   + p[2] * (q[0] * r[1] - q[1] * r[0])) / 6.0
    assert volume > 0.0, "triangles must face outward"

    print("# bottle.obj: written by make_bottle.py (metres; %d vertices, %d triangles)"
          % (len(vertices), len(triangles)))
    for x, y, z in vertices:
        print("v %.9f %.9f %.9f" % (x, y, z))
    for i, j, k in triangles:
        print("f %d %d %d" % (i + 1, j + 1, k + 1))


if __name__ == "__main__":
    main()
