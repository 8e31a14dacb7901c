#!/usr/bin/env python3
"""Velocities v = M F from pystokes (far-field RPY, equal radii) for random
separated configurations, written as CSV with 17 significant digits:
columns x,y,z,radius,fx,fy,fz,vx,vy,vz (SI). The positions and forces are
drawn here (numpy, seeded), so the file is the whole test case.

    pip install pystokes==2.3.2 numpy
    python3 make_reference.py
"""
import os

import numpy as np
import pystokes.unbounded as u

A, MU = 1.0e-3, 1.82e-5
HERE = os.path.dirname(os.path.abspath(__file__))


def configuration(rng, n, plane):
    """n spheres of radius A, at least 2.2 A apart, at area (top) or volume
    (3d) fraction about 0.1."""
    if plane == "top":
        side = A * np.sqrt(np.pi * n / 0.1)
    else:
        side = A * np.cbrt(4.0 / 3.0 * np.pi * n / 0.1)
    pts = []
    while len(pts) < n:
        p = rng.uniform(0.0, side, 3)
        if plane == "top":
            p[2] = 0.0
        if all(np.sum((p - q) ** 2) >= (2.2 * A) ** 2 for q in pts):
            pts.append(p)
    return np.array(pts)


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
            v = v.reshape(3, n).T
            path = os.path.join(HERE, f"{plane}-{n}.csv")
            with open(path, "w") as out:
                out.write("x,y,z,radius,fx,fy,fz,vx,vy,vz\n")
                for i in range(n):
                    row = [*r[i], A, *f[i], *v[i]]
                    out.write(",".join(f"{x:.17g}" for x in row) + "\n")
            print(path)


if __name__ == "__main__":
    main()
