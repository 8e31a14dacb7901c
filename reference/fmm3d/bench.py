"""Flatiron's FMM3D against nadare's fast far field: one RPY pair sum, the
same spheres, the same accuracy, one session.

    python bench.py                                   # this interpreter's fmm3dpy
    python bench.py --build native=/path/venv-native/bin/python \
                    --build wheel=/path/venv-wheel/bin/python

The driver makes (or reads, --points) one configuration, writes it to a
scratch file and starts one worker process per build and thread count
(OMP_NUM_THREADS = RAYON_NUM_THREADS = OPENBLAS_NUM_THREADS = t: OpenMP and
rayon read them once, at start, so each count needs its own process). Each
worker times, best of --reps calls:

  stfmm3d   fmm3dpy.stfmm3d(stoklet=f, ifppreg=1): the Stokeslet part
            (I/r + r r/r^3) f / (8 pi), FMM3D's own normalisation;
  lfmm3d    fmm3dpy.lfmm3d(dipvec=..., pg=2): the a^2 part (below);
  nadare    nadare.velocities(scene, positions, radii) with
            far_field = "fmm", accuracy = eps (only if nadare imports), and
            the same call with mobility = "stokes-drag" (no pair sum: the
            call's parsing, copies and contact search, its fixed cost).

The pair sum (RPY far field, mu = 1):

  u_i = sum_{j != i} [ (I/r + r r/r^3) + (a_i^2 + a_j^2)/3 (I/r^3 - 3 r r/r^5) ] f_j / (8 pi),
  r = x_i - x_j.

The a^2 part from Laplace dipoles: FMM3D's dipole potential is
d . r / (4 pi r^3) and its gradient (I/r^3 - 3 r r/r^5) d / (4 pi), so with
G[d] = lfmm3d's gradient for dipoles d_j,

  a^2 part = (G[a_j^2 f_j] + a_i^2 G[f_j]) / 6        (nd = 2, any radii)
           = a^2 G[f_j] / 3                           (nd = 1, all radii equal).

This is cheaper than the other correct route (Hessians of the three charge
potentials sum_j f_jl / (4 pi r), pg = 3, nd = 3): one or two densities and
gradients only. Errors: relative 2-norm over --rows sampled rows against the
direct O(N^2) sum of those rows (float64), per part and in total; nadare's
pair sum is its velocity less the self term f_i / (6 pi mu a_i), times mu,
checked against the direct sum with nadare's own forces (its forces come
from the scene: buoyant gravity, no contacts as no spheres touch; FMM3D's
and nadare's costs do not depend on the force values).

Spheres: --n spheres of radius --radius (times 1 + p U(-1, 1) with
--polydispersity p), placed without overlap by random sequential addition,
centres uniform in a ball of radius a (N / 0.1)^(1/3) (volume fraction 0.1,
as `nadare bench mobility --scaling`, which also uses p = 0.05); forces
uniform in [-5e-7, 5e-7] N. --points FILE reads a CSV with header
x,y,z,radius,fx,fy,fz instead; --write-points FILE writes the one used.

Output: CSV lines on stdout (and --out FILE): build, code, call, threads, n,
eps, best seconds, all seconds, sampled relative error, note; then one
ratio line per build and thread count: (stfmm3d + lfmm3d) / nadare.
"""

import argparse
import atexit
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

MU = 1.0e-3  # nadare's scene viscosity here; FMM3D's sums are for mu = 1


# ---------------------------------------------------------------- spheres

def make_spheres(n, a, poly, seed, phi=0.1):
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(seed)
    radii = a * (1.0 + poly * rng.uniform(-1.0, 1.0, n))
    big = radii.max()
    ball = a * (n / phi) ** (1.0 / 3.0)
    pos = np.empty((0, 3))
    rad = np.empty(0)
    todo = radii
    for _ in range(1000):
        if len(todo) == 0:
            break
        m = len(todo)
        # uniform in the unit ball, then inside the ball of radius R - a_i
        c = rng.uniform(-1.0, 1.0, (3 * m + 64, 3))
        c = c[np.einsum("ij,ij->i", c, c) <= 1.0][:m]
        r_c = todo[: len(c)]
        cand = c * (ball - r_c)[:, None]
        ok = np.ones(len(cand), bool)
        if len(pos):
            tree = cKDTree(pos)
            near = tree.query_ball_point(cand, 2.0 * big)
            for k, js in enumerate(near):
                if js:
                    d = np.linalg.norm(pos[js] - cand[k], axis=1)
                    if np.any(d < rad[js] + r_c[k]):
                        ok[k] = False
        for i, j in cKDTree(cand).query_pairs(2.0 * big):
            if ok[i] and ok[j] and np.linalg.norm(cand[i] - cand[j]) < r_c[i] + r_c[j]:
                ok[max(i, j)] = False
        pos = np.vstack([pos, cand[ok]])
        rad = np.concatenate([rad, r_c[ok]])
        todo = np.concatenate([r_c[~ok], todo[len(c):]])
    if len(todo):
        sys.exit(f"could place only {len(pos)} of {n} spheres")
    forces = rng.uniform(-5e-7, 5e-7, (n, 3))
    return pos, rad, forces


def read_points(path):
    t = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return t[:, 0:3].copy(), t[:, 3].copy(), t[:, 4:7].copy()


def write_points(path, pos, rad, f):
    np.savetxt(path, np.column_stack([pos, rad, f]), delimiter=",", fmt="%.17g",
               header="x,y,z,radius,fx,fy,fz", comments="")


# ------------------------------------------------------------ direct sum

def direct_rows(pos, rad, f, rows):
    """Stokeslet part and a^2 part of u_i (mu = 1) for the sampled rows."""
    st = np.empty((len(rows), 3))
    a2 = np.empty((len(rows), 3))
    for k, i in enumerate(rows):
        r = pos[i] - pos
        r2 = np.einsum("ij,ij->i", r, r)
        r2[i] = 1.0
        inv = 1.0 / np.sqrt(r2)
        inv[i] = 0.0
        inv3 = inv**3
        rf = np.einsum("ij,ij->i", r, f)
        st[k] = (f * inv[:, None] + r * (rf * inv3)[:, None]).sum(0)
        w = (rad[i] ** 2 + rad**2) / 3.0
        a2[k] = (w[:, None] * (f * inv3[:, None] - 3.0 * r * (rf * inv3 * inv * inv)[:, None])).sum(0)
    return st / (8 * np.pi), a2 / (8 * np.pi)


def rel(x, ref):
    return float(np.linalg.norm(x - ref) / np.linalg.norm(ref))


# ----------------------------------------------------------------- worker

def best(call, reps):
    """Best wall time of reps calls, all wall times, the last result, and
    the best call's process CPU time over its wall time (about t when the
    t threads each had a core; about 1 when they shared one)."""
    times, cpu, out = [], [], None
    for _ in range(reps):
        c, t = time.process_time(), time.perf_counter()
        out = call()
        times.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    k = int(np.argmin(times))
    return times[k], times, out, cpu[k] / times[k]


def scene(eps, fmm):
    hyd = (f'mobility = "rpy"\nfar_field = "fmm"\naccuracy = {eps!r}\n' if fmm
           else 'mobility = "stokes-drag"\n')
    return (f'[scene]\nplane = "3d"\nwall = false\n[fluid]\nviscosity = {MU!r}\n'
            f"[hydrodynamics]\n{hyd}")


def worker(a):
    d = np.load(a.worker)
    pos, rad, f, rows = d["pos"], d["rad"], d["f"], d["rows"]
    n = len(rad)
    import fmm3dpy

    res = {"fmm3dpy": fmm3dpy.__file__}
    src = np.asfortranarray(pos.T)
    stok = np.asfortranarray(f.T)
    equal = bool(np.all(rad == rad[0]))
    if equal:
        dip = np.asfortranarray(f.T)
        nd = 1
    else:
        dip = np.asfortranarray(np.stack([(rad**2 * f.T), f.T]))
        nd = 2

    def st():
        return fmm3dpy.stfmm3d(eps=a.eps, sources=src, stoklet=stok, ifppreg=1).pot

    def lap():
        return fmm3dpy.lfmm3d(eps=a.eps, sources=src, dipvec=dip, pg=2, nd=nd).grad

    res["stfmm3d"], res["stfmm3d_all"], u, res["stfmm3d_cpu"] = best(st, a.reps)
    u = np.asarray(u).reshape(3, n).T
    res["lfmm3d"], res["lfmm3d_all"], g, res["lfmm3d_cpu"] = best(lap, a.reps)
    g = np.asarray(g).reshape(nd, 3, n)
    if equal:
        ua2 = (rad[0] ** 2 / 3.0) * g[0].T
    else:
        ua2 = (g[0] + rad**2 * g[1]).T / 6.0
    res["nd"] = nd
    with open("/proc/self/maps") as m:
        res["libgomp_loaded"] = "libgomp" in m.read()
    out = {"st": u[rows], "a2": ua2[rows]}
    if not a.no_nadare:
        try:
            if a.nadare_site:
                sys.path.append(a.nadare_site)
            import warnings
            import nadare

            warnings.simplefilter("ignore")
            res["nadare_file"] = nadare.__file__
            res["nadare"], res["nadare_all"], (fn, vn), res["nadare_cpu"] = best(
                lambda: nadare.velocities(scene(a.eps, True), pos, rad), a.reps)
            res["drag"], res["drag_all"], _, res["drag_cpu"] = best(
                lambda: nadare.velocities(scene(a.eps, False), pos, rad), a.reps)
            pair = MU * (vn - fn / (6 * np.pi * MU * rad[:, None]))
            out["nadare_pair"] = pair[rows]
            out["nadare_f"] = fn
        except ImportError as e:
            res["nadare_missing"] = str(e)
    np.savez(a.result, **out)
    print(json.dumps(res))


# ----------------------------------------------------------------- driver

def idle_fraction(seconds=2.0):
    """The machine's idle share of its CPUs over `seconds` (/proc/stat)."""
    def sample():
        with open("/proc/stat") as fh:
            v = [int(x) for x in fh.readline().split()[1:]]
        return v[3] + v[4], sum(v)
    i0, t0 = sample()
    time.sleep(seconds)
    i1, t1 = sample()
    return (i1 - i0) / max(t1 - t0, 1)


def wait_idle(limit, need=0.9):
    """Waits up to `limit` s for the machine to be idle (others' load off the
    cores); returns the last idle share seen."""
    start, idle = time.time(), idle_fraction()
    while idle < need and time.time() - start < limit:
        idle = idle_fraction()
    return idle


def cpu():
    try:
        for line in subprocess.run(["lscpu"], capture_output=True, text=True).stdout.splitlines():
            if line.startswith("Model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def combine(paths):
    """Best of several runs: on a shared machine a run's slot can be taken by
    another user's work (its cpu/wall shows it); the minimum over runs is the
    least disturbed."""
    best_row, runs = {}, {}
    for path in paths:
        with open(path) as fh:
            for line in fh:
                c = line.rstrip("\n").split(",")
                if line.startswith("#") or len(c) < 10 or c[0] == "build":
                    continue
                key = tuple(c[0:4])
                runs.setdefault(key, []).append(float(c[6]))
                if key not in best_row or float(c[6]) < float(best_row[key][6]):
                    best_row[key] = c
    print(f"# best of {len(paths)} runs: " + " ".join(paths))
    print("build,code,call,threads,n,eps,best_seconds,runs_best_seconds,sampled_rel_error,note_of_best")
    for key, c in best_row.items():
        if c[2] == "stfmm3d+lfmm3d":
            continue
        print(",".join(c[0:6] + [c[6], " ".join(f"{x:.4f}" for x in runs[key])] + c[8:10]))
    # nadare is the same code in every worker: its best at t threads over all
    print("build,threads,fmm3d_seconds,nadare_best_seconds,fmm3d_over_nadare,"
          "nadare_less_drag_seconds,fmm3d_over_nadare_less_drag")
    nad = {}
    for (b, code, call, t), c in best_row.items():
        if code == "nadare":
            k = (call, t)
            nad[k] = min(nad.get(k, float("inf")), float(c[6]))
    for (b, code, call, t), c in best_row.items():
        if call != "stfmm3d":
            continue
        fm = float(c[6]) + float(best_row[(b, code, "lfmm3d", t)][6])
        nv, dr = nad.get(("velocities fmm", t)), nad.get(("velocities stokes-drag", t))
        if nv and dr:
            print(f"{b},{t},{fm:.4f},{nv:.4f},{fm / nv:.2f},{nv - dr:.4f},{fm / (nv - dr):.2f}")


def main():
    p = argparse.ArgumentParser(
        description="FMM3D's stfmm3d + lfmm3d against nadare.velocities (fmm) on one "
                    "configuration, 1 and 2 threads; the file's docstring says what and how.")
    p.add_argument("--n", type=float, default=1e5)
    p.add_argument("--eps", type=float, default=1e-3)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--radius", type=float, default=1e-3)
    p.add_argument("--polydispersity", type=float, default=0.0)
    p.add_argument("--points", help="CSV x,y,z,radius,fx,fy,fz")
    p.add_argument("--write-points")
    p.add_argument("--threads", default="1,2")
    p.add_argument("--reps", type=int, default=3)
    p.add_argument("--rows", type=int, default=200)
    p.add_argument("--build", action="append", default=[],
                   help="NAME=PYTHON: an interpreter whose fmm3dpy to time (repeatable); "
                        "default: this one, named 'this'")
    p.add_argument("--nadare-site", default="",
                   help="a site-packages holding nadare (`pip install ./python` in a "
                        "virtual environment), appended to sys.path")
    p.add_argument("--no-nadare", action="store_true")
    p.add_argument("--wait-idle", type=float, default=0.0,
                   help="before each worker wait up to this many seconds for the CPUs to be "
                        ">= 90%% idle (a shared machine); the idle share seen is printed")
    p.add_argument("--combine", nargs="+", metavar="CSV",
                   help="instead: the best seconds per build, call and thread count over "
                        "these --out files (runs on the same points), and the ratios")
    p.add_argument("--out")
    p.add_argument("--worker", help=argparse.SUPPRESS)
    p.add_argument("--result", help=argparse.SUPPRESS)
    a = p.parse_args()
    if a.worker:
        return worker(a)
    if a.combine:
        return combine(a.combine)

    if a.points:
        pos, rad, f = read_points(a.points)
    else:
        pos, rad, f = make_spheres(int(a.n), a.radius, a.polydispersity, a.seed)
    if a.write_points:
        write_points(a.write_points, pos, rad, f)
    n = len(rad)
    rng = np.random.default_rng(a.seed + 1)
    rows = np.sort(rng.choice(n, min(a.rows, n), replace=False))
    st_ref, a2_ref = direct_rows(pos, rad, f, rows)
    builds = [b.split("=", 1) for b in a.build] or [["this", sys.executable]]
    threads = [int(t) for t in a.threads.split(",")]

    lines = []

    def emit(s):
        print(s, flush=True)
        lines.append(s)

    emit(f"# cpu: {cpu()}; cores: {os.cpu_count()}; n = {n}; eps = {a.eps}; seed = {a.seed}; "
         f"radii {rad.min():.6g}..{rad.max():.6g}; rows checked: {len(rows)}; reps: {a.reps}; "
         f"load average at start: {os.getloadavg()[0]:.2f}")
    emit("build,code,call,threads,n,eps,seconds,all_seconds,sampled_rel_error,note")
    tmp = tempfile.mkdtemp(prefix="fmm3d-bench-")
    atexit.register(shutil.rmtree, tmp, True)
    inp = os.path.join(tmp, "in.npz")
    np.savez(inp, pos=pos, rad=rad, f=f, rows=rows)
    nadare_ref = None
    ratios = []
    for name, python in builds:
        for t in threads:
            env = dict(os.environ, OMP_NUM_THREADS=str(t), RAYON_NUM_THREADS=str(t),
                       OPENBLAS_NUM_THREADS=str(t), OMP_PROC_BIND="false")
            res_path = os.path.join(tmp, f"{name}-{t}.npz")
            idle = wait_idle(a.wait_idle) if a.wait_idle > 0 else idle_fraction(1.0)
            emit(f"# {name}, {t} threads: CPUs {100 * idle:.0f}% idle just before "
                 f"(load average {os.getloadavg()[0]:.2f})")
            cmd = [python, os.path.abspath(__file__), "--worker", inp, "--result", res_path,
                   "--eps", repr(a.eps), "--reps", str(a.reps), "--nadare-site", a.nadare_site]
            if a.no_nadare:
                cmd.append("--no-nadare")
            run = subprocess.run(cmd, env=env, capture_output=True, text=True)
            if run.returncode:
                sys.exit(f"worker {name} {t} failed:\n{run.stderr}")
            res = json.loads(run.stdout.strip().splitlines()[-1])
            got = np.load(res_path)
            fmt = lambda xs: " ".join(f"{x:.4f}" for x in xs)
            note = f"cpu/wall {res['stfmm3d_cpu']:.2f}; libgomp loaded: {res['libgomp_loaded']}; {res['fmm3dpy']}"
            emit(f"{name},fmm3d,stfmm3d,{t},{n},{a.eps},{res['stfmm3d']:.4f},{fmt(res['stfmm3d_all'])},"
                 f"{rel(got['st'], st_ref):.2e},{note}")
            emit(f"{name},fmm3d,lfmm3d,{t},{n},{a.eps},{res['lfmm3d']:.4f},{fmt(res['lfmm3d_all'])},"
                 f"{rel(got['a2'], a2_ref):.2e},cpu/wall {res['lfmm3d_cpu']:.2f}; dipoles pg=2 nd={res['nd']}")
            total = np.array(res["stfmm3d_all"]) + np.array(res["lfmm3d_all"])
            fm = res["stfmm3d"] + res["lfmm3d"]
            emit(f"{name},fmm3d,stfmm3d+lfmm3d,{t},{n},{a.eps},{fm:.4f},{fmt(total)},"
                 f"{rel(got['st'] + got['a2'], st_ref + a2_ref):.2e},sum of the two best")
            if "nadare" in res:
                if nadare_ref is None:
                    s, q = direct_rows(pos, rad, got["nadare_f"], rows)
                    nadare_ref = s + q
                emit(f"{name},nadare,velocities fmm,{t},{n},{a.eps},{res['nadare']:.4f},"
                     f"{fmt(res['nadare_all'])},{rel(got['nadare_pair'], nadare_ref):.2e},"
                     f"cpu/wall {res['nadare_cpu']:.2f}; whole call; its own (gravity) forces")
                emit(f"{name},nadare,velocities stokes-drag,{t},{n},{a.eps},{res['drag']:.4f},"
                     f"{fmt(res['drag_all'])},,cpu/wall {res['drag_cpu']:.2f}; the call without the pair sum")
                ratios.append((name, t, fm, res["nadare"], res["nadare"] - res["drag"]))
            elif "nadare_missing" in res and not a.no_nadare:
                emit(f"# {name} {t}: nadare not importable ({res['nadare_missing']})")
    emit(f"# load average at end: {os.getloadavg()[0]:.2f}")
    if ratios:
        emit("build,threads,fmm3d_seconds,nadare_seconds,fmm3d_over_nadare,"
             "nadare_less_drag_seconds,fmm3d_over_nadare_less_drag")
        for name, t, fm, nv, nl in ratios:
            emit(f"{name},{t},{fm:.4f},{nv:.4f},{fm / nv:.2f},{nl:.4f},{fm / nl:.2f}")
    if a.out:
        with open(a.out, "w") as fh:
            fh.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
