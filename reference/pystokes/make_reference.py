#!/usr/bin/env python3
"""Velocities v = M F from pystokes (far-field RPY, equal radii) for random
separated configurations, written as CSV with 17 significant digits:
columns x,y,z,radius,fx,fy,fz,vx,vy,vz (SI). The positions and forces are
drawn here (numpy, seeded), so the file is the whole test case.

top-*, 3d-*: unbounded (pystokes.unbounded); wall-*: above the no-slip
wall z = 0 (pystokes.wallBounded, Rotne-Prager-Blake / Swan-Brady), with
centres at least 1.1 radii above it; wall-side-*: centres in x = 0.

    pip install pystokes==2.3.2 numpy
    python3 make_reference.py
"""
import os

import numpy as np
import pystokes.unbounded as u
import pystokes.wallBounded as w

A, MU = 1.0e-3, 1.82e-5
HERE = os.path.dirname(os.path.abspath(__file__))


def configuration(rng, n, plane, wall=False):
    """n spheres of radius A, at least 2.2 A apart, at area (top, side) or
    volume (3d) fraction about 0.1; with `wall`, at least 1.1 A above the
    wall z = 0."""
    if plane in ("top", "side"):
        side = A * np.sqrt(np.pi * n / 0.1)
    else:
        side = A * np.cbrt(4.0 / 3.0 * np.pi * n / 0.1)
    pts = []
    while len(pts) < n:
        p = rng.uniform(0.0, side, 3)
        if plane == "top":
            p[2] = 0.0
        if plane == "side":
            p[0] = 0.0
        if wall:
            p[2] += 1.1 * A
        if all(np.sum((p - q) ** 2) >= (2.2 * A) ** 2 for q in pts):
            pts.append(p)
    return np.array(pts)


def write(path, r, f, v, a=A):
    with open(path, "w") as out:
        out.write("x,y,z,radius,fx,fy,fz,vx,vy,vz\n")
        for i in range(len(r)):
            row = [*r[i], a, *f[i], *v[i]]
            out.write(",".join(f"{x:.17g}" for x in row) + "\n")
    print(path)


def main():
    rng = np.random.default_rng(7)
    for plane in ("top", "3d"):
        for n in (50, 500):
            r = configuration(rng, n, plane)
            f = rng.normal(0.0, 1e-6, (n, 3))
            if plane == "top":
                f[:, 2] = 0.0
            rbm = u.Rbm(radius=A, particles=n, viscosity=MU)
            v = np.zeros(3 * n)
            rbm.mobilityTT(v, r.T.flatten().copy(), f.T.flatten().copy())
            write(os.path.join(HERE, f"{plane}-{n}.csv"), r, f, v.reshape(3, n).T)
    for plane, n in (("side", 50), ("3d", 50), ("3d", 300)):
        r = configuration(rng, n, plane, wall=True)
        f = rng.normal(0.0, 1e-6, (n, 3))
        if plane == "side":
            f[:, 0] = 0.0
        # Also at a tenth of the radius on the same centres: the finite-size
        # terms (which pystokes and Swan & Brady write differently) shrink
        # as a^2, the point-force (Blake) part stays.
        for a, tag in ((A, ""), (A / 10, "-small")):
            rbm = w.Rbm(radius=a, particles=n, viscosity=MU)
            v = np.zeros(3 * n)
            rbm.mobilityTT(v, r.T.flatten().copy(), f.T.flatten().copy())
            write(os.path.join(HERE, f"wall-{plane}-{n}{tag}.csv"), r, f, v.reshape(3, n).T, a)


if __name__ == "__main__":
    main()
