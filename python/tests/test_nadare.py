"""The Python interface against the command line it wraps: the same bits,
the same errors, and runs that survive Ctrl-C.

The command line is `target/release/nadare` of this checkout (`cargo build
--release`), or the binary that NADARE_BIN names.
"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import nadare

ROOT = Path(__file__).resolve().parents[2]

# 40 spheres in the top view: a run of ten frames in well under a second.
TOP = """
[initial]
kind = "circle"
count = 40
disk_radius = 0.012
seed = 3
[run]
t_end = 2e-4
output_interval = 2e-5
"""

# 300 spheres, 100 frames: a few seconds, long enough to interrupt.
LONG = """
[initial]
kind = "circle"
count = 300
disk_radius = 0.03
[run]
t_end = 3e-3
output_interval = 3e-5
"""

PILE = '[scene]\nplane = "3d"\n[hydrodynamics]\nmobility = "rpy-wall"\n'


def cli():
    path = Path(os.environ.get("NADARE_BIN", ROOT / "target" / "release" / "nadare"))
    if not path.is_file():
        pytest.fail(f"no nadare binary at {path}: run `cargo build --release` or set NADARE_BIN")
    return str(path)


def spheres(n, seed, flat):
    """Random spheres that may touch: on z = 0, or above the slope."""
    rng = np.random.default_rng(seed)
    radii = 1e-3 * rng.uniform(0.8, 1.25, n)
    pos = np.column_stack([rng.uniform(-0.01, 0.01, n), rng.uniform(-0.01, 0.01, n), np.zeros(n)])
    if not flat:
        pos[:, 2] = radii + rng.uniform(0.0, 0.01, n)
    return pos, radii


def test_the_interface_is_there_and_lists_what_the_command_line_lists():
    for name in ["velocities", "run", "resume", "read_frames", "summary", "analyze", "presets", "integrators"]:
        assert callable(getattr(nadare, name)), name
    assert issubclass(nadare.Error, ValueError)
    listed = subprocess.run([cli(), "integrators"], capture_output=True, text=True, check=True).stdout
    assert nadare.integrators() == [line.split()[0] for line in listed.splitlines()]
    presets = nadare.presets()
    names = subprocess.run([cli(), "presets"], capture_output=True, text=True, check=True).stdout
    assert list(presets) == [line.split()[0] for line in names.splitlines()[1:]]
    line = presets["line-small"]
    assert line["starter"].startswith("band") and line["count"] > 0 and line["integrator"] in nadare.integrators()
    assert "[initial]" in line["scene"]


@pytest.mark.parametrize("scene,flat,seed", [(PILE, False, 5), ("", True, 6)])
def test_velocities_equal_the_command_lines_bit_for_bit(tmp_path, scene, flat, seed):
    pos, radii = spheres(200, seed, flat)
    # repr of a Python float: the shortest text that reads back to its bits.
    rows = "\n".join(",".join(repr(float(v)) for v in (*p, a)) for p, a in zip(pos, radii))
    (tmp_path / "p.csv").write_text("x,y,z,radius\n" + rows + "\n")
    (tmp_path / "s.toml").write_text(scene + '[initial]\nkind = "file"\npath = "p.csv"\n')
    text = subprocess.run([cli(), "velocities", str(tmp_path / "s.toml")], capture_output=True, text=True, check=True)
    table = np.loadtxt(text.stdout.splitlines(), delimiter=",", skiprows=1)
    assert np.array_equal(table[:, 1:4], pos)
    with pytest.warns(UserWarning, match="overlap each other or the slope by up to"):
        forces, velocities = nadare.velocities(scene, pos, radii)
    assert forces.shape == velocities.shape == (200, 3)
    assert forces.dtype == velocities.dtype == np.float64
    assert np.array_equal(forces, table[:, 5:8])
    assert np.array_equal(velocities, table[:, 8:11])
    assert np.abs(velocities).max() > 0.0


def test_any_array_of_numbers_is_taken_as_float64():
    pos, radii = spheres(5, 2, True)
    exact = nadare.velocities("", pos, radii)
    as_lists = nadare.velocities("", pos.tolist(), list(radii))
    assert all(np.array_equal(a, b) for a, b in zip(exact, as_lists))
    ints = nadare.velocities("", [[0, 0, 0], [0, 1, 0]], [0.1, 0.1])
    assert ints[1].dtype == np.float64 and ints[1].shape == (2, 3)
    with pytest.raises(nadare.Error, match=r"positions: shape \[3\]"):
        nadare.velocities("", [0.0, 0.0, 0.0], [1e-3])
    with pytest.warns(UserWarning, match="taken in SI"):
        nadare.velocities("[units]\nreduced = true\n", pos, radii)


def test_bad_input_raises_nadare_error_naming_the_key(tmp_path, monkeypatch):
    pos, radii = spheres(4, 1, True)
    monkeypatch.chdir(tmp_path)  # particle files are found from here
    (tmp_path / "pair.csv").write_text("x,y,z,radius\n0,0,0,1e-3\n0,1.8e-3,0,1e-3\n")
    with pytest.raises(nadare.Error, match="contact.stiffness"):
        nadare.velocities("[contact]\nstiffness = -1.0\n", pos, radii)
    with pytest.raises(nadare.Error, match="unknown field `planee`"):
        nadare.velocities('[scene]\nplanee = "3d"\n', pos, radii)
    with pytest.raises(nadare.Error, match=r"key `radii`.*3 radii for 4 positions"):
        nadare.velocities("", pos, radii[:3])
    with pytest.raises(nadare.Error, match=r"positions: shape \[4, 2\]"):
        nadare.velocities("", pos[:, :2], radii)
    with pytest.raises(nadare.Error, match=r"key `positions`.*sphere 0.*z = 0"):
        nadare.velocities("", pos + [0.0, 0.0, 1e-3], radii)
    with pytest.raises(nadare.Error, match="unknown preset `nope`; valid: demo"):
        nadare.run(preset="nope", out=str(tmp_path / "x"))
    with pytest.raises(nadare.Error, match="run.t_end"):
        nadare.run("[run]\nt_end = -1.0\n", out=str(tmp_path / "y"))
    with pytest.raises(nadare.Error, match=r"not a path; for a file pass open\('scene.toml'\).read\(\)"):
        nadare.run("scene.toml", out=str(tmp_path / "z"))
    with pytest.raises(nadare.Error, match="not a path"):
        nadare.velocities(tmp_path / "scene.toml", pos, radii)
    with pytest.raises(nadare.Error, match="threads: must be at least 1, got -1"):
        nadare.run(TOP, out=str(tmp_path / "w"), threads=-1)
    with pytest.raises(nadare.Error, match="allow_overlap = True"):
        nadare.run('[initial]\nkind = "file"\npath = "pair.csv"\n', out=str(tmp_path / "v"))
    with pytest.raises(nadare.Error, match="nowhere/run.toml: No such file"):
        nadare.resume(str(tmp_path / "nowhere"))
    with pytest.raises(nadare.Error, match="summary.csv"):
        nadare.summary(str(tmp_path))


def test_the_demo_reads_back_as_its_summary_and_final_state(tmp_path):
    out = nadare.run(out=str(tmp_path / "demo"), progress=False)
    frames = nadare.read_frames(out)
    table = nadare.summary(out)
    assert len(frames) == len(table["time"]) == 101
    assert np.array_equal([f["time"] for f in frames], table["time"])
    last = frames[-1]
    final = np.loadtxt(Path(out) / "final.csv", delimiter=",", skiprows=1)
    assert np.array_equal(last["id"], np.arange(1, 301))
    assert np.array_equal(last["position"], final[:, 1:4]) and np.array_equal(last["radius"], final[:, 4])
    assert last["velocity"].shape == last["force"].shape == (300, 3)
    # The command line's demo, to the bit; and its front, within what the
    # pair sum's two kernels part by (AVX-512 -0.1204409, the portable
    # lanes -0.12043988: 8.6e-6, docs/design.md).
    subprocess.run([cli(), "run", "--out", str(tmp_path / "cli")], capture_output=True, check=True)
    assert (Path(out) / "summary.csv").read_bytes() == (tmp_path / "cli" / "summary.csv").read_bytes()
    assert np.isclose(table["front_y"][-1], -1.204409e-1, rtol=1e-4)
    found = nadare.analyze(out)
    assert len(found["head_count"]) == len(found["time"]) == 101
    assert np.array_equal(found["time"], table["time"]) and found["head_count"][-1] >= 1
    assert (Path(out) / "analysis" / "front.csv").is_file()


def test_one_and_two_threads_give_the_same_bits(tmp_path):
    outs = [nadare.run(TOP, out=str(tmp_path / f"t{n}"), threads=n, progress=False) for n in (1, 2)]
    for name in ["trajectory.lammpstrj", "summary.csv", "final.csv"]:
        assert (Path(outs[0]) / name).read_bytes() == (Path(outs[1]) / name).read_bytes(), name
    a, b = (nadare.read_frames(o)[-1] for o in outs)
    assert all(np.array_equal(a[k], b[k]) for k in ["position", "velocity", "force"])
    threads = [(Path(o) / "run.toml").read_text() for o in outs]
    assert "threads = 1" in threads[0] and "threads = 2" in threads[1]


def test_ctrl_c_leaves_a_run_that_resumes_to_the_same_bytes(tmp_path):
    whole = nadare.run(LONG, out=str(tmp_path / "whole"), progress=False)
    out = tmp_path / "stopped"
    # A shell that starts jobs in the background ignores SIGINT for them,
    # and Python then installs no KeyboardInterrupt handler: restore it.
    script = (
        "import signal\nsignal.signal(signal.SIGINT, signal.default_int_handler)\n"
        f"import nadare\nnadare.run({LONG!r}, out={str(out)!r}, progress=False)\n"
    )
    child = subprocess.Popen([sys.executable, "-c", script], stderr=subprocess.PIPE, text=True)
    start = time.monotonic()
    while not (out / "checkpoint.bin").exists():
        assert time.monotonic() - start < 60, "no checkpoint appeared"
        time.sleep(0.002)
    time.sleep((time.time_ns() % 400) / 1000)
    assert child.poll() is None, "the run finished before it could be interrupted"
    child.send_signal(signal.SIGINT)
    _, err = child.communicate(timeout=60)
    assert child.returncode != 0 and "KeyboardInterrupt" in err, err
    assert "nadare: interrupted at t =" in err, err
    assert len(nadare.read_frames(out)) < 101
    nadare.resume(str(out), progress=False)
    for name in ["trajectory.lammpstrj", "summary.csv", "final.csv"]:
        assert (Path(whole) / name).read_bytes() == (out / name).read_bytes(), name
