"""Momentum budget of the fluid on `fast`: what moves the whole box (docs/method.md 3)."""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

out = Path(sys.argv[1])
# fast: 16x16x128 nodes of h = 0.25 cm, rho = 1: fluid mass 512 g
MASS = 4.0 * 4.0 * 32.0 * 1.0


def load(adv):
    with open(out / f"fast_{adv}.csv") as f:
        rows = list(csv.DictReader(f))
    col = lambda name: np.array([float(r[next(k for k in r if k.split(" [")[0] == name)]) for r in rows])
    return {k: col(k) for k in ["t", "mean_uz", "wall_impulse_z", "advection_impulse_z"]} | {
        "mean_flux": {k.split(" [")[0]: float(rows[-1][k]) for k in rows[-1] if k.startswith("mean_flux_")},
        "pumping": {k.split(" [")[0]: float(rows[-1][k]) for k in rows[-1] if k.startswith("pumping_flux_")},
    }


fig, ax = plt.subplots(1, 2, figsize=(11, 4))
lines = ["| advection | box-mean u_z at 20 s [cm/s] | from the wall | from advection | mean over 15-20 s [cm/s] | from the wall | from advection | mean net flow at 20 s, 5 stations [cm3/s] |",
         "|---|---:|---:|---:|---:|---:|---:|---|"]
for adv, style in [("upwind", "r"), ("upwind_momentum_conserving", "b")]:
    d = load(adv)
    # the fluid's momentum is exactly the sum of the two impulses (a test), so
    # the box-mean velocity splits into their shares
    wall = d["wall_impulse_z"] / MASS
    adv_part = d["advection_impulse_z"] / MASS
    ax[0].plot(d["t"], d["mean_uz"], style + "-", label=f"{adv}: mean u_z")
    ax[0].plot(d["t"], wall, style + "--", lw=0.8, label=f"{adv}: wall force share")
    ax[0].plot(d["t"], adv_part, style + ":", lw=0.8, label=f"{adv}: advection share")
    flows = ", ".join(f"{v:+.3f}" for v in d["mean_flux"].values())
    late = d["t"] >= 15.0
    lines.append(
        f"| {adv} | {d['mean_uz'][-1]:+.4f} | {wall[-1]:+.4f} | {adv_part[-1]:+.4f} "
        f"| {d['mean_uz'][late].mean():+.4f} | {wall[late].mean():+.4f} | {adv_part[late].mean():+.4f} | {flows} |"
    )
    x = np.arange(len(d["mean_flux"])) + (0.2 if adv == "upwind" else -0.2)
    ax[1].bar(x, list(d["mean_flux"].values()), width=0.4, color=style, alpha=0.6, label=adv)
    ax[1].set_xticks(np.arange(len(d["mean_flux"])), [k.removeprefix("mean_flux_") for k in d["mean_flux"]])
ax[0].set_xlabel("t [s]")
ax[0].set_ylabel("cm/s")
ax[0].set_title("box-mean u_z and its two sources (fast, 4 Hz)")
ax[0].legend(fontsize=7)
ax[1].set_title("mean net flow at the five stations, t = 20 s")
ax[1].set_ylabel("cm3/s")
ax[1].legend(fontsize=7)
fig.tight_layout()
fig.savefig(out / "drift.png", dpi=110)
(out / "drift.md").write_text("\n".join(lines) + "\n")
print("\n".join(lines))
