"""The coupled operating point against the pump curve and the bed's line dp = R Q
(docs/coupling.md). On one scene (default fast_loop): the pump alone at a few
fixed heads (its curve, cycle means over the window), then TubePump + Windkessel
in the fmpy master and in libcosim (Jacobi, step H). Writes
docs/coupling/operating_point.json and prints the table of docs/coupling.md.

    .venv/bin/python scripts/examples/operating_point.py [--scene fast_loop] [--t-end 4] [--window 2] [--heads 0,10,20]

The tolerance: a cycle mean's spread over the window (std of the cycle means,
sigma_Q, sigma_dp; over n cycles the mean's own uncertainty is sigma/sqrt(n))
plus the error of the curve's linear interpolation between measured heads
(bounded by the curvature seen across the three heads).
"""
import argparse
import json
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import cosim  # noqa: E402
import coupled_libcosim  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def pump_alone(scene, dp, t_end, window, H):
    p = cosim.pump(scene, pressure_head=dp)
    f = p.get("frequency")
    ts, qs = [0.0], [p.get("loop_flow")]
    for k in range(int(round(t_end / H))):
        p.step(H)
        ts.append((k + 1) * H)
        qs.append(p.get("loop_flow"))
    p.free()
    m = cosim.cycle_means(np.array(ts), np.array(qs), f, t_end - window)
    return f, m


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", default="fast_loop")
    ap.add_argument("--t-end", type=float, default=4.0)
    ap.add_argument("--window", type=float, default=2.0)
    ap.add_argument("--heads", default="0,10,20")
    ap.add_argument("--H", type=float, default=0.01)
    ap.add_argument("--C", type=float, default=0.05)
    ap.add_argument("--R", type=float, default=10.0)
    ap.add_argument("--out", default=str(ROOT / "docs" / "coupling" / "operating_point.json"))
    a = ap.parse_args()
    out = {"scene": a.scene, "t_end": a.t_end, "window": a.window, "H": a.H, "C": a.C, "R": a.R, "curve": [], "coupled": {}}
    for dp in [float(x) for x in a.heads.split(",")]:
        f, m = pump_alone(a.scene, dp, a.t_end, a.window, a.H)
        out["curve"].append({"dp": dp, "Q": m.mean(), "spread": m.std(), "cycles": len(m)})
        print(f"curve: dp = {dp:6.2f} dyne/cm2: Q = {m.mean():.4f} +- {m.std():.4f} cm3/s ({len(m)} cycles)", flush=True)
    p, w = cosim.pump(a.scene), cosim.windkessel(C=a.C, R=a.R)
    r = cosim.explicit(p, w, a.H, a.t_end)
    p.free()
    w.free()
    t, q, dp = coupled_libcosim.run(a.H, a.C, a.R, a.t_end, directory="/tmp/osp_operating_point")
    masters = {"fmpy": (r["t"], r["Q"], r["dp"]), "libcosim": (np.concatenate([[0.0], t]), np.concatenate([[r["Q"][0]], q]), np.concatenate([[r["dp"][0]], dp]))}
    dQ = [c["Q"] for c in out["curve"]]
    heads = [c["dp"] for c in out["curve"]]
    for name, (tt, qq, pp) in masters.items():
        qm, pm = cosim.cycle_means(tt, qq, f, a.t_end - a.window), cosim.cycle_means(tt, pp, f, a.t_end - a.window)
        q_curve = float(np.interp(pm.mean(), heads, dQ))
        # the bed's balance over the window: mean Q - mean dp / R = C (dp(end) - dp(start)) / window
        # (the compliance's filling; 0 in a strictly periodic state)
        t0 = a.t_end - a.window
        w0, w1 = float(np.interp(t0, tt, pp)), float(pp[-1])
        storage = a.C * (w1 - w0) / a.window
        out["coupled"][name] = {"Q": qm.mean(), "Q_spread": qm.std(), "dp": pm.mean(), "dp_spread": pm.std(), "cycles": len(qm), "Q_curve_at_dp": q_curve, "dp_over_RQ": pm.mean() / (a.R * qm.mean()), "storage": storage}
        print(f"{name}: Q = {qm.mean():.4f} +- {qm.std():.4f} cm3/s, dp = {pm.mean():.4f} +- {pm.std():.4f}; curve at that dp: {q_curve:.4f}; dp/(R Q) = {pm.mean() / (a.R * qm.mean()):.4f}; "
              f"Q - dp/R = {qm.mean() - pm.mean() / a.R:.4f} against the compliance's filling C d(dp)/window = {storage:.4f}", flush=True)
    # curvature: how far the middle head sits off the chord of the outer two
    if len(heads) >= 3:
        chord = np.interp(heads[1], [heads[0], heads[2]], [dQ[0], dQ[2]])
        out["interpolation_error"] = abs(dQ[1] - chord)
    pathlib.Path(a.out).write_text(json.dumps(out, indent=1))
    cosim.cleanup()


if __name__ == "__main__":
    main()
