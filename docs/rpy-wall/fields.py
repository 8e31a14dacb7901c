#!/usr/bin/env python3
"""Checks the Laplace-field form of rpy-wall's image tensor that the fast far
field evaluates (src/mobility/fmm/wall_terms.rs) against the Faxen-corrected
Blake tensor of derive.py, with sympy, at random points and radii.

With y* the mirror image of sphere j (height h), R = x - y*, g = f with its
wall-normal component negated and K = (h + (a_j^2/3) d_z)(1/|R|):

    8 pi mu W f = -RPY(R; a_i, a_j) f + 2 grad Phi + 2 x_z grad Psi
                  - 2 e_z Psi + (2 a_i^2 / 3) grad d_z Psi,
    Phi = -f_z K,   Psi = g . grad K,

RPY the free-space far-field tensor (1 + (a_i^2 + a_j^2)/6 lap) of the
Stokeslet. Prints the largest difference from the tensor (expect ~1e-16 of
values of order 0.1). Needs sympy; takes about a minute.
"""
import random

import sympy as sp

x1, x2, x3, y1, y2, y3, ai, aj = sp.symbols("x1 x2 x3 y1 y2 y3 ai aj", real=True)
X, Ys = sp.Matrix([x1, x2, x3]), sp.Matrix([y1, y2, -y3])
h = y3


def stokeslet(r):
    n = sp.sqrt(r.dot(r))
    return sp.eye(3) / n + r * r.T / n**3


def lap(e, v):
    return sum(sp.diff(e, s, 2) for s in v)


# The tensor, as derive.py builds it (Blake 1971, then Faxen at both ends).
R = X - Ys
Rn = sp.sqrt(R.dot(R))
G = -stokeslet(R)
for i in range(3):
    for j in range(3):
        phi = h * R[i] / Rn**3 - ((1 if i == 2 else 0) / Rn + R[i] * R[2] / Rn**3)
        G[i, j] += 2 * h * [1, 1, -1][j] * sp.diff(phi, [x1, x2, x3][j])
Gx = G.applyfunc(lambda e: lap(e, (x1, x2, x3)))
Gy = G.applyfunc(lambda e: lap(e, (y1, y2, y3)))
Gxy = Gx.applyfunc(lambda e: lap(e, (y1, y2, y3)))
W = G + ai**2 / 6 * Gx + aj**2 / 6 * Gy + ai**2 * aj**2 / 36 * Gxy

# The field form.
f = sp.Matrix(sp.symbols("f1 f2 f3", real=True))
g = sp.Matrix([f[0], f[1], -f[2]])


def dx(e, k):
    return sp.diff(e, [x1, x2, x3][k])


K = h / Rn + aj**2 / 3 * dx(1 / Rn, 2)
Phi = -f[2] * K
Psi = sum(g[k] * dx(K, k) for k in range(3))
S = stokeslet(R)
u = -(S + (ai**2 + aj**2) / 6 * S.applyfunc(lambda e: lap(e, (x1, x2, x3)))) * f
for i in range(3):
    u[i] += 2 * dx(Phi, i) + 2 * x3 * dx(Psi, i) - (2 * Psi if i == 2 else 0) + 2 * ai**2 / 3 * dx(dx(Psi, i), 2)

random.seed(3)
worst = 0.0
for _ in range(6):
    at = {
        x1: random.uniform(-3, 3),
        x2: random.uniform(-3, 3),
        x3: random.uniform(0.5, 4),
        y1: random.uniform(-3, 3),
        y2: random.uniform(-3, 3),
        y3: random.uniform(0.5, 4),
        ai: random.uniform(0.3, 1),
        aj: random.uniform(0.3, 1),
        f[0]: random.uniform(-1, 1),
        f[1]: random.uniform(-1, 1),
        f[2]: random.uniform(-1, 1),
    }
    want = (W * f).subs(at).evalf()
    got = u.subs(at).evalf()
    worst = max(worst, max(abs(float(a - b)) for a, b in zip(want, got)))
print(f"largest difference from the tensor: {worst:.1e}")
