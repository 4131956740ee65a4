"""The bed's volume balance and the coupled operating point with the pump's flow
handed over as the last substep's sample (`loop_flow`) or as the step mean
(`step_loop_flow`), at a few communication steps H (docs/coupling.md
"Step-mean flows"). Windkessel with C_v = 0 and no source, so everything the
pump moves is stored in C or drained through R.

The balance at the end of the run: the pump's volume (its own integral of
Q_loop over every substep, mean_loop_flow x t) against what the bed holds: C p_a,
the volume drained through R (the exact integral of p_a/R over each step with
the flow held: p_a relaxes to q R with time constant R C) and the last value
not yet handed over (the Jacobi exchange hands a step's flow on at the next
step: H q_last).

    .venv/bin/python scripts/examples/step_mean_balance.py [--scene fast_loop] [--t-end 3] [--window 2] [--H 0.01,0.05] [--C 0.05] [--R 10] [--out docs/coupling/step_mean.json]
"""
import argparse
import json
import math
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import cosim  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def run(scene, exchange, H, t_end, window, C, R):
    p, w = cosim.pump(scene), cosim.windkessel(C=C, R=R)
    try:
        f = p.get("frequency")
        conns = (("pump", exchange, "windkessel", "flow"), ("windkessel", "pressure_head", "pump", "pressure_head"))
        r = cosim.explicit(p, w, H, t_end, record=["arterial_pressure"], connections=conns)
        pumped = p.get("mean_loop_flow") * p.t
    finally:
        p.free()
        w.free()
    q, pa, tau = r["Q"], r["arterial_pressure"], R * C
    # step k holds q[k] from pa[k]
    drained = float(np.sum(q[:-1] * H + (pa[:-1] - q[:-1] * R) * tau * -math.expm1(-H / tau) / R))
    stored, in_transit = C * pa[-1], H * q[-1]
    qm = cosim.cycle_means(r["t"], q, f, t_end - window)
    pm = cosim.cycle_means(r["t"], r["dp"], f, t_end - window)
    return {
        "exchange": exchange, "H": H, "pumped": pumped, "stored": stored, "drained": drained, "in_transit": in_transit,
        "miss": pumped - (stored + drained + in_transit),
        "Q": qm.mean(), "Q_spread": qm.std(), "dp": pm.mean(), "dp_spread": pm.std(), "cycles": len(qm),
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", default="fast_loop")
    ap.add_argument("--t-end", type=float, default=3.0)
    ap.add_argument("--window", type=float, default=2.0)
    ap.add_argument("--H", default="0.01,0.05")
    ap.add_argument("--C", type=float, default=0.05)
    ap.add_argument("--R", type=float, default=10.0)
    ap.add_argument("--out", default=str(ROOT / "docs" / "coupling" / "step_mean.json"))
    a = ap.parse_args()
    rows = []
    for H in [float(x) for x in a.H.split(",")]:
        for exchange in ("loop_flow", "step_loop_flow"):
            x = run(a.scene, exchange, H, a.t_end, a.window, a.C, a.R)
            rows.append(x)
            print(f"H = {H:g} s, {exchange}: pumped {x['pumped']:.9f} cm3; stored {x['stored']:.9f} + drained {x['drained']:.9f} + not yet handed {x['in_transit']:.9f}; "
                  f"miss {x['miss']:.3e} cm3; Q = {x['Q']:.4f} +- {x['Q_spread']:.4f} cm3/s, dp = {x['dp']:.4f} +- {x['dp_spread']:.4f} dyne/cm2 ({x['cycles']} cycles)", flush=True)
    out = {"scene": a.scene, "t_end": a.t_end, "window": a.window, "C": a.C, "R": a.R, "runs": rows}
    pathlib.Path(a.out).write_text(json.dumps(out, indent=1))
    cosim.cleanup()


if __name__ == "__main__":
    main()
