"""A bypass-graft-style study (docs/coupling/graft.md): TubePump (fast_loop) as a graft
from a pulsatile source (a synthetic aortic waveform at 72 beats/min, scaled to
the pump's range) into a Windkessel bed (C, R to venous pressure 0), at several
pump frequencies and with the pump off (f = 0: the tube as a passive conduit).
Head the pump sees: p_bed - p_source(t). Reports what transit-time flowmetry
reports for a graft, over the last `--beats` whole heart beats:
  mean flow (mL/min); pulsatility index PI = (Q_max - Q_min)/Q_mean of the
  beat-averaged waveform; backflow = reverse volume / forward volume (%);
  diastolic share = the beat's net volume in diastole / the beat's net volume (%),
  diastole = the source's beat phase 0.35-1 (after the dicrotic notch).
Writes docs/coupling/graft.json, graft.md (the table) and graft.png.

    .venv/bin/python scripts/examples/graft_study.py [--freqs 0,1.2,2.45,4] [--beats-total 5] [--beats 3] [--H 0.01] [--scale 3.2e-4] [--C 0.01] [--R 20]
"""
import argparse
import json
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import cosim  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUT = ROOT / "docs" / "coupling"
HR = 1.2
SYSTOLE = 0.35


def metrics(t, q, beats_from, hr=HR, n_phase=100):
    T = 1 / hr
    k0 = int(round(beats_from / T))
    nb = int(np.floor(t[-1] / T + 1e-9)) - k0
    phase = (np.arange(n_phase) + 0.5) / n_phase
    beats = np.array([np.interp((k0 + k + phase) * T, t, q) for k in range(nb)])
    wave = beats.mean(axis=0)
    mean = wave.mean()
    fwd = np.clip(wave, 0, None).sum()
    rev = float(-np.clip(wave, None, 0).sum()) + 0.0  # + 0.0: no "-0.0"
    dia = wave[phase >= SYSTOLE].sum()
    per_beat = beats.mean(axis=1)
    # the raw signal over the same beats: the pump's own pulsation at its forcing
    # frequency is not locked to the heart beat and averages out of `wave`
    m = (t >= k0 * T - 1e-9) & (t <= (k0 + nb) * T + 1e-9)
    raw = q[m]
    raw_fwd = np.clip(raw, 0, None).sum()
    raw_rev = float(-np.clip(raw, None, 0).sum()) + 0.0
    return {
        "raw_PI": float((raw.max() - raw.min()) / mean) if mean != 0 else float("nan"),
        "raw_backflow_pct": float(100 * raw_rev / raw_fwd) if raw_fwd > 0 else float("nan"),
        "beats": int(nb),
        "mean_cm3_s": float(mean),
        "mean_mL_min": float(60 * mean),
        "beat_mean_spread_mL_min": float(60 * per_beat.std()),
        "PI": float((wave.max() - wave.min()) / mean) if mean != 0 else float("nan"),
        "backflow_pct": float(100 * rev / fwd) if fwd > 0 else float("nan"),
        "diastolic_pct": float(100 * dia / wave.sum()) if wave.sum() != 0 else float("nan"),
        "phase": phase.tolist(),
        "wave": wave.tolist(),
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--freqs", default="0,1.2,2.45,4")
    ap.add_argument("--beats-total", type=int, default=5)
    ap.add_argument("--beats", type=int, default=3)
    ap.add_argument("--H", type=float, default=0.01)
    ap.add_argument("--scale", type=float, default=3.2e-4)
    ap.add_argument("--C", type=float, default=0.01)
    ap.add_argument("--R", type=float, default=20.0)
    a = ap.parse_args()
    t_end = a.beats_total / HR
    results = {"scale": a.scale, "C": a.C, "R": a.R, "H": a.H, "t_end": t_end, "runs": {}}
    traces = {}
    for f in [float(x) for x in a.freqs.split(",")]:
        p = cosim.pump(frequency=f)
        w = cosim.windkessel(C=a.C, R=a.R, source_scale=a.scale, heart_rate=HR)
        r = cosim.explicit(p, w, a.H, t_end, record=["source_pressure", "arterial_pressure"])
        p.free()
        w.free()
        m = metrics(r["t"], r["Q"], t_end - a.beats / HR)
        m["mean_head"] = float(np.mean(r["dp"][r["t"] >= t_end - a.beats / HR]))
        results["runs"][f"{f:g}"] = m
        traces[f] = r
        print(f"f = {f:g} Hz: mean {m['mean_mL_min']:.1f} mL/min (beat means spread {m['beat_mean_spread_mL_min']:.1f}), PI {m['PI']:.2f} (raw {m['raw_PI']:.2f}), backflow {m['backflow_pct']:.1f}% (raw {m['raw_backflow_pct']:.1f}%), diastolic {m['diastolic_pct']:.1f}%, mean head {m['mean_head']:.2f} dyne/cm2", flush=True)
    (OUT / "graft.json").write_text(json.dumps(results, indent=1))
    lines = ["| pump f (Hz) | mean flow (mL/min) | beat-to-beat spread (mL/min) | PI (beat-averaged) | backflow (%, beat-averaged) | diastolic share (%) | PI, raw | backflow (%), raw | mean head p_bed - p_source (dyne/cm2) |", "|---|---|---|---|---|---|---|---|---|"]
    for f, m in results["runs"].items():
        lines.append(f"| {f} | {m['mean_mL_min']:.1f} | {m['beat_mean_spread_mL_min']:.1f} | {m['PI']:.2f} | {m['backflow_pct']:.1f} | {m['diastolic_pct']:.1f} | {m['raw_PI']:.2f} | {m['raw_backflow_pct']:.1f} | {m['mean_head']:.2f} |")
    (OUT / "graft.md").write_text("\n".join(lines) + "\n")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4))
    ax = axes[0]
    for f, r in traces.items():
        ax.plot(r["t"], 60 * r["Q"], lw=0.8, label=f"f = {f:g} Hz")
    ax2 = ax.twinx()
    ax2.plot(r["t"], r["source_pressure"], "k:", lw=0.8)
    ax2.set_ylabel("source pressure (dyne/cm2, dotted)")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("graft flow Q_loop (mL/min)")
    ax.legend(fontsize=7, loc="upper left")
    ax = axes[1]
    for f, m in results["runs"].items():
        ax.plot(m["phase"], 60 * np.array(m["wave"]), label=f"f = {f} Hz: {m['mean_mL_min']:.0f} mL/min, PI {m['PI']:.1f}")
    ax.axvline(SYSTOLE, color="grey", lw=0.5)
    ax.axhline(0, color="grey", lw=0.5)
    ax.set_xlabel("heart beat phase (systole | diastole at 0.35)")
    ax.set_ylabel("beat-averaged graft flow (mL/min)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(OUT / "graft.png", dpi=110)
    cosim.cleanup()


if __name__ == "__main__":
    main()
