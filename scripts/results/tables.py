"""Report writers shared by the flow studies: CSV + PNG + markdown table."""
import math
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).parent))
import common as C

TABLE3 = {1.2: 1.0886, 2.45: -1.6662, 3.25: 0.0505, 4.0: 1.9867, 6.4: 0.0765, 7.1: -0.7076}


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def summary_row(r):
    """The numbers every flow figure carries: the five stations' mean flux
    (1/t int_0^t Q dt), the right end's (the paper's f_ave), their spread
    (max - min: leakage through the wall), the box-mean drift mean_uz, the
    pumping flow (right end less drift), the last-cycle mean and the cycle work."""
    s = C.flow_summary(r)
    fin = r.get("final", {})
    return {"f": r["forcing"]["frequency"], "a": r["forcing"]["amplitude"], "d": r["forcing"]["duty"],
            "t": r.get("t_reached", 0.0), "finished": r.get("finished", False),
            "right": s["right"], "stations": s["stations"], "spread": s["spread"],
            "mean_uz": s["mean_uz"], "pumping": s["pumping"],
            "cycle": fin.get("cycle_net_flow", float("nan")), "cycle_work": fin.get("cycle_work", float("nan")),
            "second_half": C.window_mean(r, "flux_5", r.get("t_reached", 0) / 2) if r.get("t_reached", 0) > 0 else float("nan"),
            "wall_s": r.get("wall_s", float("nan")), "error": r.get("error", "")}


def rows_with_frequency_points(study, pts, args, freqs):
    """Runs `study`'s points (or, with --report-only, loads them from disk) and
    adds the fast frequency sweep's points at `freqs` (its a = 0.64, d = 0.5
    runs, which the amplitude and duty studies share); the summary rows."""
    freq = C.load_points("frequency_fast")
    res = C.load_points(study) if args.report_only else \
        C.sweep(study, pts, C.flow_task, args.scheduler, args.workers, args.force)
    for f in freqs:
        if C.fkey(f) in freq:
            res[C.fkey(f)] = freq[C.fkey(f)]
    return [summary_row(r) for r in res.values()]


def frequency_report(study, res, label, extra_md=""):
    plt = _plt()
    import numpy as np
    rows = sorted((summary_row(r) for r in res.values() if r.get("series", {}).get("t")), key=lambda x: x["f"])
    hdr = ["f_Hz", "t_sim_s", "mean_flux_z12", "mean_flux_z14", "mean_flux_z16", "mean_flux_z18",
           "mean_flux_z20", "station_spread", "mean_uz", "pumping_flow_mean", "mean_flux_z20_second_half",
           "cycle_net_flow_last", "cycle_work_last", "wall_s", "error"]
    C.write_csv(C.RESULTS / f"{study}.csv", hdr,
                [[x["f"], x["t"]] + x["stations"] + [x["spread"], x["mean_uz"], x["pumping"], x["second_half"],
                                                      x["cycle"], x["cycle_work"], x["wall_s"], x["error"]]
                 for x in rows])
    f = np.array([x["f"] for x in rows])
    S = np.array([x["stations"] for x in rows])
    fig, ax = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for q, z in enumerate([12, 14, 16, 18, 20]):
        ax[0].plot(f, S[:, q], "-o", ms=2.5, lw=1, label=f"z = {z} cm")
    for ft, v in TABLE3.items():
        ax[0].plot([ft], [v], "k*", ms=9, label="paper Table 3 (50 s, 32x32x256)" if ft == 1.2 else None)
    ax[0].axhline(0, color="gray", lw=0.5)
    ax[0].set_ylabel("mean flux (1/t) int Q dt [cm^3/s]")
    ax[0].set_title(f"Frequency response, a = 0.64, d = 0.5: {label}, {rows[0]['t'] if rows else 0:g} s simulated")
    ax[0].legend(fontsize=7, ncol=3)
    ax[1].plot(f, [x["spread"] for x in rows], "-o", ms=2.5, color="C3", label="station spread (max - min)")
    A = 2.00977 if "paper" in study else None
    ax[1].plot(f, [x["right"] - x["pumping"] for x in rows], "-o", ms=2.5, color="C4",
               label="drift share at z = 20: mean_uz x disc area")
    ax[1].plot(f, [x["pumping"] for x in rows], "-o", ms=2.5, color="C2", label="pumping flow at z = 20 (less drift)")
    ax[1].axhline(0, color="gray", lw=0.5)
    ax[1].set_xlabel("frequency [Hz]"); ax[1].set_ylabel("[cm^3/s]"); ax[1].legend(fontsize=7)
    fig.tight_layout(); fig.savefig(C.RESULTS / f"{study}.png", dpi=110); plt.close(fig)
    md = f"Frequency response on {label}; a = 0.64 cm, d = 0.5; flows in cm^3/s (1/t) int_0^t Q dt.\n\n"
    md += C.md_table(["f [Hz]", "t [s]", "z=12", "z=14", "z=16", "z=18", "z=20 (f_ave)", "spread",
                      "mean u_z [cm/s]", "pumping (z=20)", "z=20, 2nd half", "paper Table 3"],
                     [[x["f"], x["t"]] + x["stations"] + [x["spread"], x["mean_uz"], x["pumping"], x["second_half"],
                                                          TABLE3.get(round(x["f"], 2), float("nan"))]
                      for x in rows], "{:.3g}")
    md += extra_md
    (C.RESULTS / f"{study}.md").write_text(md)
    return rows


def table3_rows(rows, paper=TABLE3):
    out = []
    for x in rows:
        p = paper.get(round(x["f"], 2))
        if p is None:
            continue
        sgn = lambda v: "+" if v > 0 else "-"
        out.append([f"{x['f']:g}", x.get("adv", ""), f"{x['t']:g}", x["right"], p,
                    sgn(x["right"]) + (" (same)" if sgn(x["right"]) == sgn(p) else " (opposite)"),
                    x["right"] / p, x["spread"], x["mean_uz"], x["pumping"], x["second_half"], x["cycle"],
                    x["cycle_work"]])
    return out


T3_HDR = ["f [Hz]", "advection", "t [s]", "f_ave z=20", "paper", "sign", "ratio", "station spread",
          "mean u_z [cm/s]", "pumping flow", "z=20 2nd half", "last cycle", "cycle work [erg]"]


def table3_report(study, res, paper=TABLE3):
    plt = _plt()
    rows = []
    for k, r in res.items():
        if not r.get("series", {}).get("t"):
            continue
        x = summary_row(r)
        x["adv"] = "momentum-conserving" if "momentum" in k else "upwind (paper)"
        rows.append(x)
    rows.sort(key=lambda x: (x["adv"], x["f"]))
    t = table3_rows(rows, paper)
    C.write_csv(C.RESULTS / f"{study}.csv",
                ["f_Hz", "advection", "t_sim_s", "mean_flux_z20", "paper", "sign", "ratio", "station_spread",
                 "mean_uz", "pumping_flow_mean", "mean_flux_z20_second_half", "cycle_net_flow_last",
                 "cycle_work_last"] + ["mean_flux_z12", "mean_flux_z14", "mean_flux_z16", "mean_flux_z18"],
                [row + x["stations"][:4] for row, x in zip(t, rows)])
    md = C.md_table(T3_HDR, t, "{:.3g}")
    (C.RESULTS / f"{study}.md").write_text(md)
    # plot: running mean at z = 20 against time, and Fig. 8-like last cycles
    import numpy as np
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    for i, x in enumerate(rows):
        r = res[[k for k in res if res[k].get("forcing", {}).get("frequency") == x["f"]
                 and (("momentum" in k) == (x["adv"] != "upwind (paper)"))][0]]
        s = r["series"]
        ls = "-" if x["adv"] == "upwind (paper)" else "--"
        ax[0].plot(s["t"], s["mean_net_flow"], ls, color=f"C{list(paper).index(round(x['f'], 2))}",
                   label=f"{x['f']:g} Hz, {x['adv']}")
    for j, (f, v) in enumerate(paper.items()):
        ax[0].axhline(v, color=f"C{j}", lw=0.6, ls=":")
    ax[0].set_xlabel("t [s]"); ax[0].set_ylabel("f_ave(t) at z = 20 [cm^3/s]")
    ax[0].set_title(f"{study}: running net flow; dotted: paper Table 3 (t = 50 s)"); ax[0].legend(fontsize=6, ncol=2)
    xs = np.arange(len(t))
    ax[1].bar(xs - 0.2, [row[3] for row in t], 0.4, label="this code")
    ax[1].bar(xs + 0.2, [row[4] for row in t], 0.4, label="paper")
    ax[1].errorbar(xs - 0.2, [row[3] for row in t], yerr=[row[7] / 2 for row in t], fmt="none", color="k",
                   capsize=2, label="+- half station spread")
    ax[1].set_xticks(xs); ax[1].set_xticklabels([f"{row[0]}\n{'mc' if 'momentum' in row[1] else 'up'}" for row in t],
                                                fontsize=7)
    ax[1].axhline(0, color="gray", lw=0.5); ax[1].legend(fontsize=7); ax[1].set_ylabel("cm^3/s")
    fig.tight_layout(); fig.savefig(C.RESULTS / f"{study}.png", dpi=110); plt.close(fig)
    return rows
