"""nadare (雪崩, "avalanche") from Python: avalanches of light spheres in a
viscous fluid with Rotne-Prager-Yamakawa hydrodynamics, numpy in and numpy
out, the same Rust library as the `nadare` command line underneath.

    import nadare, numpy as np
    forces, velocities = nadare.velocities(scene_toml, positions, radii)
    out = nadare.run(preset="line-small", out="runs/line")
    frames = nadare.read_frames(out)          # list of dicts of arrays
    table = nadare.summary(out)               # summary.csv's columns
    found = nadare.analyze(out)               # heads / pile, head, tail, angle

Errors are `nadare.Error` (a `ValueError`), with the command line's message.
"""

import os

import numpy as np

from . import _nadare
from ._nadare import (
    Error,
    __version__,
    analyze,
    integrators,
    presets,
    read_frames,
    resume,
    summary,
)


def _scene_text(scene):
    """The scene's TOML text; a path given instead is refused with a hint."""
    looks_like_path = isinstance(scene, str) and "\n" not in scene and scene.strip().endswith(".toml")
    if isinstance(scene, os.PathLike) or looks_like_path:
        raise Error(f"scene: takes a scene's TOML text, not a path; for a file pass open({str(scene)!r}).read()")
    return scene


def run(scene=None, *, preset=None, out, threads=None, progress=True, allow_overlap=False, checkpoint_every=1):
    return _nadare.run(
        None if scene is None else _scene_text(scene),
        preset=preset,
        out=out,
        threads=threads,
        progress=progress,
        allow_overlap=allow_overlap,
        checkpoint_every=checkpoint_every,
    )


run.__doc__ = _nadare.run.__doc__


def velocities(scene, positions, radii):
    """Forces and velocities, each (N, 3) float64, of spheres at `positions`
    (N, 3) with `radii` (N,), SI, for the scene in `scene` (TOML text); what
    `nadare velocities` computes, bit for bit. Any array-like of numbers is
    taken (lists, ints, float32 are converted to float64)."""
    scene = _scene_text(scene)
    positions = np.asarray(positions, dtype=np.float64)
    radii = np.asarray(radii, dtype=np.float64)
    if positions.ndim != 2 or radii.ndim != 1:
        raise Error(f"positions: shape {list(positions.shape)} and radii: shape {list(radii.shape)}; need (N, 3) and (N,)")
    return _nadare.velocities(scene, positions, radii)


__all__ = [
    "Error",
    "__version__",
    "analyze",
    "integrators",
    "presets",
    "read_frames",
    "resume",
    "run",
    "summary",
    "velocities",
]
