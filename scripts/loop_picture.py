"""The sealed loop in pictures (docs/loop.md), from a real run:

    target/release/tubepump run --scene paper_loop --t-end 3 --set threads=1 \
        --csv docs/loop/paper_loop_f4_dp0.csv --save-state STATE.json
    target/release/tubepump scene paper_loop > SCENE.json
    .venv/bin/python scripts/loop_picture.py STATE.json docs/loop/paper_loop_f4_dp0.csv SCENE.json docs/loop/

(The CSV in docs/loop/ keeps every 5th row of the run's: `awk 'NR == 1 || NR % 5 == 2'`.)
Writes loop_geometry.png (the tube and the baffle in the x-z plane through the
axis, with u_z and the in-plane velocity of the saved state) and loop_flow.png
(Q_loop, its cycle means, and the station fluxes' cycle means against time).
"""
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    names = [h.split(" ")[0] for h in rows[0]]
    data = np.array([[float(v) for v in r] for r in rows[1:]])
    return {n: data[:, i] for i, n in enumerate(names)}


def main(state_path, csv_path, scene_path, out_dir):
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    s = json.load(open(state_path))
    nx, ny, nz = s["nx"], s["ny"], s["nz"]
    u = np.array(s["u"]).reshape(3, nx, ny, nz)
    pts = np.array(s["points"])
    d = read_csv(csv_path)
    scene = json.load(open(scene_path))
    lx, lz = scene["Lx"], scene["Lz"]
    h = lx / nx
    j = ny // 2
    x = np.arange(nx) * h
    z = np.arange(nz) * h
    # the tube's M1 x M2 points come first, the baffle's after them (docs/state.md)
    n_tube = scene["M1"] * scene["M2"]
    tube, baffle = pts[:n_tube], pts[n_tube:]
    near = lambda p: np.abs(p[:, 1] - j * h) < 0.5 * h  # noqa: E731

    fig, ax = plt.subplots(figsize=(12, 3.6))
    vmax = np.percentile(np.abs(u[2, :, j, :]), 99)
    im = ax.pcolormesh(z, x, u[2, :, j, :], cmap="RdBu_r", vmin=-vmax, vmax=vmax, shading="auto")
    step = 2
    ax.quiver(z[::step], x[::step], u[2, ::step, j, ::step], u[0, ::step, j, ::step], scale=vmax * 40, width=0.0015)
    t, b = tube[near(tube)], baffle[near(baffle)]
    ax.plot(t[:, 2], t[:, 0], ".", ms=1.5, color="k", label="tube wall (points near y = Ly/2)")
    ax.plot(b[:, 2], b[:, 0], ".", ms=2.5, color="tab:green", label=f"baffle ({len(baffle)} points, z = {np.mean(baffle[:, 2]):.3f} cm)")
    ax.set_xlim(0, lz)
    ax.set_ylim(0, lx)
    ax.set_xlabel("z [cm]")
    ax.set_ylabel("x [cm]")
    ax.set_title(f"sealed loop, x-z plane through the axis at t = {s['t']:.3f} s: u_z [cm/s] and (u_z, u_x) arrows; the loop runs left chamber -> tube -> right chamber -> z = Lz = 0")
    ax.title.set_fontsize(9)
    fig.colorbar(im, ax=ax, label="u_z [cm/s]")
    ax.legend(loc="lower right", fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "loop_geometry.png", dpi=130)

    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(d["t"], d["loop_flow"], lw=0.5, color="0.6", label="Q_loop = Lx Ly mean(u_z)")
    ax.plot(d["t"], d["mean_loop_flow"], color="k", label="(1/t) int Q_loop dt")
    # one point per complete cycle: the cycle means, where they change
    change = np.flatnonzero(np.diff(d["cycles"]) > 0) + 1
    ax.plot(d["t"][change], d["cycle_loop_flow"][change], "o", color="tab:red", ms=4, label="Q_loop, cycle means")
    stations = [k for k in d if k.startswith("cycle_mean_flux_")]
    for k in stations:
        ax.plot(d["t"][change], d[k][change], "-", lw=0.8, label=f"lumen flux at z = {k.split('_')[-1].lstrip('z')} cm, cycle means")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_ylim(np.percentile(d["loop_flow"], 1) * 1.1, np.percentile(d["loop_flow"], 99) * 1.1)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("flow [cm^3/s]")
    ax.set_title("paper_loop, f = 4 Hz, a = 0.64 cm, d = 0.5, dp = 0")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(out / "loop_flow.png", dpi=130)
    last = change[-1]
    print(f"t = {d['t'][-1]:.3f} s: mean Q_loop {d['mean_loop_flow'][-1]:.4f}, last cycle {d['cycle_loop_flow'][last]:.4f} cm3/s; "
          + ", ".join(f"{k.split('_')[-1]}: {d[k][last]:.4f}" for k in stations)
          + f"; baffle dz mean {d['baffle_dz_mean'][-1]:.2e} min {d['baffle_dz_min'][-1]:.2e} max {d['baffle_dz_max'][-1]:.2e} cm")


if __name__ == "__main__":
    main(*sys.argv[1:5])
