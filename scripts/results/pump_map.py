"""The 0-D pump's map (docs/pumpmap.md): loop points of the 3-D model turned
into the one versioned JSON file that TubePumpMap.fmu plays back.

    python3 scripts/results/pump_map.py shipped                       # resources/maps/paper_loop.json from docs/results/long/warm/*
    python3 scripts/results/pump_map.py build --sets DIR [DIR ...] --out MAP.json [--a0 0.64 --d0 0.5 --grid-f 4]
    python3 scripts/results/pump_map.py report MAP.json [--offgrid DIR] # coverage, fit and errors as markdown
    .venv/bin/python scripts/results/pump_map.py time                  # the 0-D pump's run time in fmpy (docs/pumpmap/runtime_0d.json)
    python3 scripts/results/pump_map.py sweep --scene my_loop.json --base STATE.json.gz --dir DIR \
        --f 1,2,4 --heads 0,20 [--grid-f 4 --a 0.32,0.64 --d 0.2,0.5] [--run 6 --window 3] --out MAP.json

`sweep` is the map of any loop scene: it runs the points with
scripts/results/warm_points.py (each a warm start from the scene's saved state
STATE with the point's forcing and head set, `--run` simulated seconds, the mean
over whole forcing cycles ending in the last `--window` seconds; resumable: a
stopped sweep goes on where it stopped, and every point keeps its run's states,
so a denser map starts from them), then builds the map from them. `build` makes
a map from the points.csv of sets already run; `shipped` is `build` on the
shipped paper_loop sweep (scripts/results/warm_sweep.sh), whatever of it exists.

The map (format `tubepump-pump-map`, version 1):
- header: the scene (name, its JSON, sha256 of its canonical JSON), the code
  version (git describe), when and by which command it was made, how each point
  was settled (a stated time: the base state's time, the run, the window; none
  of them is settled in the sense of docs/results.md 10b, and the file says so),
  every point as its set's points.csv has it;
- fit: per node (f, a, d) the pump curve Qbar = Q0 - dp/R_p by least squares over
  the node's heads (Q0, R_p, their standard errors with three heads or more, the
  largest residual) and the waveform's harmonics q_n of the point nearest dp = 0,
  in the model's convention Q = Qbar + sum_n Re(q_n exp(2 pi i n theta)) (twice
  warm_points.py's complex means, which are c_n of the two-sided series); the
  frequency line at (a0, d0) and the (a, d) grid at one frequency; the heads every
  node was run at; the inertance rho Lz/(Lx Ly) of the scene;
- errors: the fit's residuals, leave-one-out along the line and the grid (each
  interior node predicted from its neighbours), the waveform's max/min/reverse
  fraction rebuilt from the harmonics against the run's phase-averaged ones, and
  the stated interpolation error the FMU's tests hold it to; with `--offgrid`
  (`shipped`: the sweep's set `offgrid`) every point of a set on no grid line
  against the map's prediction (`predict`, the FMU's interpolation).

`shipped` also writes the table "error against run time": the 0-D pump (its
wall time per simulated second in fmpy, measured by `time` into
docs/pumpmap/runtime_0d.json), the 3-D points of the map's sweep (their records'
wall time) and the 3-D resolutions of docs/results/resolution/resolution.csv
(whichever are complete), in one list.
"""
from __future__ import annotations

import argparse
import csv
import datetime
import hashlib
import json
import math
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
WARM = ROOT / "docs" / "results" / "long" / "warm"
SHIPPED = ROOT / "resources" / "maps" / "paper_loop.json"
RESOLUTION = ROOT / "docs" / "results" / "resolution" / "resolution.csv"
RUNTIME_0D = ROOT / "docs" / "pumpmap" / "runtime_0d.json"
# the shipped sweep's sets (scripts/results/warm_sweep.sh), in the order it runs them
SHIPPED_SETS = ["curve_f4", "curve_f2.45", "curve_f1.2", "map_freq", "map_lowf", "map_ad"]
FORMAT, VERSION = "tubepump-pump-map", 1
REPORT_BEGIN, REPORT_END = "<!-- pump_map.py shipped: begin -->", "<!-- pump_map.py shipped: end -->"
HARMONICS = 4
SAMPLES = 256


def key(x):
    return round(float(x), 9)


def read_set(d):
    d = pathlib.Path(d)
    table = d / "points.csv"
    if not table.exists():
        return None, []
    scene = json.loads((d / "base_scene.json").read_text())
    rows = []
    for r in csv.DictReader(open(table)):
        p = {k: (float(v) if k not in ("name",) else v) for k, v in r.items()}
        p["set"] = d.name
        rows.append(p)
    return scene, rows


def scene_hash(scene):
    return "sha256:" + hashlib.sha256(json.dumps(scene, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


def harmonics_of(p):
    """q_n, n = 1..HARMONICS, in the model's convention (2 c_n)."""
    return [[2.0 * p[f"q{n}_re"], 2.0 * p[f"q{n}_im"]] for n in range(1, HARMONICS + 1)]


def waveform(mean, harmonics, samples=SAMPLES):
    out = []
    for k in range(samples):
        x = 2.0 * math.pi * k / samples
        q = mean
        for n, (re, im) in enumerate(harmonics, start=1):
            q += re * math.cos(n * x) - im * math.sin(n * x)
        out.append(q)
    return out


def fit_node(points):
    """Least squares of the cycle means on the heads: Q = c0 + c1 dp. None with one head."""
    heads = sorted({key(p["dp"]) for p in points})
    if len(heads) < 2:
        return None
    n = len(points)
    xs = [p["dp"] for p in points]
    ys = [p["mean_loop_flow"] for p in points]
    xm, ym = sum(xs) / n, sum(ys) / n
    sxx = sum((x - xm) ** 2 for x in xs)
    c1 = sum((x - xm) * (y - ym) for x, y in zip(xs, ys)) / sxx
    c0 = ym - c1 * xm
    res = [y - (c0 + c1 * x) for x, y in zip(xs, ys)]
    if c1 >= 0:
        raise SystemExit(f"node f={points[0]['f']}, a={points[0]['a']}, d={points[0]['d']}: the flow does not fall with the head "
                         f"(slope {c1:+.4g} cm3/s per dyne/cm2): no R_p > 0")
    node = {"Q0": c0, "R_p": -1.0 / c1, "heads": heads, "max_residual": max(abs(r) for r in res)}
    if n > 2:
        s2 = sum(r * r for r in res) / (n - 2)
        se_c1 = math.sqrt(s2 / sxx)
        node["Q0_se"] = math.sqrt(s2 * (1.0 / n + xm * xm / sxx))
        node["R_p_se"] = se_c1 / (c1 * c1)
    wave = min(points, key=lambda p: (abs(p["dp"]), p["dp"]))
    node["harmonics"] = harmonics_of(wave)
    node["harmonics_at_dp"] = wave["dp"]
    return node


def lerp(a, b, w):
    return a + w * (b - a)


def between(node_lo, node_hi, w, dp):
    q0 = lerp(node_lo["Q0"], node_hi["Q0"], w)
    r_p = lerp(node_lo["R_p"], node_hi["R_p"], w)
    return q0 - dp / r_p


def leave_one_out(axis_nodes, coord, groups, label):
    """Each interior node of an axis predicted from its two neighbours, at each of its heads."""
    out = []
    for i in range(1, len(axis_nodes) - 1):
        lo, mid, hi = axis_nodes[i - 1], axis_nodes[i], axis_nodes[i + 1]
        w = (mid[coord] - lo[coord]) / (hi[coord] - lo[coord])
        for p in groups[mid["node_key"]]:
            pred = between(lo, hi, w, p["dp"])
            out.append({"along": label, "f": p["f"], "a": p["a"], "d": p["d"], "dp": p["dp"], "measured": p["mean_loop_flow"],
                        "predicted": pred, "error": pred - p["mean_loop_flow"]})
    return out


def _segment(xs, x):
    """The segment of a sorted axis that holds x (clamped) and its upper end's weight (as map.rs)."""
    if len(xs) == 1:
        return 0, 0.0
    i = min(max(sum(1 for v in xs if v <= x), 1), len(xs) - 1) - 1
    return i, min(max((x - xs[i]) / (xs[i + 1] - xs[i]), 0.0), 1.0)


def outside(m, f, a, d, dp):
    """Why (f, a, d, dp) lies outside the map's box (the FMU refuses it), or None."""
    fit, tol = m["fit"], 1e-9
    fs = [n["f"] for n in fit["line"]]
    a_lo, a_hi = (fit["grid"]["a"][0], fit["grid"]["a"][-1]) if fit["grid"] else (fit["reference"]["a"],) * 2
    d_lo, d_hi = (fit["grid"]["d"][0], fit["grid"]["d"][-1]) if fit["grid"] else (fit["reference"]["d"],) * 2
    for what, x, lo, hi in (("f", f, fs[0], fs[-1]), ("a", a, a_lo, a_hi), ("d", d, d_lo, d_hi), ("dp", dp, *fit["heads"])):
        if not lo - tol * max(1.0, abs(lo)) <= x <= hi + tol * max(1.0, abs(hi)):
            return f"{what} = {x:g} outside {lo:g}..{hi:g}"
    return None


def predict(m, f, a, d, dp):
    """The map's cycle-mean flow at (f, a, d) against the held head dp, as
    TubePumpMap.fmu interpolates it (crates/pumpmap/src/map.rs: linear in f on the
    line, the (a, d) factor bilinear on the grid): Q0 - dp/R_p. Inside the box only."""
    fit = m["fit"]
    line = fit["line"]
    i, w = _segment([n["f"] for n in line], f)
    j = min(i + 1, len(line) - 1)
    q0, r_p = lerp(line[i]["Q0"], line[j]["Q0"], w), lerp(line[i]["R_p"], line[j]["R_p"], w)
    g = fit["grid"]
    if g:
        ia, wa = _segment(g["a"], a)
        jd, wd = _segment(g["d"], d)
        pick = lambda x, y: g["nodes"][min(x, len(g["a"]) - 1)][min(y, len(g["d"]) - 1)]
        def at(key):
            lo = lerp(pick(ia, jd)[key], pick(ia, jd + 1)[key], wd)
            hi = lerp(pick(ia + 1, jd)[key], pick(ia + 1, jd + 1)[key], wd)
            return lerp(lo, hi, wa)
        centre = next(n for n in line if key(n["f"]) == key(g["f"]))
        q0, r_p = q0 * at("Q0") / centre["Q0"], r_p * at("R_p") / centre["R_p"]
    return q0 - dp / r_p


def offgrid_errors(m, set_dirs):
    """Every point of the sets (3-D runs on no grid line) against the map's
    prediction, with the stated interpolation error beside it."""
    out = []
    for d in set_dirs:
        _, rows = read_set(d)
        for p in rows:
            why = outside(m, p["f"], p["a"], p["d"], p["dp"])
            pred = None if why else predict(m, p["f"], p["a"], p["d"], p["dp"])
            out.append({"set": p["set"], "f": p["f"], "a": p["a"], "d": p["d"], "dp": p["dp"], "measured": p["mean_loop_flow"],
                        "cycle_mean_sd": p["cycle_mean_sd"], "predicted": pred, "error": None if why else pred - p["mean_loop_flow"],
                        "outside": why})
    return out


def build(set_dirs, a0=None, d0=None, grid_f=None, command=None, need_heads=None, offgrid=None):
    """The map from the sets' points; with `need_heads` (lo, hi) a node whose heads
    do not span them is left out (a sweep under way), so that the map's heads do."""
    scenes, points = [], []
    for d in set_dirs:
        scene, rows = read_set(d)
        if scene is None:
            print(f"pump_map.py: {d}: no points.csv yet, left out", file=sys.stderr)
            continue
        scenes.append(scene)
        points += rows
    if not points:
        raise SystemExit("pump_map.py: no points in " + ", ".join(map(str, set_dirs)))
    hashes = {scene_hash(s) for s in scenes}
    if len(hashes) > 1:
        raise SystemExit(f"pump_map.py: the sets are of different scenes ({len(hashes)} hashes): a map is of one scene")
    scene = scenes[0]
    groups = {}
    for p in points:
        groups.setdefault((key(p["f"]), key(p["a"]), key(p["d"])), []).append(p)
    nodes = {}
    for k, ps in groups.items():
        n = fit_node(ps)
        if n is not None:
            n.update(f=k[0], a=k[1], d=k[2], node_key=k)
            nodes[k] = n
    short = {}
    if need_heads is not None:
        for k, n in list(nodes.items()):
            if min(n["heads"]) > need_heads[0] + 1e-9 or max(n["heads"]) < need_heads[1] - 1e-9:
                short[k] = f"its heads {n['heads']} do not span {list(need_heads)}"
                del nodes[k]
    if not nodes:
        raise SystemExit("pump_map.py: no (f, a, d) has two heads" + (f" spanning {list(need_heads)}" if need_heads else "") + ": no pump curve to fit")
    # (a0, d0): the (a, d) with the most frequencies, unless given
    if a0 is None or d0 is None:
        count = {}
        for f, a, d in nodes:
            count[(a, d)] = count.get((a, d), 0) + 1
        a0, d0 = max(count, key=lambda ad: (count[ad], ad == (0.64, 0.5)))
    a0, d0 = key(a0), key(d0)
    line = sorted((n for (f, a, d), n in nodes.items() if (a, d) == (a0, d0)), key=lambda n: n["f"])
    if not line:
        raise SystemExit(f"pump_map.py: no node at (a, d) = ({a0}, {d0})")
    # the grid: the frequency with the most (a, d) nodes, unless given; a full tensor grid or none
    per_f = {}
    for f, a, d in nodes:
        per_f.setdefault(f, set()).add((a, d))
    if grid_f is None:
        grid_f = max(per_f, key=lambda f: (len(per_f[f]), f == 4.0))
    grid_f = key(grid_f)
    grid, grid_note = None, None
    ads = per_f.get(grid_f, set())
    if len(ads) > 1:
        ga, gd = sorted({a for a, _ in ads}), sorted({d for _, d in ads})
        missing = [(a, d) for a in ga for d in gd if (a, d) not in ads]
        if missing:
            grid_note = f"no (a, d) grid: at f = {grid_f} the nodes {missing} are missing from the {len(ga)} x {len(gd)} grid"
        elif (a0, d0) not in ads:
            grid_note = f"no (a, d) grid: at f = {grid_f} it does not hold (a0, d0) = ({a0}, {d0})"
        elif grid_f not in {n["f"] for n in line}:
            grid_note = f"no (a, d) grid: its frequency {grid_f} is not on the line"
        else:
            grid = {"f": grid_f, "a": ga, "d": gd, "nodes": [[nodes[(grid_f, a, d)] for d in gd] for a in ga]}
    used = list(line) + ([n for row in grid["nodes"] for n in row] if grid else [])
    heads = [max(min(n["heads"]) for n in used), min(max(n["heads"]) for n in used)]
    inertance = scene["rho"] * scene["Lz"] / (scene["Lx"] * scene["Ly"])

    def strip(n):
        keep = ("Q0", "R_p", "Q0_se", "R_p_se", "max_residual", "heads", "harmonics", "harmonics_at_dp")
        return {k: n[k] for k in keep if k in n}

    fit = {
        "inertance": inertance,
        "heads": heads,
        "reference": {"a": a0, "d": d0},
        "line": [{"f": n["f"], **strip(n)} for n in line],
        "grid": None if grid is None else {**{k: grid[k] for k in ("f", "a", "d")}, "nodes": [[strip(n) for n in row] for row in grid["nodes"]]},
    }
    # errors
    residuals = []
    for n in used:
        for p in groups[n["node_key"]]:
            pred = n["Q0"] - p["dp"] / n["R_p"]
            residuals.append({"f": p["f"], "a": p["a"], "d": p["d"], "dp": p["dp"], "measured": p["mean_loop_flow"], "fit": pred,
                              "residual": p["mean_loop_flow"] - pred})
    loo = leave_one_out(line, "f", groups, "f")
    if grid:
        for i, a in enumerate(grid["a"]):
            loo += leave_one_out([grid["nodes"][i][j] for j in range(len(grid["d"]))], "d", groups, "d")
        for j, d in enumerate(grid["d"]):
            loo += leave_one_out([grid["nodes"][i][j] for i in range(len(grid["a"]))], "a", groups, "a")
    waves = []
    for n in used:
        p = min(groups[n["node_key"]], key=lambda p: (abs(p["dp"]), p["dp"]))
        w = waveform(n["Q0"] - p["dp"] / n["R_p"], n["harmonics"])
        rebuilt = {"max": max(w), "min": min(w), "reverse_fraction": sum(1 for q in w if q < 0) / len(w)}
        waves.append({"f": p["f"], "a": p["a"], "d": p["d"], "dp": p["dp"], "measured_max": p["wave_max"], "rebuilt_max": rebuilt["max"],
                      "measured_min": p["wave_min"], "rebuilt_min": rebuilt["min"],
                      "measured_reverse_fraction": p["wave_reverse_fraction"], "rebuilt_reverse_fraction": rebuilt["reverse_fraction"]})
    noise = max((p["cycle_mean_sd"] for p in points if math.isfinite(p["cycle_mean_sd"])), default=0.0)
    stated = None
    if loo:
        stated = max(abs(e["error"]) for e in loo) + noise
    errors = {
        "fit_residuals": residuals,
        "max_fit_residual": max(abs(r["residual"]) for r in residuals),
        "leave_one_out": loo,
        "waveform": waves,
        "cycle_mean_sd_max": noise,
        "interpolation_error": stated,
        "interpolation_error_means": (
            "the largest leave-one-out error (each interior node predicted from its neighbours, at twice the spacing the map "
            "interpolates over) plus the largest spread (sd) of a point's cycle means, cm3/s; null without an interior node"),
    }
    sets = sorted({p["set"] for p in points})
    runs = {}
    for p in points:
        runs.setdefault((p["t_base"], p["t_end"]), []).append(p["t_window_end"] - p["t_window_start"])
    windows = [(a, b, min(w), max(w)) for (a, b), w in sorted(runs.items())]
    header = {
        "format": FORMAT,
        "version": VERSION,
        "made": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "command": command or " ".join(sys.argv),
        "code_version": subprocess.run(["git", "-C", str(ROOT), "describe", "--always", "--dirty"], capture_output=True, text=True).stdout.strip(),
        "scene": {"name": scene.get("name", "?"), "hash": scene_hash(scene), "json": scene},
        "settling": {
            "how": "stated time",
            "settled": False,
            "note": ("every point is a warm start from the scene's saved state at t_base with the point's forcing and head set, "
                     "run to t_end; its value is the mean over the whole forcing cycles that end in the last window. The loop "
                     "does not settle within reach (docs/results.md 10b): these are answers at a stated time, not settled ones."),
            "runs": [{"t_base": a, "t_end": b, "cycles_span_s": [lo, hi]} for a, b, lo, hi in windows],
            "sets": sets,
        },
        "coverage": {
            "frequencies": [n["f"] for n in line],
            "reference": {"a": a0, "d": d0},
            "grid": None if grid is None else {"f": grid_f, "a": grid["a"], "d": grid["d"]},
            "grid_note": grid_note,
            "heads": heads,
            "nodes_left_out": [{"f": k[0], "a": k[1], "d": k[2], "why": short.get(k, "one head, or not on the line or the grid")}
                               for k in groups if k not in {n["node_key"] for n in used}],
        },
        "points": points,
        "fit": fit,
        "errors": errors,
    }
    if offgrid:
        header["errors"]["offgrid"] = offgrid_errors(header, offgrid)
        inside = [abs(e["error"]) for e in header["errors"]["offgrid"] if e["error"] is not None]
        header["errors"]["offgrid_max_error"] = max(inside) if inside else None
    return header


def finite_only(x):
    """NaN and inf (a spread of one cycle) as null: JSON has no such numbers."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: finite_only(v) for k, v in x.items()}
    if isinstance(x, list):
        return [finite_only(v) for v in x]
    return x


def write(m, out):
    m = finite_only(m)
    out = pathlib.Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(m, indent=1, allow_nan=False) + "\n")
    f = m["coverage"]["frequencies"]
    e = m["errors"]
    print(f"pump_map.py: {out}: {m['scene']['name']}, {len(m['points'])} points, f {f[0]:g}..{f[-1]:g} Hz ({len(f)} values), "
          f"grid {'none' if m['fit']['grid'] is None else str(len(m['fit']['grid']['a'])) + ' x ' + str(len(m['fit']['grid']['d']))}, "
          f"heads {m['fit']['heads']}, largest fit residual {e['max_fit_residual']:.3g} cm3/s, "
          f"interpolation error {e['interpolation_error'] if e['interpolation_error'] is None else round(e['interpolation_error'], 4)}")


def report(m):
    """The map's coverage, fit and errors as markdown (docs/pumpmap.md quotes it)."""
    out = []
    c, e, fit = m["coverage"], m["errors"], m["fit"]
    st = m["settling"]
    out.append(f"Map of `{m['scene']['name']}` ({m['scene']['hash'][:19]}...), code {m['code_version']}, made {m['made']}, "
               f"{len(m['points'])} points from {', '.join(st['sets'])}; settled: {'yes' if st['settled'] else 'no (a stated time)'}; "
               + "; ".join(f"from t = {r['t_base']:.4g} s to {r['t_end']:.4g} s, the mean over whole cycles spanning "
                          f"{r['cycles_span_s'][0]:.3g}-{r['cycles_span_s'][1]:.3g} s at the end" for r in st["runs"]) + ".")
    out.append("")
    out.append(f"Coverage: f = {', '.join(f'{f:g}' for f in c['frequencies'])} Hz at (a, d) = ({c['reference']['a']:g}, {c['reference']['d']:g}); "
               + (f"(a, d) grid at {c['grid']['f']:g} Hz: a = {', '.join(f'{x:g}' for x in c['grid']['a'])} cm x d = {', '.join(f'{x:g}' for x in c['grid']['d'])}"
                  if c["grid"] else (c["grid_note"] or "no (a, d) grid"))
               + f"; heads {c['heads'][0]:g} to {c['heads'][1]:g} dyne/cm2; L = {fit['inertance']:g} g/cm4.")
    if c["nodes_left_out"]:
        out.append("")
        out.append("Left out: " + "; ".join(f"f = {x['f']:g}, a = {x['a']:g}, d = {x['d']:g} ({x['why']})" for x in c["nodes_left_out"]) + ".")
    out.append("")
    out.append("| f [Hz] | a [cm] | d | Q0 [cm3/s] | R_p [dyne s/cm5] | heads | largest residual [cm3/s] | wave max / min [cm3/s] (3-D) | rebuilt | reverse fraction (3-D / rebuilt) |")
    out.append("|---|---|---|---|---|---|---|---|---|---|")
    nodes = [(n["f"], c["reference"]["a"], c["reference"]["d"], n) for n in fit["line"]]
    if fit["grid"]:
        g = fit["grid"]
        nodes += [(g["f"], a, d, g["nodes"][i][j]) for i, a in enumerate(g["a"]) for j, d in enumerate(g["d"])
                  if (a, d) != (c["reference"]["a"], c["reference"]["d"])]
    waves = {(w["f"], w["a"], w["d"]): w for w in e["waveform"]}
    for f, a, d, n in nodes:
        w = waves.get((f, a, d))
        se = f" +- {n['R_p_se']:.2g}" if "R_p_se" in n else ""
        wv = f"{w['measured_max']:.3f} / {w['measured_min']:.3f} | {w['rebuilt_max']:.3f} / {w['rebuilt_min']:.3f} | {w['measured_reverse_fraction']:.2f} / {w['rebuilt_reverse_fraction']:.2f}" if w else "| |"
        out.append(f"| {f:g} | {a:g} | {d:g} | {n['Q0']:.4f} | {n['R_p']:.2f}{se} | {', '.join(f'{h:g}' for h in n['heads'])} | {n['max_residual']:.2g} | {wv} |")
    out.append("")
    if e["leave_one_out"]:
        interior = {"f": max(0, len(fit["line"]) - 2)}
        if fit["grid"]:
            na, nd = len(fit["grid"]["a"]), len(fit["grid"]["d"])
            interior["a"], interior["d"] = max(0, na - 2) * nd, max(0, nd - 2) * na
        done = {k: len({(r["f"], r["a"], r["d"]) for r in e["leave_one_out"] if r["along"] == k}) for k in interior}
        out.append("Leave-one-out (each interior node from its two neighbours): "
                   + "; ".join(f"along {k}: {done[k]} of {interior[k]} interior nodes" for k in interior if interior[k]) + ".")
        out.append("")
        out.append("| along | f | a | d | dp | 3-D [cm3/s] | predicted | error |")
        out.append("|---|---|---|---|---|---|---|---|")
        for r in e["leave_one_out"]:
            out.append(f"| {r['along']} | {r['f']:g} | {r['a']:g} | {r['d']:g} | {r['dp']:g} | {r['measured']:.4f} | {r['predicted']:.4f} | {r['error']:+.4f} |")
        out.append("")
    stated = e["interpolation_error"]
    if e.get("offgrid") is not None:
        out.append(offgrid_table(e["offgrid"], stated))
        out.append("")
    out.append(f"Stated interpolation error: {'none (no interior node)' if stated is None else f'{stated:.4f} cm3/s'} "
               f"(largest leave-one-out error + the largest cycle-mean sd, {e['cycle_mean_sd_max']:.4f}); largest fit residual {e['max_fit_residual']:.3g} cm3/s.")
    return "\n".join(out)


def offgrid_table(rows, stated):
    if not rows:
        return "Off-grid 3-D checks: none run yet."
    out = ["Off-grid 3-D checks (points on no grid line of the map, each against the map's prediction, which the FMU "
           "returns to 1e-9: tests/fmu/test_pumpmap.py):", "",
           "| f [Hz] | a [cm] | d | dp | 3-D [cm3/s] (cycle-mean sd) | map | error | stated error | within |",
           "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        sd = f" ({r['cycle_mean_sd']:.3f})" if r["cycle_mean_sd"] is not None and math.isfinite(r["cycle_mean_sd"]) else ""
        if r["outside"]:
            out.append(f"| {r['f']:g} | {r['a']:g} | {r['d']:g} | {r['dp']:g} | {r['measured']:.4f}{sd} | outside the map ({r['outside']}) | | | |")
            continue
        within = "n/a" if stated is None else ("yes" if abs(r["error"]) <= stated else "**no**")
        st = "none" if stated is None else f"{stated:.4f}"
        out.append(f"| {r['f']:g} | {r['a']:g} | {r['d']:g} | {r['dp']:g} | {r['measured']:.4f}{sd} | {r['predicted']:.4f} | {r['error']:+.4f} | {st} | {within} |")
    return "\n".join(out)


def runtime_table(m, warm=WARM, resolution=RESOLUTION, runtime_0d=RUNTIME_0D):
    """One list from microseconds to hours: the 0-D pump, the 3-D points of the
    map's sweep, the 3-D resolutions; each with its run time per simulated
    second and its error in the cycle-mean flow, with what that error is against."""
    e = m["errors"]
    out = ["Error against run time (the error of the cycle-mean flow, cm3/s; a 3-D resolution's against the finest complete "
           "one, on scripts/results/resolution.py's protocol (from rest, the window 3-5 s, 4 Hz, heads 0 and 20); the 0-D "
           "pump's against the 3-D at resolution 1 on the map's (warm from 20 s)):", "",
           "| model | wall per simulated s [s] | measured how | error [cm3/s] | against |",
           "|---|---|---|---|---|"]
    if runtime_0d.exists():
        t = json.loads(runtime_0d.read_text())
        err = [f"stated {e['interpolation_error']:.3f}" if e.get("interpolation_error") is not None else None,
               f"off-grid max {e['offgrid_max_error']:.3f}" if e.get("offgrid_max_error") is not None else None,
               f"fit residual max {e['max_fit_residual']:.3f}"]
        out.append(f"| TubePumpMap.fmu (0-D) | {t['wall_per_sim_s']:.2g} | fmpy, H = {t['H']:g} s, {t['t_end']:g} s simulated, "
                   f"load {t['load']:.1f} | {', '.join(x for x in err if x)} | the 3-D points (resolution 1) |")
    else:
        out.append(f"| TubePumpMap.fmu (0-D) | not measured | (run `.venv/bin/python scripts/results/pump_map.py time`) | | |")
    pts = [p for p in m["points"] if p.get("wall_s") and p["t_end"] > p["t_base"]]
    if pts:
        per = sorted(p["wall_s"] / (p["t_end"] - p["t_base"]) for p in pts)
        loads = [p["max_load"] for p in pts if p.get("max_load") is not None]
        out.append(f"| TubePump.fmu `{m['scene']['name']}`, resolution 1, the map's {len(pts)} points | {per[len(per) // 2]:.1f} "
                   f"(median; {per[0]:.1f}-{per[-1]:.1f}) | the records' wall time, one thread, loaded host"
                   + (f" (load up to {max(loads):.1f})" if loads else "") + f" | cycle-mean sd up to {e['cycle_mean_sd_max']:.3f} | itself (the spread of its cycle means) |")
    if resolution.exists():
        rows = list(csv.DictReader(open(resolution)))
        num = lambda r, k: float(r[k]) if r.get(k) not in (None, "", "None") else None
        if rows:
            finest = rows[-1]
            for r in rows:
                quiet, loaded = num(r, "s_per_sim_s_1thread"), num(r, "wall_per_sim_s")
                how = "quiet bench, one thread" if quiet is not None else "the records' wall time, loaded host"
                dq0 = abs(num(r, "Q0") - num(finest, "Q0"))
                dq20 = abs(num(r, "Q20") - num(finest, "Q20"))
                err = "0 (the reference)" if r is finest else f"Q0 {dq0:.3f}, Q(20) {dq20:.3f}"
                out.append(f"| TubePump.fmu paper_loop at 4 Hz, resolution {r['resolution']} ({r['grid']}, dt {float(r['dt']):.3g} s) | "
                           f"{quiet if quiet is not None else loaded:.1f} | {how} | {err} | resolution {finest['resolution']} |")
        else:
            out.append("| 3-D resolutions | | docs/results/resolution/resolution.csv has no complete resolution yet | | |")
    else:
        out.append("| 3-D resolutions | | not yet measured (docs/results/resolution/resolution.csv absent: the study is under way) | | |")
    return "\n".join(out)


def time_0d(t_end=10.0, H=0.01, out=RUNTIME_0D):
    """The 0-D pump's wall time per simulated second in fmpy (one instance, the
    shipped map, 4 Hz, a held head), the best of three runs."""
    import os
    import time as clock

    sys.path.insert(0, str(ROOT / "scripts" / "examples"))
    import cosim

    best = math.inf
    for _ in range(3):
        p = cosim.pump_map(pressure_head=10.0)
        n = int(round(t_end / H))
        t0 = clock.perf_counter()
        for _ in range(n):
            p.step(H)
        best = min(best, clock.perf_counter() - t0)
        p.free()
    cosim.cleanup()
    load = os.getloadavg()[0]
    rec = {"wall_per_sim_s": best / t_end, "H": H, "t_end": t_end, "steps": int(round(t_end / H)), "load": load,
           "fmu": "build/TubePumpMap.fmu", "how": "fmpy FMU2Slave.doStep in a loop, the head held, the best of three runs",
           "made": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")}
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(rec, indent=1) + "\n")
    print(f"pump_map.py: {out.relative_to(ROOT)}: {1e3 * rec['wall_per_sim_s']:.2f} ms per simulated second (load {load:.1f})")


def floats(text):
    return [float(x) for x in text.split(",") if x]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="what", required=True)
    b = sub.add_parser("build", help="a map from the points.csv of sets already run")
    b.add_argument("--sets", nargs="+", required=True, help="set folders (each with points.csv and base_scene.json)")
    b.add_argument("--out", required=True)
    b.add_argument("--heads", help="LO,HI: leave out the nodes whose heads do not span them")
    b.add_argument("--offgrid", nargs="*", default=[], help="sets of 3-D points on no grid line: each against the map")
    for s in (b,):
        s.add_argument("--a0", type=float)
        s.add_argument("--d0", type=float)
        s.add_argument("--grid-f", type=float)
    sh = sub.add_parser("shipped", help=f"{SHIPPED.relative_to(ROOT)} from the shipped sweep's sets under docs/results/long/warm/")
    sh.add_argument("--warm", default=str(WARM), help="where the sets are (default docs/results/long/warm)")
    r = sub.add_parser("report", help="a map's coverage, fit and errors as markdown")
    r.add_argument("map")
    r.add_argument("--offgrid", nargs="*", default=[], help="sets of 3-D points on no grid line: each against the map")
    ti = sub.add_parser("time", help="the 0-D pump's run time in fmpy (run with .venv/bin/python, after scripts/build_fmu.sh)")
    ti.add_argument("--t-end", type=float, default=10.0)
    ti.add_argument("--H", type=float, default=0.01)
    w = sub.add_parser("sweep", help="run the points of a map for any loop scene (warm_points.py), then build it")
    w.add_argument("--scene", required=True, help="a built-in loop scene or a scene JSON file")
    w.add_argument("--base", required=True, help="a saved state of that scene to start every point from")
    w.add_argument("--dir", required=True, help="the sweep's folder (its sets: line, grid)")
    w.add_argument("--f", required=True, help="frequencies of the line, Hz (comma-separated)")
    w.add_argument("--heads", default="0,20", help="heads at every node, dyne/cm2")
    w.add_argument("--a0", type=float, help="the line's amplitude (default: the base state's)")
    w.add_argument("--d0", type=float, help="the line's duty (default: the base state's)")
    w.add_argument("--grid-f", type=float, help="the (a, d) grid's frequency (one of --f)")
    w.add_argument("--a", default="", help="the grid's amplitudes")
    w.add_argument("--d", default="", help="the grid's duties")
    w.add_argument("--run", type=float, default=6.0)
    w.add_argument("--window", type=float, default=3.0)
    w.add_argument("--bin", default=str(ROOT / "target" / "release" / "tubepump"))
    w.add_argument("--out", required=True)
    a = ap.parse_args()
    if a.what == "build":
        write(build(a.sets, a.a0, a.d0, a.grid_f, need_heads=floats(a.heads) if a.heads else None, offgrid=a.offgrid), a.out)
    elif a.what == "report":
        m = json.loads(pathlib.Path(a.map).read_text())
        if a.offgrid:
            m["errors"]["offgrid"] = finite_only(offgrid_errors(m, a.offgrid))
        print(report(m))
    elif a.what == "time":
        time_0d(a.t_end, a.H)
    elif a.what == "shipped":
        sets = [pathlib.Path(a.warm) / s for s in SHIPPED_SETS]
        # every node of the shipped sweep runs at 0 and 20 (the curves at more): a node
        # still under way is left out until it has both
        m = build(sets, 0.64, 0.5, 4.0, command="python3 scripts/results/pump_map.py shipped", need_heads=(0.0, 20.0),
                  offgrid=[pathlib.Path(a.warm) / "offgrid"])
        write(m, SHIPPED)
        # docs/pumpmap.md quotes the report between its markers
        doc = ROOT / "docs" / "pumpmap.md"
        text = doc.read_text()
        i, j = text.index(REPORT_BEGIN) + len(REPORT_BEGIN), text.index(REPORT_END)
        m = finite_only(m)
        doc.write_text(text[:i] + "\n" + report(m) + "\n\n" + runtime_table(m, pathlib.Path(a.warm)) + "\n" + text[j:])
        print(f"pump_map.py: {doc.relative_to(ROOT)}: the shipped map's report")
    else:
        base = json.load(__import__("gzip").open(a.base, "rt") if a.base.endswith(".gz") else open(a.base))
        a0 = a.a0 if a.a0 is not None else base["amplitude"]
        d0 = a.d0 if a.d0 is not None else base["duty"]
        heads = floats(a.heads)
        warm = [sys.executable, str(ROOT / "scripts" / "results" / "warm_points.py"), "--scene", a.scene, "--base", a.base,
                "--run", repr(a.run), "--window", repr(a.window), "--bin", a.bin]
        line = [f"f={f!r},a={a0!r},d={d0!r},dp={dp!r}" for f in floats(a.f) for dp in heads]
        sets = [pathlib.Path(a.dir) / "line"]
        subprocess.run(warm + ["--set-name", "line", "--out", str(sets[0]), "--points", *line], check=True)
        if a.grid_f is not None and (a.a or a.d):
            grid = [f"f={a.grid_f!r},a={x!r},d={y!r},dp={dp!r}" for x in floats(a.a) or [a0] for y in floats(a.d) or [d0]
                    for dp in heads if (key(x), key(y)) != (key(a0), key(d0))]
            sets.append(pathlib.Path(a.dir) / "grid")
            subprocess.run(warm + ["--set-name", "grid", "--out", str(sets[1]), "--points", *grid], check=True)
        write(build(sets, a0, d0, a.grid_f), a.out)


if __name__ == "__main__":
    main()
