#!/usr/bin/env python3
"""Pair throughput of pystokes' RPY product (both cores, OpenMP), for
comparison with `nadare bench mobility`: pairs/s = N (N - 1) / time.

    .venv-pystokes/bin/python reference/pystokes/bench.py
"""
import time

import numpy as np
import pystokes.unbounded as u

A, MU = 1.0e-3, 1.82e-5
rng = np.random.default_rng(1)
for plane in ("top", "3d"):
    for n in (500, 2000, 8000):
        side = A * (np.sqrt(np.pi * n / 0.3) if plane == "top" else np.cbrt(4 / 3 * np.pi * n / 0.1))
        r = rng.uniform(0, side, (3, n))
        if plane == "top":
            r[2] = 0.0
        f = rng.normal(0, 1e-6, (3, n))
        if plane == "top":
            f[2] = 0.0
        r, f = r.flatten(), f.flatten()
        rbm = u.Rbm(radius=A, particles=n, viscosity=MU)
        v = np.zeros(3 * n)
        reps, t = 0, 0.0
        while t < 2.0:
            t0 = time.perf_counter()
            rbm.mobilityTT(v, r, f)
            t += time.perf_counter() - t0
            reps += 1
        print(f"{plane} N={n}: {t / reps * 1e3:.3f} ms per product, {n * (n - 1) * reps / t:.3e} pairs/s")
