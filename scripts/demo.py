#!/usr/bin/env python3
"""TubePump.fmu through fmpy: the `fast` scene pumped at 4 Hz for a few seconds.
Prints the net flow and writes build/demo.png (flow and wall displacement against time).

Usage: python scripts/demo.py [--fmu build/TubePump.fmu] [--stop-time 3] [--png build/demo.png]
"""
import argparse
import pathlib
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from fmpy import simulate_fmu  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--fmu", default=str(ROOT / "build" / "TubePump.fmu"))
    p.add_argument("--stop-time", type=float, default=3.0, help="simulated seconds (default 3)")
    p.add_argument("--png", default=str(ROOT / "build" / "demo.png"))
    args = p.parse_args()

    outputs = ["net_flow", "mean_net_flow", "cycle_net_flow", "wall_displacement", "target_displacement"]
    wall_clock = time.time()
    # `fast` is coarse: fine for a demo, not for quantitative flow (use `paper`).
    r = simulate_fmu(
        args.fmu,
        stop_time=args.stop_time,
        output_interval=0.01,
        start_values={"scene": "fast", "frequency": 4.0},
        output=outputs,
    )
    wall_clock = time.time() - wall_clock
    t = r["time"]
    print(f"TubePump.fmu, scene fast, f = 4 Hz, a = 0.64 cm, d = 0.5: {args.stop_time} s simulated in {wall_clock:.1f} s")
    print(f"  net flow at the right end, time average since t = 0: {r['mean_net_flow'][-1]:+.4f} cm^3/s")
    print(f"  net flow over the last complete cycle:              {r['cycle_net_flow'][-1]:+.4f} cm^3/s")
    print(f"  instantaneous flow at t = {t[-1]:.2f} s:                  {r['net_flow'][-1]:+.4f} cm^3/s")

    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    ax1.plot(t, r["net_flow"], lw=0.8, label="net_flow (instantaneous)")
    ax1.plot(t, r["mean_net_flow"], lw=1.6, label="mean_net_flow (time average)")
    ax1.step(t, r["cycle_net_flow"], where="post", lw=1.2, label="cycle_net_flow (last cycle)")
    ax1.axhline(0.0, color="k", lw=0.5)
    ax1.set_ylabel("flow at the right end [cm$^3$/s]")
    ax1.legend(loc="best", fontsize=8)
    ax2.plot(t, r["wall_displacement"], label="wall_displacement")
    ax2.plot(t, r["target_displacement"], "--", label="target_displacement")
    ax2.set_xlabel("time [s]")
    ax2.set_ylabel("inward displacement [cm]")
    ax2.legend(loc="best", fontsize=8)
    fig.suptitle("TubePump.fmu (fmpy): scene fast, f = 4 Hz")
    fig.tight_layout()
    pathlib.Path(args.png).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.png, dpi=120)
    print(f"  plot: {args.png}")


if __name__ == "__main__":
    main()
