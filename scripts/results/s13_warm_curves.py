"""Pump curves at a stated time (scripts/results/warm_points.py sets curve_f*)
beside the 5-s curves from rest (docs/results/pump_curve/pump_curve.csv), with
Q0 and R_p fitted per frequency (scripts/results/s12_curve_fit.fit).

    .venv/bin/python scripts/results/s13_warm_curves.py

Writes docs/results/pump_curve/warm_curve.{csv,md,png}, warm_fit.{md,json} and
warm_rigid.md (the 1.2 Hz curve's rigid-wall extrapolation in 1/kappa_bf). A point
is the mean of the cycle means over the last 3 s of 6 s run from the shipped
`paper_loop` state after 20 s at 4 Hz, dp = 0 (the point's forcing and head set
at t = 20 s); "5-s curve" is the same forcing and head from rest, window the
last 2-2.5 s of 5-7.5 s (kappa_bf = 4e5), and "5-s error" the 5-s value minus
the stated-time one. "drift" is the least-squares slope of the window's cycle
means, as a share of the point per second: how fast the point is still moving.
"""
import csv
import json
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from s12_curve_fit import fit  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
WARM = ROOT / "docs" / "results" / "long" / "warm"
OUT = ROOT / "docs" / "results" / "pump_curve"
FREQS = (1.2, 2.45, 4.0)


def warm_points():
    pts = []
    for f in FREQS:
        path = WARM / f"curve_f{f:g}" / "points.csv"
        if path.exists():
            pts += [r for r in csv.DictReader(open(path))]
    return pts


def five_second():
    path = OUT / "pump_curve.csv"
    rows = [r for r in csv.DictReader(open(path)) if float(r["kappa_bf"]) == 4e5]
    return {(float(r["f [Hz]"]), float(r["dp [dyne/cm2]"])): float(r["Q_loop [cm3/s]"]) for r in rows}


def main():
    pts = warm_points()
    short = five_second()
    rows = []
    for r in pts:
        f, dp, q = float(r["f"]), float(r["dp"]), float(r["mean_loop_flow"])
        q5 = short.get((f, dp))
        rows.append(dict(f=f, dp=dp, Q=q, sd=float(r["cycle_mean_sd"]), cycles=int(r["cycles"]),
                         drift=float(r["trend_per_s"]) / abs(q) if q else float("nan"),
                         Q_5s=q5, err_5s=(q5 - q) if q5 is not None else None,
                         wall_s=float(r["wall_s"]), load=float(r["max_load"])))
    rows.sort(key=lambda x: (x["f"], x["dp"]))
    with open(OUT / "warm_curve.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    lines = ["| f [Hz] | dp [dyne/cm2] | Q at the stated time [cm3/s] | sd of cycle means | cycles | drift [%/s] "
             "| 5-s curve [cm3/s] | 5-s error [cm3/s] | wall [s] (load) |", "|---|---|---|---|---|---|---|---|---|"]
    for x in rows:
        q5 = f"{x['Q_5s']:.3f}" if x["Q_5s"] is not None else "n/a"
        e5 = f"{x['err_5s']:+.3f}" if x["err_5s"] is not None else "n/a"
        lines.append(f"| {x['f']:g} | {x['dp']:g} | {x['Q']:.3f} | {x['sd']:.3f} | {x['cycles']} | {100 * x['drift']:+.2f} "
                     f"| {q5} | {e5} | {x['wall_s']:.0f} ({x['load']:.1f}) |")
    (OUT / "warm_curve.md").write_text("\n".join(lines) + "\n")
    fl = ["Fit Q = Q0 - dp/R_p per frequency (+- one standard error from the residuals), the points at the "
          "stated time (20 s at 4 Hz from rest, then 6 s at the point, the last 3 s) and, beside them, the 5-s "
          "curves' fit over the same heads. Regenerate: `.venv/bin/python scripts/results/s13_warm_curves.py`.", "",
          "| f [Hz] | heads [dyne/cm2] | points | Q0 [cm3/s] | R_p [dyne s/cm5] | rms residual [cm3/s] "
          "| 5-s curve: Q0 | 5-s curve: R_p |", "|---|---|---|---|---|---|---|---|"]
    fits = {}
    for f in FREQS:
        sel = [x for x in rows if x["f"] == f]
        for span in (None, 20.0):
            s = [x for x in sel if span is None or abs(x["dp"]) <= span]
            if len(s) < 3:
                continue
            dp = np.array([x["dp"] for x in s])
            q = np.array([x["Q"] for x in s])
            k = fit(dp, q)
            fits[(f, span)] = k
            s5 = [(x["dp"], x["Q_5s"]) for x in s if x["Q_5s"] is not None]
            k5 = fit(np.array([a for a, _ in s5]), np.array([b for _, b in s5])) if len(s5) >= 3 else None
            c5 = (f"{k5['q0']:.3f} +- {k5['q0_se']:.3f} | {k5['rp']:.1f} +- {k5['rp_se']:.1f}" if k5
                  else "n/a | n/a")
            fl.append(f"| {f:g} | {k['lo']:g} to {k['hi']:g} | {k['n']} | {k['q0']:.3f} +- {k['q0_se']:.3f} "
                      f"| {k['rp']:.1f} +- {k['rp_se']:.1f} | {k['rms']:.3f} | {c5} |")
    (OUT / "warm_fit.md").write_text("\n".join(fl) + "\n")
    # the fits as numbers, for the page's summary (scripts/results/summaries.py)
    (OUT / "warm_fit.json").write_text(json.dumps(
        [dict(f=f, heads="all" if span is None else f"|dp| <= {span:g}",
              **{k: float(v) for k, v in x.items()}) for (f, span), x in fits.items()], indent=1) + "\n")
    rl = rigid(rows)
    ol, own_rows = own(rows, short)
    plot(rows, short, fits, own_rows)
    print("\n".join(lines + [""] + fl + [""] + rl + [""] + ol))


def own(rows, short):
    """The 1.2 and 2.45 Hz curves from their own history: the base state is 20 s
    at that frequency from rest (dp = 0; docs/results/long/paper_loop_fF_dp0),
    not 20 s at 4 Hz; then 6 s at the point and the last 3 s, as for the curves.
    Beside each point, the curve's point after the 4-Hz history and the 5-s one."""
    out = ["The 1.2 and 2.45 Hz curves from their own history: 20 s at that frequency from rest (dp = 0), then "
           "6 s at the point, the last 3 s (`warm_points.py --set-name own_fF --base "
           "docs/results/long/paper_loop_fF_dp0/state_t20.json.gz`), beside the curve's points after 20 s at 4 Hz "
           "and the 5-s curve from rest. Regenerate: `.venv/bin/python scripts/results/s13_warm_curves.py`.", "",
           "| f [Hz] | dp [dyne/cm2] | Q, own history [cm3/s] | sd of cycle means | drift [%/s] | Q after 4 Hz "
           "[cm3/s] | own - after 4 Hz | 5-s curve | wall [s] (load) |", "|---|---|---|---|---|---|---|---|---|"]
    after = {(x["f"], x["dp"]): x["Q"] for x in rows}
    own_rows, fits = [], []
    for f in (1.2, 2.45):
        path = WARM / f"own_f{f:g}" / "points.csv"
        if not path.exists():
            continue
        sel = sorted(csv.DictReader(open(path)), key=lambda r: float(r["dp"]))
        for r in sel:
            dp, q = float(r["dp"]), float(r["mean_loop_flow"])
            qa, q5 = after.get((f, dp)), short.get((f, dp))
            drift = float(r["trend_per_s"]) / abs(q) if q else float("nan")
            own_rows.append(dict(f=f, dp=dp, Q=q, sd=float(r["cycle_mean_sd"])))
            out.append(f"| {f:g} | {dp:g} | {q:.3f} | {float(r['cycle_mean_sd']):.3f} | {100 * drift:+.2f} | "
                       + (f"{qa:.3f} | {q - qa:+.3f}" if qa is not None else "n/a | n/a")
                       + (f" | {q5:.3f}" if q5 is not None else " | n/a"))
            out[-1] += f" | {float(r['wall_s']):.0f} ({float(r['max_load']):.1f}) |"
        if len(sel) >= 3:
            k = fit(np.array([float(r["dp"]) for r in sel]), np.array([float(r["mean_loop_flow"]) for r in sel]))
            fits.append(f"- {f:g} Hz, own history: Q0 = {k['q0']:.3f} +- {k['q0_se']:.3f} cm3/s, R_p = {k['rp']:.1f} "
                        f"+- {k['rp_se']:.1f} dyne s/cm5 over dp = {k['lo']:g} to {k['hi']:g} ({k['n']} heads).")
    if own_rows:
        out += [""] + fits
        (OUT / "warm_own.md").write_text("\n".join(out) + "\n")
    return (out if own_rows else []), own_rows


def rigid(rows, f=1.2):
    """The baffle's compliance at 1.2 Hz: the same points at kappa_bf/2 (and two at
    2 kappa_bf, dt halved), extrapolated in 1/kappa_bf to the rigid wall.

    With Q = Q_inf - c/kappa_bf, two stiffnesses k and 2k give Q_inf = 2 Q(2k) - Q(k).
    Where the 2 kappa_bf point exists, the pair (4e5, 8e5) gives a second Q_inf; the
    two differ by the law's own error, which is quoted as the extrapolation's error
    (at heads without the stiffest point: the largest such difference)."""
    def load(name):
        path = WARM / name / "points.csv"
        return {float(r["dp"]): r for r in csv.DictReader(open(path))} if path.exists() else {}
    soft, stiff = load(f"curve_f{f:g}_kbf2e5"), load(f"curve_f{f:g}_kbf8e5")
    base = {x["dp"]: x for x in rows if x["f"] == f}
    out = ["Rigid-wall extrapolation at 1.2 Hz: the stated-time points at kappa_bf = 2e5, 4e5 (the curve) and "
           "8e5 (dt 0.0005 s), Q_inf = 2 Q(4e5) - Q(2e5) from Q = Q_inf - c/kappa_bf; its error is the "
           "difference from the (4e5, 8e5) pair's Q_inf where that point exists, else the largest such difference. "
           "Regenerate: `.venv/bin/python scripts/results/s13_warm_curves.py`.", "",
           "| dp [dyne/cm2] | Q at 2e5 | Q at 4e5 | Q at 8e5 | rigid-wall Q_inf [cm3/s] | its error | Q_inf - Q(4e5) [cm3/s] (share of Q_inf) |",
           "|---|---|---|---|---|---|---|"]
    table = []
    for dp in sorted(base):
        if dp not in soft:
            continue
        q2, q4 = float(soft[dp]["mean_loop_flow"]), base[dp]["Q"]
        qi = 2 * q4 - q2
        q8 = float(stiff[dp]["mean_loop_flow"]) if dp in stiff else None
        table.append(dict(dp=dp, q2=q2, q4=q4, q8=q8, qi=qi, err=abs((2 * q8 - q4) - qi) if q8 is not None else None))
    known = [x["err"] for x in table if x["err"] is not None]
    worst = max(known) if known else None
    for x in table:
        e = x["err"] if x["err"] is not None else worst
        q8 = f"{x['q8']:.3f}" if x["q8"] is not None else "-"
        es = "n/a" if e is None else (f"{e:.3f}" if x["err"] is not None else f"{e:.3f} (largest)")
        share = (x["qi"] - x["q4"]) / abs(x["qi"]) if x["qi"] else float("nan")
        out.append(f"| {x['dp']:g} | {x['q2']:.3f} | {x['q4']:.3f} | {q8} | {x['qi']:.3f} | {es} | {x['qi'] - x['q4']:+.3f} ({100 * share:.0f}%) |")
    if len(table) >= 3:
        k = fit(np.array([x["dp"] for x in table]), np.array([x["qi"] for x in table]))
        out += ["", f"Fit of the rigid-wall points: Q0 = {k['q0']:.3f} +- {k['q0_se']:.3f} cm3/s, "
                    f"R_p = {k['rp']:.1f} +- {k['rp_se']:.1f} dyne s/cm5 over dp = {k['lo']:g} to {k['hi']:g} "
                    f"({k['n']} heads)."]
    (OUT / "warm_rigid.md").write_text("\n".join(out) + "\n")
    return out


def plot(rows, short, fits, own_rows=()):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for i, f in enumerate(FREQS):
        sel = [x for x in rows if x["f"] == f]
        if not sel:
            continue
        ax.errorbar([x["dp"] for x in sel], [x["Q"] for x in sel], yerr=[x["sd"] for x in sel], fmt="o-",
                    color=f"C{i}", capsize=2, label=f"{f:g} Hz, stated time (26 s, warm)")
        s5 = sorted((dp, q) for (ff, dp), q in short.items() if ff == f)
        ax.plot([a for a, _ in s5], [b for _, b in s5], "x--", color=f"C{i}", alpha=0.7, label=f"{f:g} Hz, 5 s from rest")
        mine = [x for x in own_rows if x["f"] == f]
        if mine:
            ax.errorbar([x["dp"] for x in mine], [x["Q"] for x in mine], yerr=[x["sd"] for x in mine], fmt="s:",
                        color=f"C{i}", mfc="none", capsize=2, label=f"{f:g} Hz, stated time, its own 20 s")
    ax.axhline(0, color="gray", lw=0.5)
    ax.set_xlabel("pressure head dp [dyne/cm^2]")
    ax.set_ylabel("cycle-mean loop flow [cm^3/s]")
    ax.set_title("paper_loop pump curves: stated time against 5 s from rest")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(OUT / "warm_curve.png", dpi=120)


if __name__ == "__main__":
    main()
