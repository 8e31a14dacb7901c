"""nadare.velocities against the command line and against pystokes's RPY
product, in one process; docs/python.md gives a run's numbers.

    pip install ./python scipy pystokes==2.3.2
    python python/benches/velocities.py target/release/nadare

Per size, the best of a few calls: `nadare.velocities`, the same call with
`stokes-drag` (no pair sum: what is left is parsing, copies, contacts), and
`nadare velocities` on the same spheres from a particle file (process
start, CSV in and out). At N = 2000 also pystokes's `mobilityTT` on the
forces nadare computed, and how far its velocities are from nadare's.
"""

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

import nadare

A = 1e-3
MU = 1.82e-5
FMM = '[hydrodynamics]\nfar_field = "fmm"\naccuracy = 1e-3\n'
DRAG = '[hydrodynamics]\nmobility = "stokes-drag"\n'
CASES = [(2000, "", 7), (100_000, FMM, 3)]


def best(f, k):
    times, result = [], None
    for _ in range(k):
        t = time.perf_counter()
        result = f()
        times.append(time.perf_counter() - t)
    return min(times), result


def cloud(n, seed, phi=0.05):
    """Equal spheres in a cube at volume fraction phi above the slope, none
    touching (RPY's far-field branch, which is all pystokes has)."""
    rng = np.random.default_rng(seed)
    side = (n * 4 / 3 * np.pi * A**3 / phi) ** (1 / 3)
    pos = np.empty((0, 3))
    while len(pos) < n:
        pos = np.vstack([pos, rng.uniform(0, side, (n - len(pos), 3)) + [0, 0, 2 * A]])
        close = {max(p) for p in cKDTree(pos).query_pairs(2.02 * A)}
        pos = np.delete(pos, sorted(close), axis=0)
    return pos, np.full(n, A)


def main(binary):
    scene3d = '[scene]\nplane = "3d"\n'
    for n, far, k in CASES:
        pos, r = cloud(n, seed=n)
        scene = scene3d + far
        t_py, (f, v) = best(lambda: nadare.velocities(scene, pos, r), k)
        t_drag, _ = best(lambda: nadare.velocities(scene3d + DRAG, pos, r), k)
        d = Path(tempfile.mkdtemp())
        rows = "\n".join(",".join(repr(float(x)) for x in (*p, a)) for p, a in zip(pos, r))
        (d / "p.csv").write_text("x,y,z,radius\n" + rows + "\n")
        (d / "s.toml").write_text(scene + '[initial]\nkind = "file"\npath = "p.csv"\n')
        command = [binary, "velocities", str(d / "s.toml"), "--out", str(d / "v.csv")]
        t_cli, _ = best(lambda: subprocess.run(command, check=True, capture_output=True), k)
        table = np.loadtxt(d / "v.csv", delimiter=",", skiprows=1)
        same = np.array_equal(table[:, 5:8], f) and np.array_equal(table[:, 8:11], v)
        print(
            f"N = {n} ({'fmm 1e-3' if far else 'direct'}): nadare.velocities {t_py:.4f} s; "
            f"with stokes-drag {t_drag:.4f} s; command line {t_cli:.4f} s "
            f"({t_cli / t_py:.2f} x the Python call); bitwise equal: {same}"
        )
        if n != 2000:
            continue
        import pystokes.unbounded as unbounded

        rbm = unbounded.Rbm(radius=A, particles=n, viscosity=MU)
        flat = pos.T.reshape(-1).copy()
        forces = f.T.reshape(-1).copy()

        def product():
            out = np.zeros(3 * n)
            rbm.mobilityTT(out, flat, forces)
            return out

        t_ps, vps = best(product, k)
        mine = v.T.reshape(-1)
        diff = np.linalg.norm(vps - mine) / np.linalg.norm(mine)
        print(
            f"N = {n}: pystokes mobilityTT {t_ps:.4f} s ({t_ps / t_py:.2f} x nadare.velocities); "
            f"velocities differ by {diff:.1e} (relative 2-norm)"
        )


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "target/release/nadare")
