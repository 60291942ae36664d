#!/usr/bin/env python3
"""Grasp Wrench Space epsilon: scipy's ConvexHull (as Dex-Net computes it) against graspmc's
fast path, on the very same contact sets (4 contacts x 8 cone edges, mu = 0.5).

The script draws seeded contact sets, builds the wrenches with the contract's formula
(docs/design.md, "Grasp quality") and times, per set,

    hull = ConvexHull(wrenches)
    offsets = hull.equations[:, -1]           # planes n.x + offset = 0, outward unit n
    eps = min(-offsets) if all(offsets < 0) else 0

Then it writes the contact sets to a temporary file and runs
``cargo run --release --example gws_timing -- FILE``, which evaluates and times the fast path
on them. It checks that both give the same epsilon and prints the median time per set and the
ratio, for force-closure and non-force-closure sets separately.

Needs numpy and scipy (``pip install scipy numpy``); run from anywhere in the repository.
"""

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.spatial import ConvexHull

CONTACTS = 4
EDGES = 8
FRICTION = 0.5
SETS_PER_KIND = 100
SEED = 20_251_213
REPEATS = 3


def tangents(n):
    a = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    t1 = np.cross(n, a)
    t1 /= np.linalg.norm(t1)
    return t1, np.cross(n, t1)


def wrenches(points, normals):
    rows = []
    for p, n in zip(points, normals):
        t1, t2 = tangents(n)
        for j in range(EDGES):
            theta = 2.0 * np.pi * j / EDGES
            f = n + FRICTION * (np.cos(theta) * t1 + np.sin(theta) * t2)
            rows.append(np.concatenate([f, np.cross(p, f)]))
    return np.array(rows)


def unit(rng):
    while True:
        v = rng.uniform(-1.0, 1.0, 3)
        if 0.1 <= np.linalg.norm(v) <= 1.0:
            return v / np.linalg.norm(v)


def contact_set(rng, cap):
    """Contacts on a unit sphere, inward normals tilted by up to ~17 degrees; with `cap` the
    points lie within 60 degrees of +z (rarely force closure)."""
    points, normals = [], []
    for _ in range(CONTACTS):
        d = unit(rng)
        while cap and d[2] < 0.5:
            d = unit(rng)
        n = -d + unit(rng) * rng.uniform(0.0, 0.3)
        points.append(d * rng.uniform(0.9, 1.1))
        normals.append(n / np.linalg.norm(n))
    return np.array(points), np.array(normals)


def scipy_epsilon(w):
    hull = ConvexHull(w)
    offsets = hull.equations[:, -1]
    return float(np.min(-offsets)) if np.all(offsets < 0) else 0.0


def timed(w):
    best = float("inf")
    for _ in range(REPEATS):
        start = time.perf_counter()
        eps = scipy_epsilon(w)
        best = min(best, time.perf_counter() - start)
    return eps, best


def draw(rng):
    """SETS_PER_KIND force-closure and as many non-force-closure sets of full rank."""
    kinds = {True: [], False: []}
    while min(len(v) for v in kinds.values()) < SETS_PER_KIND:
        cap = len(kinds[False]) < SETS_PER_KIND and rng.uniform() < 0.5
        points, normals = contact_set(rng, cap)
        w = wrenches(points, normals)
        centred = w - w.mean(axis=0)
        s = np.linalg.svd(centred, compute_uv=False)
        if s[-1] <= 1e-9 * s[0]:
            continue
        eps, seconds = timed(w)
        kind = kinds[eps > 0.0]
        if len(kind) < SETS_PER_KIND:
            kind.append((points, normals, eps, seconds))
    return kinds[True] + kinds[False]


def rust_times(sets, root):
    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
        for points, normals, _, _ in sets:
            f.write(f"set {FRICTION!r} {EDGES} {CONTACTS}\n")
            for p, n in zip(points, normals):
                f.write(" ".join(repr(float(x)) for x in (*p, *n)) + "\n")
        name = f.name
    try:
        out = subprocess.run(
            ["cargo", "run", "--quiet", "--release", "--example", "gws_timing", "--", name],
            cwd=root,
            check=True,
            capture_output=True,
            text=True,
        ).stdout
    finally:
        os.unlink(name)
    rows = [line.split() for line in out.splitlines() if line.strip()]
    return [(float(eps), fc == "1", float(us)) for _, eps, fc, us in rows]


def main():
    root = Path(__file__).resolve().parent.parent
    rng = np.random.default_rng(SEED)
    sets = draw(rng)
    rust = rust_times(sets, root)
    if len(rust) != len(sets):
        sys.exit(f"gws_timing printed {len(rust)} rows for {len(sets)} sets")

    worst = 0.0
    table = {True: ([], []), False: ([], [])}
    for (_, _, eps, seconds), (rust_eps, rust_fc, rust_us) in zip(sets, rust):
        closure = eps > 0.0
        if rust_fc != closure:
            sys.exit(f"force-closure verdicts differ: scipy eps {eps}, graspmc eps {rust_eps}")
        if closure:
            worst = max(worst, abs(rust_eps - eps) / eps)
        table[closure][0].append(seconds * 1e6)
        table[closure][1].append(rust_us)

    print(f"{CONTACTS} contacts x {EDGES} edges, mu = {FRICTION}, {SETS_PER_KIND} sets per kind, "
          f"seed {SEED}")
    print(f"largest relative epsilon difference, scipy vs graspmc: {worst:.2e}")
    print(f"{'sets':<20} {'scipy us':>10} {'graspmc us':>11} {'ratio':>8}")
    for closure, label in ((True, "force closure"), (False, "no force closure")):
        scipy_us, rust_us = (float(np.median(v)) for v in table[closure])
        print(f"{label:<20} {scipy_us:>10.1f} {rust_us:>11.2f} {scipy_us / rust_us:>7.0f}x")


if __name__ == "__main__":
    main()
