"""Coupling stability of TubePump (fast_loop) + Windkessel (docs/coupling.md):
explicit (Jacobi) exchange at several communication steps H per bed (C, R),
beside the lumped estimate of coupling_theory.py (L_eff and R_p from
docs/coupling/step_response.json and the fast_loop pump curve of
docs/coupling/operating_point.json); then the iterated coupling (FMU states,
secant on the head) at steps where the explicit one fails. Writes
docs/coupling/stability.json, stability.md (the table) and stability.png.

    .venv/bin/python scripts/examples/coupling_stability.py [--quick]
    .venv/bin/python scripts/examples/coupling_stability.py --report-only   # the table from stability.json

A run is unstable when the head leaves TubePump's range (|dp| > 2e4 dyne/cm2, the
FMU refuses it: the master stops) or when the head's largest swing about its mean
over the run's second half is more than twice that of the same bed's reference
run (its shortest H, inside both estimates). The head swings even when stable:
the pump's instantaneous flow pulsates at the forcing frequency (some +-3 cm3/s
on fast_loop at 4 Hz), and a bed with R C shorter than the period passes that on
as R Q(t).
"""
import argparse
import json
import pathlib
import sys
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import cosim  # noqa: E402
import coupling_theory as theory  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUT = ROOT / "docs" / "coupling"

CASES = [
    # C (cm5/dyne), R (dyne.s/cm5), steps H (s), run length (s)
    (1e-4, 500.0, [0.005, 0.0075, 0.01, 0.015, 0.02, 0.03], 1.5),
    (1e-3, 2000.0, [0.02, 0.04, 0.05, 0.07, 0.1, 0.15], 2.0),
    (0.05, 10.0, [0.05, 0.1, 0.25], 1.5),
]
ITERATED = [(1e-4, 500.0, 0.02, 1.5), (1e-3, 2000.0, 0.1, 2.0)]


def swing(r, T):
    """The head's largest swing about its mean over the run's second half."""
    late = r["dp"][r["t"] >= T / 2]
    return float(np.abs(late - late.mean()).max())


def write_table(rows, it_rows, L, R_p, R_p_sr):
    """stability.md: each explicit run beside the lumped estimates, the sample's
    (Q(t_n) handed over) and the step mean's (what the masters hand: step_loop_flow)."""
    lines = ["| C (cm5/dyne) | R (dyne.s/cm5) | H (s) | explicit (Jacobi, step mean) | lumped \\|lambda\\|, step mean "
             "(R_p curve) | estimate H_max, step mean: R_p from curve / step response (s) | the same for the sample "
             "(s) |", "|---|---|---|---|---|---|---|"]
    for x in rows:
        C, R, H = x["C"], x["R"], x["H"]
        rho = theory.step_mean_radius(L, R_p, C, R, H)
        est = theory.max_stable_H_step_mean(L, R_p, C, R)
        est_sr = theory.max_stable_H_step_mean(L, R_p_sr, C, R)
        lines.append(f"| {C:g} | {R:g} | {H:g} | {'stable' if x['stable'] else '**unstable**'}: {x['note']} | "
                     f"{rho:.3f} | {est:.4g} / {est_sr:.4g} | {x['H_est']:.4g} / {x['H_est_step_response_Rp']:.4g} |")
    lines += ["", "| C | R | H (s) | iterated | trials per step (mean, max) | substeps per step, explicit | extra substeps per step | fixed-point factor (lumped) |", "|---|---|---|---|---|---|---|---|"]
    for x in it_rows:
        if "mean_trials" in x:
            lines.append(f"| {x['C']:g} | {x['R']:g} | {x['H']:g} | {'stable' if x['stable'] else 'unstable'}: swing {x['swing']:.4g} (reference {x['reference_swing']:.4g}) | {x['mean_trials']:.2f}, {x['max_trials']} | {x['substeps_per_step']:.0f} | {x['extra_substeps_per_step']:.0f} | {x['fixed_point_factor']:.2f} |")
        else:
            lines.append(f"| {x['C']:g} | {x['R']:g} | {x['H']:g} | failed: {x['note']} | | | | |")
    (OUT / "stability.md").write_text("\n".join(lines) + "\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="one step either side of each estimate")
    ap.add_argument("--report-only", action="store_true",
                    help="rewrite stability.md from stability.json (the lumped estimates recomputed)")
    a = ap.parse_args()
    if a.report_only:
        d = json.loads((OUT / "stability.json").read_text())
        write_table(d["explicit"], d["iterated"], d["L_eff"], d["R_p"], d["R_p_step_response"])
        return
    sr = json.loads((OUT / "step_response.json").read_text())
    op = json.loads((OUT / "operating_point.json").read_text())
    c = op["curve"]
    R_p = -(c[-1]["dp"] - c[0]["dp"]) / (c[-1]["Q"] - c[0]["Q"])
    L = sr["L_eff"]
    print(f"L_eff = {L:.4g} g/cm4 (step response), R_p = {R_p:.4g} dyne.s/cm5 (fast_loop curve, {c[0]['dp']:g}-{c[-1]['dp']:g} dyne/cm2); step response's R_p = {sr['R_p']:.4g}", flush=True)
    rows, traces = [], {}
    for C, R, steps, T in CASES:
        est = theory.max_stable_H(L, R_p, C, R)
        est_sr = theory.max_stable_H(L, sr["R_p"], C, R)
        ref = None
        for H in steps:
            p, w = cosim.pump(), cosim.windkessel(C=C, R=R)
            t0 = time.time()
            try:
                r = cosim.explicit(p, w, H, T)
                sw = swing(r, T)
                ref = sw if ref is None else ref
                growth = sw / ref
                stable = growth <= 2
                note = f"head swing {sw:.4g} dyne/cm2 = {growth:.2f} x the reference (H = {steps[0]:g})"
            except cosim.Diverged as e:
                stable, growth, note, r = False, None, f"diverged at t = {e.t:.3f} s: head out of range", None
            p.free()
            w.free()
            rho = theory.jacobi_radius(L, R_p, C, R, H)
            row = {"C": C, "R": R, "H": H, "T": T, "stable": bool(stable), "growth": growth, "note": note, "rho_theory": rho, "H_est": est, "H_est_step_response_Rp": est_sr, "cpu_s": time.time() - t0}
            rows.append(row)
            print(f"C = {C:g}, R = {R:g}, H = {H:g}: {'stable' if stable else 'UNSTABLE'} ({note}); lumped |lambda| = {rho:.3f}, estimate H_max = {est:.4g} s ({est_sr:.4g} with the step response's R_p)", flush=True)
            if r is not None and (C, R) != (0.05, 10.0):
                traces[f"explicit C={C:g} R={R:g} H={H:g}"] = (r["t"].tolist(), r["dp"].tolist())
    it_rows = []
    for C, R, H, T in ITERATED:
        p, w = cosim.pump(), cosim.windkessel(C=C, R=R)
        dt = 0.0005
        try:
            r = cosim.iterated(p, w, H, T, tol=1e-3)
            ref = next(x for x in rows if (x["C"], x["R"]) == (C, R) and x["growth"] is not None)
            ref_swing = float(ref["note"].split()[2])
            sw = swing(r, T)
            stable = sw <= 2 * ref_swing
            trials = r["trials"]
            row = {"C": C, "R": R, "H": H, "T": T, "stable": bool(stable), "swing": sw, "reference_swing": ref_swing, "mean_trials": float(trials.mean()), "max_trials": int(trials.max()),
                   "substeps_per_step": H / dt, "extra_substeps_per_step": (trials.mean() - 1) * H / dt,
                   "fixed_point_factor": theory.fixed_point_factor(L, R_p, C, R, H), "rho_implicit_theory": theory.implicit_radius(L, R_p, C, R, H)}
            traces[f"iterated C={C:g} R={R:g} H={H:g}"] = (r["t"].tolist(), r["dp"].tolist())
        except cosim.Diverged as e:
            row = {"C": C, "R": R, "H": H, "T": T, "stable": False, "note": str(e)}
        p.free()
        w.free()
        it_rows.append(row)
        print(f"iterated C = {C:g}, R = {R:g}, H = {H:g}: {row}", flush=True)
    (OUT / "stability.json").write_text(json.dumps({"L_eff": L, "R_p": R_p, "R_p_step_response": sr["R_p"], "explicit": rows, "iterated": it_rows}, indent=1, default=float))
    write_table(rows, it_rows, L, R_p, sr["R_p"])
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 3.6))
    for ax, (C, R) in zip(axes, [(1e-4, 500.0), (1e-3, 2000.0)]):
        for key, (t, dp) in traces.items():
            if f"C={C:g} R={R:g} " in key:
                ax.plot(t, dp, lw=1.2 if "iterated" in key else 0.8, label=key.split(" C=")[0] + " H=" + key.split("H=")[1])
        ax.set_yscale("symlog", linthresh=100)
        ax.set_title(f"C = {C:g} cm5/dyne, R = {R:g} dyne.s/cm5")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("head dp (dyne/cm2)")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(OUT / "stability.png", dpi=110)
    cosim.cleanup()


if __name__ == "__main__":
    main()
