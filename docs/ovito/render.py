"""Open a nadare trajectory in OVITO and render its last frame.

    pip install ovito      # and, without a GPU, Debian's mesa-vulkan-drivers
    python docs/ovito/render.py DIR/trajectory.lammpstrj OUT.png

OVITO reads nadare's LAMMPS dump (ITEM: TIME, columns id type radius x y
z vx vy vz fx fy fz) as it is: the radius column sizes each sphere. The
picture: the last frame seen from downslope and above, spheres coloured by
their along-slope velocity (Velocity.Y over its 1st to 99th percentile:
blue the fastest downslope, red the slowest). It prints what OVITO read,
so a missing column shows.
"""
import sys

import numpy as np
from ovito.io import import_file
from ovito.modifiers import ColorCodingModifier
from ovito.vis import TachyonRenderer, Viewport

path, out = sys.argv[1], sys.argv[2]
pipeline = import_file(path)
frames = pipeline.source.num_frames
data = pipeline.compute(frames - 1)
radius = np.asarray(data.particles["Radius"])
print(f"{frames} frames; the last: {data.particles.count} spheres, properties {list(data.particles.keys())}")
print(f"radius {radius.min():.4e} to {radius.max():.4e} m")
# The colour scale spans the middle 98 % of the speeds: a few fast spheres
# would otherwise wash out the rest.
vy = np.asarray(data.particles["Velocity"])[:, 1]
lo, hi = np.percentile(vy, [1, 99])
pipeline.modifiers.append(
    ColorCodingModifier(property="Velocity.Y", gradient=ColorCodingModifier.BlueWhiteRed(), start_value=lo, end_value=hi)
)
pipeline.add_to_scene()
pipeline.source.data.cell.vis.enabled = False
# Orthographic, from downslope and above, the layer's width filling the
# picture (fov: half the visible height, in metres).
size = (2000, 600)
position = np.asarray(data.particles["Position"])
width = np.ptp(position[:, 0])
viewport = Viewport(
    type=Viewport.Type.Ortho,
    camera_dir=(0.0, 1.0, -0.6),
    camera_pos=tuple(position.mean(axis=0)),
    fov=0.55 * width * size[1] / size[0],
)
viewport.render_image(filename=out, size=size, frame=frames - 1, renderer=TachyonRenderer())
print("wrote", out)
