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
    run,
    summary,
)


def velocities(scene, positions, radii):
    """Forces and velocities, each (N, 3) float64, of spheres at `positions`
    (N, 3) with `radii` (N,), SI, for the scene in `scene` (TOML text); what
    `nadare velocities` computes, bit for bit. Any array-like of numbers is
    taken (lists, ints, float32 are converted to float64)."""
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
