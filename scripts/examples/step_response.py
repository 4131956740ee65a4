"""The loop's effective inertance L_eff and resistance R_p from the response of
Q_loop to a head step (docs/coupling.md). The pump runs at dp = 0 to t0; its FMU
state is saved; it runs on to t0 + T at dp = 0 (the control) and again from the
saved state with dp = step (the same forcing, so the difference is the response
alone, the pulsation cancels). With the lumped model L dQ/dt = -R_p (Q - Q_curve(0)) - dp:
  dQ(t) = -(step/R_p) (1 - exp(-t R_p/L)),
so the initial slope gives L = -step / (d dQ/dt at 0+) and the settled value R_p =
-step/dQ(inf). Prints both, the fluid column's own rho Lz/(Lx Ly) beside them,
and writes docs/coupling/step_response.{csv,png}.

    .venv/bin/python scripts/examples/step_response.py [--scene fast_loop] [--t0 1] [--T 1] [--step 5] [--H 0.001]
"""
import argparse
import json
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import cosim  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def run(p, H, T):
    ts, qs = [0.0], [p.get("loop_flow")]
    for k in range(int(round(T / H))):
        p.step(H)
        ts.append((k + 1) * H)
        qs.append(p.get("loop_flow"))
    return np.array(ts), np.array(qs)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", default="fast_loop")
    ap.add_argument("--t0", type=float, default=1.0)
    ap.add_argument("--T", type=float, default=1.0)
    ap.add_argument("--step", type=float, default=5.0)
    ap.add_argument("--H", type=float, default=0.001)
    ap.add_argument("--slope-window", type=float, default=0.004, help="s over which the initial slope is fitted")
    a = ap.parse_args()
    p = cosim.pump(a.scene)
    run(p, 0.01, a.t0)
    saved = p.save()
    t, q0 = run(p, a.H, a.T)
    p.restore(saved)
    p.set(pressure_head=a.step)
    _, q1 = run(p, a.H, a.T)
    dq = q1 - q0
    m = t <= a.slope_window + 1e-12
    slope = np.polyfit(t[m], dq[m], 1)[0]
    L = -a.step / slope
    settled = dq[t >= a.T / 2].mean()
    R_p = -a.step / settled
    # the fluid column: rho Lz / (Lx Ly); the box from the scene in use
    scene = json.loads(p.fmu.getString([p.vr["scene_json"]])[0].decode())
    lx, ly, lz = scene["Lx"], scene["Ly"], scene["Lz"]
    L_col = scene["rho"] * lz / (lx * ly)
    tau = L / R_p
    print(f"{a.scene}: head step {a.step} dyne/cm2 at t0 = {a.t0} s: initial slope {slope:.4g} cm3/s2 over {a.slope_window} s -> L_eff = {L:.4g} g/cm4 "
          f"(fluid column rho Lz/(Lx Ly) = {L_col:.4g}); settled dQ = {settled:.4g} cm3/s over the last {a.T / 2} s -> R_p = {R_p:.4g} dyne.s/cm5; L_eff/R_p = {tau:.4g} s")
    out = ROOT / "docs" / "coupling"
    np.savetxt(out / "step_response.csv", np.column_stack([t, q0, q1, dq]), delimiter=",", header="t_after_step_s,Q_control,Q_step,dQ", comments="", fmt="%.6g")
    (out / "step_response.json").write_text(json.dumps({"scene": a.scene, "step": a.step, "t0": a.t0, "L_eff": L, "L_column": L_col, "R_p": R_p, "slope": slope, "settled": settled}, indent=1))
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 3.2))
    ax.plot(t, dq, "k", lw=1, label="Q(step) - Q(control)")
    ax.plot(t, -(a.step / R_p) * (1 - np.exp(-t / tau)), "r--", label=f"lumped: L = {L:.3g}, R_p = {R_p:.3g}")
    ax.set_xlabel("time after the head step (s)")
    ax.set_ylabel("dQ_loop (cm3/s)")
    ax.set_title(f"{a.scene}: response to a {a.step:g} dyne/cm2 head step")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "step_response.png", dpi=110)
    p.free()
    cosim.cleanup()


if __name__ == "__main__":
    main()
