"""A sweep over alpha = F_g / (k a), the model's one dimensionless group,
for a band of spheres across the slope (the paper's linear starter, top
view, in reduced units): the front against time and the number of heads
it breaks into.

    pip install ./python matplotlib
    python python/examples/sweep_alpha.py            # about 10 s on 2 cores

Writes its runs under `sweep-alpha/` and the figure `sweep-alpha/sweep-alpha.png`
(`--out DIR` to put them elsewhere).
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import nadare  # noqa: E402

# The paper's small spheres (radius 0.5 mm), a quarter of its band: 500
# spheres over 250 radii, 14 radii thick (area fraction 0.45, as the
# paper's), 32 flow times (the paper's). alpha = 1.9e-5 is the paper's spring.
SCENE = """
[units]
reduced = true
[contact]
alpha = {alpha}
[initial]
kind = "line"
count = 500
radius = 5e-4
band_length = 250.0
band_thickness = 14.0
seed = {seed}
[integrator]
kind = "mts"
dt = 0.08
tolerance = 0.1
[run]
t_end = 32.0
output_interval = 1.0
"""

ALPHAS = [1.9e-5, 2e-4, 2e-3, 1e-2]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="sweep-alpha", help="folder for the runs and the figure")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    out = Path(args.out)

    fig, (ax_front, ax_heads) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for alpha in ALPHAS:
        run = nadare.run(SCENE.format(alpha=alpha, seed=args.seed), out=str(out / f"alpha-{alpha:g}"))
        frames = nadare.read_frames(run)
        found = nadare.analyze(run)
        a = np.mean(frames[0]["radius"])
        flow_time = a / found["stokes_speed"]
        t = found["time"] / flow_time
        # The front: the mean of the 1 % most downslope centres, from where it started.
        front = -(found["front_y"] - found["front_y"][0]) / a
        label = f"alpha = {alpha:g}"
        ax_front.plot(t, front, label=label)
        ax_heads.plot(t, found["head_count"], drawstyle="steps-mid", label=label)
        spacing = 250.0 / max(found["head_count"][-1], 1)
        print(f"{label}: {found['head_count'][-1]} heads at the end, {spacing:.0f} radii apart; front moved {front[-1]:.0f} radii")

    ax_front.set(xlabel="time / (a / U0)", ylabel="front travel / a", title="front down the slope")
    ax_heads.set(xlabel="time / (a / U0)", ylabel="heads", title="heads across the band")
    for ax in (ax_front, ax_heads):
        ax.grid(alpha=0.3)
        ax.legend()
    fig.suptitle("500 spheres in a band across the slope, RPY (nadare from Python)")
    path = out / "sweep-alpha.png"
    fig.savefig(path, dpi=110)
    print(f"figure in {path}")


if __name__ == "__main__":
    main()
