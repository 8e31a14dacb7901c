#!/usr/bin/env python3
"""Derives rpy-wall's image terms for unequal spheres (src/mobility/kernels.rs,
`wall`) with sympy, and checks them against Swan & Brady's equal-radius form.

The image tensor is the Faxen-corrected Blake tensor
    W_ij = (1 + a_i^2/6 lap_x)(1 + a_j^2/6 lap_y) G_image(x, y),
G_image the image system of a point force at y above the no-slip wall z = 0
(Blake 1971), x the centre of sphere i, y that of sphere j. It is written in
the basis (I, e e, e z, z e, z z) with e the unit vector from y's mirror image
to x, c = e_z, eta = y_z / rho, alpha = a / rho (rho that distance), in units
of 1/(8 pi mu rho); each coefficient is a polynomial in c, eta, alpha_i^2,
alpha_j^2. Prints the coefficients and the largest difference from Swan &
Brady at equal radii (expect ~1e-16). Needs sympy; takes about a minute.
"""
import math
import random

import sympy as sp

x1, x2, x3, y1, y2, y3 = sp.symbols("x1 x2 x3 y1 y2 y3", real=True)
rho, c, eta, al_i, al_j = sp.symbols("rho c eta alpha_i alpha_j", positive=True)
X, Ys = sp.Matrix([x1, x2, x3]), sp.Matrix([y1, y2, -y3])
h = y3


def stokeslet(r):
    n = sp.sqrt(r.dot(r))
    return sp.eye(3) / n + r * r.T / n**3


R = X - Ys
Rn = sp.sqrt(R.dot(R))
G = -stokeslet(R)
for i in range(3):
    for j in range(3):
        phi = h * R[i] / Rn**3 - ((1 if i == 2 else 0) / Rn + R[i] * R[2] / Rn**3)
        G[i, j] += 2 * h * [1, 1, -1][j] * sp.diff(phi, [x1, x2, x3][j])


def lap(e, v):
    return sum(sp.diff(e, s, 2) for s in v)


parts = {
    "1": (G, 1),
    "alpha_i^2": (G.applyfunc(lambda e: lap(e, (x1, x2, x3))), sp.Rational(1, 6) * al_i**2 * rho**2),
    "alpha_j^2": (G.applyfunc(lambda e: lap(e, (y1, y2, y3))), sp.Rational(1, 6) * al_j**2 * rho**2),
}
parts["alpha_i^2 alpha_j^2"] = (
    parts["alpha_i^2"][0].applyfunc(lambda e: lap(e, (y1, y2, y3))),
    sp.Rational(1, 36) * al_i**2 * al_j**2 * rho**4,
)
# e in the xz plane: x - y* = rho (sqrt(1 - c^2), 0, c), y_z = eta rho.
s = sp.sqrt(1 - c**2)
at = {x1: rho * s, y1: 0, x2: 0, y2: 0, x3: rho * (c - eta), y3: eta * rho}
total = [0] * 5
for name, (T, scale) in parts.items():
    M = (T.subs(at) * scale * rho).applyfunc(sp.simplify)
    f1 = M[1, 1]
    f2 = sp.simplify((M[0, 0] - f1) / s**2)
    f3 = sp.simplify((M[0, 2] - f2 * s * c) / s)
    f4 = sp.simplify((M[2, 0] - f2 * s * c) / s)
    f5 = sp.simplify(M[2, 2] - f1 - f2 * c**2 - f3 * c - f4 * c)
    print(name)
    for k, f in enumerate((f1, f2, f3, f4, f5)):
        f = sp.expand(f)
        total[k] += f
        print(f"  f{k + 1} = {f}")


def swan_brady(r, hj):
    """Equal radii, lengths over a, units of 1/(8 pi mu a)."""
    h_hat = hj / r[2]
    inv = 1.0 / math.sqrt(sum(v * v for v in r))
    ez = r[2] * inv
    i3, i5 = inv**3, inv**5
    return [
        -(3 * (1 + 2 * h_hat * (1 - h_hat) * ez**2) * inv + 2 * (1 - 3 * ez**2) * i3 - 2 * (1 - 5 * ez**2) * i5) / 3,
        -(3 * (1 - 6 * h_hat * (1 - h_hat) * ez**2) * inv - 6 * (1 - 5 * ez**2) * i3 + 10 * (1 - 7 * ez**2) * i5) / 3,
        ez * (3 * h_hat * (1 - 6 * (1 - h_hat) * ez**2) * inv - 6 * (1 - 5 * ez**2) * i3 + 10 * (2 - 7 * ez**2) * i5) * 2 / 3,
        ez * (3 * h_hat * inv - 10 * i5) * 2 / 3,
        -(3 * h_hat**2 * ez**2 * inv + 3 * ez**2 * i3 + (2 - 15 * ez**2) * i5) * 4 / 3,
    ]


ours = sp.lambdify((c, eta, al_i, al_j), total)
rng = random.Random(1)
worst = 0.0
for _ in range(100):
    r = [rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(2, 8)]
    hj = rng.uniform(1, r[2] - 1)
    n = math.sqrt(sum(v * v for v in r))
    got = [float(f) / n for f in ours(r[2] / n, hj / n, 1 / n, 1 / n)]
    worst = max(worst, max(abs(a - b) for a, b in zip(got, swan_brady(r, hj))))
print(f"largest difference from Swan & Brady at equal radii: {worst:.1e}")
