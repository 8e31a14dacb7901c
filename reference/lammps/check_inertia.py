#!/usr/bin/env python3
"""Checks the inertia cases' LAMMPS dumps (INERTIA.md) against theory, with
no packages: inertia-settle against the closed form and against LAMMPS's own
step (velocity Verlet with the drag on the half-step velocity) replayed in
Python; inertia-collision's restitution, contact time and largest overlap
against the spring-dashpot formulas; inertia-pile's settling (contacts,
speeds) and how far two LAMMPS runs that differ only in the order contact
forces are summed drift apart (dump-twin.lammpstrj). Prints a report."""
import math
import os

from make_cases import G, K, MU, RHO_F, THETA

HERE = os.path.dirname(os.path.abspath(__file__))


def frames(path):
    """[(step, time, [row dict sorted by id])] of a dump custom file."""
    lines = open(path).read().split("\n")
    out, i = [], 0
    while i < len(lines):
        if lines[i] == "ITEM: TIME":
            t, step, n = float(lines[i + 1]), int(lines[i + 3]), int(lines[i + 5])
            cols = lines[i + 10].split()[2:]
            rows = [dict(zip(cols, map(float, line.split()))) for line in lines[i + 11:i + 11 + n]]
            out.append((step, t, rows))
            i += 11 + n
        else:
            i += 1
    return out


def deck_value(case, word, index):
    for line in open(os.path.join(HERE, case, "deck.in")):
        w = line.split()
        if w and w[0] == word:
            return float(w[index])
    raise SystemExit(f"{case}: no {word}")


def settle():
    case = "inertia-settle"
    fr = frames(os.path.join(HERE, case, "dump.lammpstrj"))
    dt = deck_value(case, "timestep", 1)
    a, m = fr[0][2][0]["radius"], fr[0][2][0]["mass"]
    gamma = 6 * math.pi * MU * a
    rho_p = m / (4.0 * math.pi / 3.0 * a ** 3)
    weight = 4.0 / 3.0 * math.pi * a ** 3 * G * (rho_p - RHO_F)
    f_ext = (0.0, -weight * math.sin(THETA), -weight * math.cos(THETA))
    tau, u0 = m / gamma, weight / gamma
    print(f"{case}: a = {a} m, m = {m:.6e} kg, tau_p = m / (6 pi mu a) = {tau:.6e} s, U0 = {u0:.6e} m/s, "
          f"St = tau_p U0 / a = {tau * u0 / a:.4g}, dt = {dt} (dt / tau_p = {dt / tau:.2e}), "
          f"run {fr[-1][1]:.4g} s = {fr[-1][1] / tau:.3f} tau_p, {len(fr)} frames")
    # Closed form: v = U0 (1 - e^{-t/tau}), x = U0 (t - tau (1 - e^{-t/tau})) along the gravity.
    dv_rel = dv_u0 = dx_a = 0.0
    for step, t, rows in fr[1:]:
        r = rows[0]
        speed = math.sqrt(r["vx"] ** 2 + r["vy"] ** 2 + r["vz"] ** 2)
        dist = math.sqrt(r["x"] ** 2 + r["y"] ** 2 + r["z"] ** 2)
        v_cf = u0 * -math.expm1(-t / tau)
        x_cf = u0 * (t + tau * math.expm1(-t / tau))
        dv_rel = max(dv_rel, abs(speed - v_cf) / v_cf)
        dv_u0 = max(dv_u0, abs(speed - v_cf) / u0)
        dx_a = max(dx_a, abs(dist - x_cf) / a)
    print(f"  closed form: largest |v - v_cf| / v_cf = {dv_rel:.3e} (over U0: {dv_u0:.3e}); "
          f"largest |x - x_cf| = {dx_a:.3e} radii; final v / U0 = {speed / u0:.9f} "
          f"(1 - exp(-t/tau_p) = {-math.expm1(-fr[-1][1] / tau):.9f})")
    # LAMMPS's step replayed: fix nve/sphere initial_integrate (v += dtf/m f,
    # x += dt v), forces (addforce, then viscous -gamma v on that half-step
    # v), final_integrate (v += dtf/m f); setup evaluates the forces at v0.
    dtfm = 0.5 * dt / m
    x, v = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    force = [f_ext[d] - gamma * v[d] for d in range(3)]
    want = {s: rows[0] for s, _, rows in fr}
    worst_x = worst_v = 0.0
    for n in range(1, fr[-1][0] + 1):
        for d in range(3):
            v[d] += dtfm * force[d]
            x[d] += dt * v[d]
        force = [0.0 + f_ext[d] for d in range(3)]
        for d in range(3):
            force[d] -= gamma * v[d]
        for d in range(3):
            v[d] += dtfm * force[d]
        if n in want:
            r = want[n]
            worst_x = max(worst_x, max(abs(x[d] - r["xyz"[d]]) for d in range(3)) / a)
            worst_v = max(worst_v, max(abs(v[d] - r["v" + "xyz"[d]]) for d in range(3)) / u0)
    print(f"  LAMMPS's step replayed in Python: largest difference {worst_x:.3e} radii, {worst_v:.3e} U0")


def collision():
    case = "inertia-collision"
    fr = frames(os.path.join(HERE, case, "dump.lammpstrj"))
    dt = deck_value(case, "timestep", 1)
    gamma_n = deck_value(case, "pair_style", 4)
    r0 = fr[0][2]
    a1, a2, m1, m2 = r0[0]["radius"], r0[1]["radius"], r0[0]["mass"], r0[1]["mass"]
    m_eff = m1 * m2 / (m1 + m2)
    w0 = math.sqrt(K / m_eff)
    wd = math.sqrt(w0 ** 2 - gamma_n ** 2 / 4)
    e_th = math.exp(-gamma_n * math.pi / (2 * wd))
    v_in = r0[1]["vx"] - r0[0]["vx"]
    v_out = fr[-1][2][1]["vx"] - fr[-1][2][0]["vx"]
    e = -v_out / v_in
    # Contact from the free flights either side (force-free steps are exact).
    gap0 = r0[1]["x"] - r0[0]["x"] - a1 - a2
    t_start = gap0 / -v_in
    s_end = fr[-1][2][1]["x"] - fr[-1][2][0]["x"] - a1 - a2
    t_end = fr[-1][1] - s_end / v_out
    overlap = max(a1 + a2 - (rows[1]["x"] - rows[0]["x"]) for _, _, rows in fr)
    t_max = math.atan2(2 * wd, gamma_n) / wd
    overlap_th = -v_in / wd * math.exp(-gamma_n * t_max / 2) * math.sin(wd * t_max)
    print(f"{case}: m_eff = {m_eff:.6e} kg, K = {K} N/m, gamma_n = {gamma_n} 1/s, contact period "
          f"2 pi sqrt(m_eff / K) = {2 * math.pi / w0:.6e} s = {2 * math.pi / w0 / dt:.0f} steps of {dt}")
    print(f"  restitution: measured {e:.9f}, formula {e_th:.9f} (difference {e - e_th:+.2e}; "
          f"gamma_n dt = {gamma_n * dt:.2e})")
    print(f"  contact time: measured {t_end - t_start:.6e} s, pi / w_d = {math.pi / wd:.6e} s; "
          f"largest overlap: dumped {overlap:.6e} m, formula {overlap_th:.6e} m ({overlap_th / a1:.2e} radii)")


def contacts(rows, eps):
    """(spheres overlapping a sphere or the slope, spheres within eps radii
    of one, largest overlap / radius)."""
    touching, near, worst = set(), set(), 0.0
    for i, p in enumerate(rows):
        d = p["radius"] - p["z"]
        if d > 0:
            touching.add(i)
            worst = max(worst, d / p["radius"])
        if d > -eps * p["radius"]:
            near.add(i)
        for j in range(i + 1, len(rows)):
            q = rows[j]
            r = math.sqrt((p["y"] - q["y"]) ** 2 + (p["z"] - q["z"]) ** 2 + (p["x"] - q["x"]) ** 2)
            d = p["radius"] + q["radius"] - r
            if d > 0:
                touching.update((i, j))
                worst = max(worst, d / min(p["radius"], q["radius"]))
            if d > -eps * min(p["radius"], q["radius"]):
                near.update((i, j))
    return len(touching), len(near), worst


def summary(rows):
    """Centroid (y, z), centroid velocity, rms speed about it, rms |m a| / weight."""
    n = len(rows)
    cy = sum(r["y"] for r in rows) / n
    cz = sum(r["z"] for r in rows) / n
    cv = [sum(r[k] for r in rows) / n for k in ("vx", "vy", "vz")]
    rms = math.sqrt(sum((r["vx"] - cv[0]) ** 2 + (r["vy"] - cv[1]) ** 2 + (r["vz"] - cv[2]) ** 2
                        for r in rows) / n)
    weight = [r["mass"] * G * (1 - RHO_F * 4.0 * math.pi / 3.0 * r["radius"] ** 3 / r["mass"]) for r in rows]
    ma = math.sqrt(sum((r["fx"] ** 2 + r["fy"] ** 2 + r["fz"] ** 2) / w ** 2 for r, w in zip(rows, weight)) / n)
    return cy, cz, cv, rms, ma


def pile():
    case = "inertia-pile"
    fr = frames(os.path.join(HERE, case, "dump.lammpstrj"))
    twin = frames(os.path.join(HERE, case, "dump-twin.lammpstrj"))
    n = len(fr[0][2])
    print(f"{case}: {n} spheres. Per frame: t; spheres overlapping a sphere or the slope, and within "
          f"1e-2 radii of one; largest overlap / radius; centroid (y, z); centroid speed; rms speed about "
          f"it; rms |m a| / weight; largest position difference (radii) from dump-twin (the same run, "
          f"contact forces summed in another order), and the twin's centroid difference (radii)")
    for (step, t, rows), (_, _, rows2) in zip(fr, twin):
        c, near, worst = contacts(rows, 1e-2)
        cy, cz, cv, rms, ma = summary(rows)
        cy2, cz2, _, _, _ = summary(rows2)
        drift = max(max(abs(p[k] - q[k]) for k in "xyz") / p["radius"] for p, q in zip(rows, rows2))
        print(f"  {t:.4f} s  {c:3d} {near:3d}  {worst:.2e}  ({cy:+.6f}, {cz:.6f}) m  "
              f"{math.sqrt(sum(v * v for v in cv)):.5f} m/s  {rms:.2e} m/s  {ma:6.2f}  {drift:.2e}  "
              f"{max(abs(cy - cy2), abs(cz - cz2)) / 1e-3:.1e}")


if __name__ == "__main__":
    settle()
    collision()
    pile()
