#!/usr/bin/env python3
"""Velocities v = M F above a no-slip wall z = 0 from Swan & Brady's closed
form (J. W. Swan and J. F. Brady, Phys. Fluids 19, 113306, 2007: the
Rotne-Prager-Yamakawa tensor with its wall images, equal radii), written
here from the paper's expressions in their notation (h_hat = h_j / (h_i +
h_j), e the unit vector from j's image to i, lengths over a), cross-checked
against the public implementation stochasticHydroTools/RigidMultiblobsWall
(mobility/mobility_numba.py, single_wall_mobility_trans_times_force_numba).

Pure Python, no packages: run `python3 make_reference.py`. Spheres are
separated (the free-space part is the far-field RPY) and close to the wall
and to each other: heights from 1.02 a, pairs from 2.02 a apart. Columns
x,y,z,radius,fx,fy,fz,vx,vy,vz (SI), 17 significant digits.
"""
import math
import os
import random

A, MU = 1.0e-3, 1.82e-5
HERE = os.path.dirname(os.path.abspath(__file__))


def rpy_far(r):
    """Free-space RPY for a separated pair, in units of 1/(8 pi mu a)."""
    d2 = sum(c * c for c in r)
    d = math.sqrt(d2)
    c1 = (1.0 + 2.0 / (3.0 * d2)) / d
    c2 = (1.0 - 2.0 / d2) / (d2 * d)
    return [[c1 * (p == q) + c2 * r[p] * r[q] for q in range(3)] for p in range(3)]


def image(r, hj):
    """Swan & Brady's wall correction, units of 1/(8 pi mu a); r from j's
    image to i, hj the height of j, both over a."""
    h_hat = hj / r[2]
    inv = 1.0 / math.sqrt(sum(c * c for c in r))
    e = [c * inv for c in r]
    ez = e[2]
    i3, i5 = inv**3, inv**5
    f1 = -(3 * (1 + 2 * h_hat * (1 - h_hat) * ez**2) * inv + 2 * (1 - 3 * ez**2) * i3 - 2 * (1 - 5 * ez**2) * i5) / 3
    f2 = -(3 * (1 - 6 * h_hat * (1 - h_hat) * ez**2) * inv - 6 * (1 - 5 * ez**2) * i3 + 10 * (1 - 7 * ez**2) * i5) / 3
    f3 = ez * (3 * h_hat * (1 - 6 * (1 - h_hat) * ez**2) * inv - 6 * (1 - 5 * ez**2) * i3 + 10 * (2 - 7 * ez**2) * i5) * 2 / 3
    f4 = ez * (3 * h_hat * inv - 10 * i5) * 2 / 3
    f5 = -(3 * h_hat**2 * ez**2 * inv + 3 * ez**2 * i3 + (2 - 15 * ez**2) * i5) * 4 / 3
    z = [0.0, 0.0, 1.0]
    return [
        [f1 * (p == q) + f2 * e[p] * e[q] + f3 * e[p] * z[q] + f4 * z[p] * e[q] + f5 * z[p] * z[q] for q in range(3)]
        for p in range(3)
    ]


def self_mobility(h):
    """Rotne-Prager-Blake self terms, units of 1/(8 pi mu a)."""
    x = 1.0 / h
    par = 4.0 / 3.0 - (9 * x - 2 * x**3 + x**5) / 12.0
    nor = 4.0 / 3.0 - (9 * x - 4 * x**3 + x**5) / 6.0
    return [[par, 0, 0], [0, par, 0], [0, 0, nor]]


def velocities(pos, force):
    n = len(pos)
    unit = 1.0 / (8.0 * math.pi * MU * A)
    out = []
    for i in range(n):
        v = [0.0, 0.0, 0.0]
        for j in range(n):
            if i == j:
                m = self_mobility(pos[i][2] / A)
            else:
                r = [(pos[i][d] - pos[j][d]) / A for d in range(3)]
                free = rpy_far(r)
                r[2] = (pos[i][2] + pos[j][2]) / A
                wall = image(r, pos[j][2] / A)
                m = [[free[p][q] + wall[p][q] for q in range(3)] for p in range(3)]
            for p in range(3):
                v[p] += unit * sum(m[p][q] * force[j][q] for q in range(3))
        out.append(v)
    return out


def configuration(rng, n, plane):
    """n spheres in a layer near the wall, at least 2.02 a apart."""
    width = A * math.sqrt(math.pi * n / 0.3)
    pts = []
    while len(pts) < n:
        p = [rng.uniform(0, width), rng.uniform(0, width), A * rng.uniform(1.02, 4.0)]
        if plane == "side":
            p = [0.0, p[0], A * rng.uniform(1.02, 1.02 + width / A)]
        if all(sum((p[d] - q[d]) ** 2 for d in range(3)) >= (2.02 * A) ** 2 for q in pts):
            pts.append(p)
    return pts


def main():
    rng = random.Random(11)
    for plane, n in (("side", 40), ("3d", 60)):
        pos = configuration(rng, n, plane)
        force = [[0.0 if (plane == "side" and d == 0) else rng.gauss(0, 1e-6) for d in range(3)] for _ in pos]
        v = velocities(pos, force)
        path = os.path.join(HERE, f"{plane}-{n}.csv")
        with open(path, "w") as out:
            out.write("x,y,z,radius,fx,fy,fz,vx,vy,vz\n")
            for p, f, u in zip(pos, force, v):
                out.write(",".join(f"{x:.17g}" for x in [*p, A, *f, *u]) + "\n")
        print(path)


if __name__ == "__main__":
    main()
