#!/usr/bin/env python3
"""Writes bottle.obj, the object of examples-c/dart_evaluator.cpp: a closed, solid bottle made
by revolving a profile about the z axis (metres, z up, origin at the centre of the base).

A 6 cm wide body 12 cm tall, a shoulder narrowing to a 2.4 cm neck, 19 cm in all; 32 segments
around, rings every centimetre or less up the side, and a ring at half radius on the base and
the top. FCL reports one contact per triangle a finger touches, so the triangles are kept
smaller than the fingers' faces (2 x 5 cm): a finger along the side then touches several rows
and the contacts spread along it. Triangles are counter-clockwise seen from outside, so the
surface is watertight and outward-oriented for both graspmc and DART (Assimp). Run it again to
regenerate the file:

    python3 make_bottle.py > bottle.obj
"""
import math

SEGMENTS = 32
BOTTOM, TOP = 0.0, 0.190


def profile():
    """(radius, height) rings from the base up; the poles (radius 0) close the ends."""
    rings = [(0.015, BOTTOM)]
    rings += [(0.030, 0.010 * i) for i in range(13)]  # the body, z 0 to 0.12
    rings += [(0.030 - 0.006 * i, 0.120 + 0.010 * i) for i in range(1, 4)]  # the shoulder
    rings += [(0.012, 0.150 + 0.010 * i) for i in range(1, 5)]  # the neck, to 0.19
    rings += [(0.006, TOP)]
    return rings


PROFILE = profile()


def main():
    vertices = [(0.0, 0.0, BOTTOM)]  # 1: the base centre
    for radius, z in PROFILE:
        for k in range(SEGMENTS):
            angle = 2.0 * math.pi * k / SEGMENTS
            vertices.append((radius * math.cos(angle), radius * math.sin(angle), z))
    vertices.append((0.0, 0.0, TOP))  # the top centre
    top = len(vertices)

    def ring(i, k):  # OBJ index (1-based) of segment k of ring i
        return 2 + i * SEGMENTS + k % SEGMENTS

    faces = []
    for k in range(SEGMENTS):  # the base, seen from below: clockwise in x-y
        faces.append((1, ring(0, k + 1), ring(0, k)))
    for i in range(len(PROFILE) - 1):
        for k in range(SEGMENTS):
            a, b = ring(i, k), ring(i, k + 1)
            c, d = ring(i + 1, k), ring(i + 1, k + 1)
            faces.append((a, b, d))
            faces.append((a, d, c))
    last = len(PROFILE) - 1
    for k in range(SEGMENTS):  # the top, seen from above: counter-clockwise
        faces.append((top, ring(last, k), ring(last, k + 1)))

    print("# bottle.obj: written by make_bottle.py (graspmc examples-c); metres, z up")
    print(f"# {len(vertices)} vertices, {len(faces)} triangles, closed and outward-oriented")
    for x, y, z in vertices:
        print(f"v {x:.6f} {y:.6f} {z:.6f}")
    for a, b, c in faces:
        print(f"f {a} {b} {c}")


if __name__ == "__main__":
    main()
