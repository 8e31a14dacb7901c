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
    velocities,
)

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
