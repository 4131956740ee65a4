"""Shared machinery of the result studies (docs/results.md).

* `run_point(...)`: one FMU instance (fmpy FMU2Slave, threads=1), parameters set
  before initialisation, inputs (constant or a function of t) set before every
  communication step, outputs collected after each step into arrays.  The
  return value is a plain dict (JSON-serialisable): the time series, the wall
  time, whether the run finished, and the FMU's log messages when it did not.
* `sweep(study, points, func, ...)`: runs the points as parallel tasks on Dask
  (a LocalCluster of n_workers single-threaded worker processes by default,
  or the scheduler named by --scheduler), stores each finished point as
  docs/results/<study>/points/<key>.json as soon as it comes back, skips the
  points already on disk (so a sweep is restartable) and shows a progress bar.
* `cli(...)`: the command line every study script shares.
* small helpers: station spread, table writing.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time
from ctypes import byref

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU = ROOT / "build" / "TubePump.fmu"
CLI = ROOT / "target" / "release" / "tubepump"
RESULTS = ROOT / "docs" / "results"

OUTPUTS = [
    "net_flow", "mean_net_flow", "cycle_net_flow", "pumping_flow",
    "flux_1", "flux_2", "flux_3", "flux_4", "flux_5",
    "wall_displacement", "target_displacement", "volume_change",
    "pump_power", "work", "cycle_work", "cfl", "max_abs_u", "mean_uz",
    "mixing_index", "mixing_entropy", "mixing_entropy_rate", "phase",
]
INT_OUTPUTS = ["cycles", "substeps", "retries"]

_UNZIP = {}


def _unzipdir(fmu_path: str) -> str:
    """Extract the FMU once per process (a worker reuses it for all its tasks)."""
    from fmpy import extract

    if fmu_path not in _UNZIP:
        _UNZIP[fmu_path] = extract(fmu_path, unzipdir=tempfile.mkdtemp(prefix="TubePump_"))
    return _UNZIP[fmu_path]


_MESSAGES: dict[str, list] = {}
_LOGGER = None


def _logger():
    global _LOGGER
    if _LOGGER is None:
        from fmpy.fmi2 import fmi2CallbackLoggerTYPE

        def log(env, instance, status, category, message):
            box = _MESSAGES.get(instance.decode())
            if box is not None:
                box.append((int(status), category.decode(), message.decode()))

        _LOGGER = fmi2CallbackLoggerTYPE(log)
    return _LOGGER


class Pump:
    """One TubePump FMU instance, driven as a user drives it (fmpy FMU2Slave)."""

    _count = 0

    def __init__(self, fmu_path: str | os.PathLike = FMU, logging_on: bool = False):
        from fmpy import calloc, free, read_model_description
        from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE,
                               fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions)
        from fmpy.logging import addLoggerProxy

        fmu_path = str(fmu_path)
        self.md = read_model_description(fmu_path)
        self.var = {v.name: v for v in self.md.modelVariables}
        Pump._count += 1
        self.name = f"pump{os.getpid()}_{Pump._count}"
        self.messages = []
        _MESSAGES[self.name] = self.messages
        cb = fmi2CallbackFunctions()
        cb.logger = _logger()
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(cb))
        self._cb = cb
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=_unzipdir(fmu_path),
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=self.name)
        self.fmu.instantiate(callbacks=cb, loggingOn=logging_on)
        self.t = 0.0
        self._real_out = [n for n in OUTPUTS if n in self.var]
        self._real_vr = [self.var[n].valueReference for n in self._real_out]
        self._int_out = [n for n in INT_OUTPUTS if n in self.var]
        self._int_vr = [self.var[n].valueReference for n in self._int_out]

    def set(self, **values):
        for name, value in values.items():
            v = self.var[name]
            vr = [v.valueReference]
            if v.type == "Real":
                self.fmu.setReal(vr, [float(value)])
            elif v.type == "Integer":
                self.fmu.setInteger(vr, [int(value)])
            elif v.type == "Boolean":
                self.fmu.setBoolean(vr, [bool(value)])
            else:
                self.fmu.setString(vr, [str(value)])

    def get(self, name):
        v = self.var[name]
        vr = [v.valueReference]
        if v.type == "Real":
            return self.fmu.getReal(vr)[0]
        if v.type == "Integer":
            return self.fmu.getInteger(vr)[0]
        if v.type == "Boolean":
            return self.fmu.getBoolean(vr)[0]
        return self.fmu.getString(vr)[0].decode()

    def initialize(self, **params):
        self.fmu.setupExperiment(startTime=0.0)
        self.set(**params)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.t = 0.0

    def step(self, h):
        self.fmu.doStep(currentCommunicationPoint=self.t, communicationStepSize=h)
        self.t += h

    def outputs(self):
        d = dict(zip(self._real_out, self.fmu.getReal(self._real_vr)))
        d.update(zip(self._int_out, self.fmu.getInteger(self._int_vr)))
        return d

    def free(self):
        try:
            self.fmu.terminate()
        except Exception:
            pass
        try:
            self.fmu.freeInstance()
        except Exception:
            pass
        _MESSAGES.pop(self.name, None)


INTEGRATE = ["flux_1", "flux_2", "flux_3", "flux_4", "flux_5", "mean_uz", "pumping_flow", "pump_power"]


def run_point(params: dict, t_end: float, comm_step: float = 0.05, inputs=None,
              fmu_path: str | os.PathLike = FMU, keep=None, every: int = 1, dense_tail: float = 0.0,
              info=("h", "Nx", "Ny", "Nz", "substep_max", "n_stations",
                    "station_z_1", "station_z_2", "station_z_3", "station_z_4", "station_z_5",
                    "scene_json")):
    """Run one FMU instance from rest to t_end.

    params: parameters set before initialisation (scene, mu, dt, ...; threads
      is 1 unless given); the inputs frequency/amplitude/duty may be here too.
    inputs: None, a dict of constant inputs, or a function t -> dict, applied
      before each communication step that starts at t.
    After every communication step the outputs in INTEGRATE are integrated in
    time (right-endpoint rule, as docs/method.md 6 integrates Q: with comm_step = dt
    this is the FMU's own rule). keep: output names kept as time series
    (default all), every n-th communication point (and the last), and every
    point of the last dense_tail seconds.
    Returns a JSON-able dict: params, t_end, comm_step, finished, t_reached,
    wall_s, series {name: [..]} (with int_<name> the running integrals),
    final {name: value}, messages (warnings and errors of the FMU's log), info.
    """
    from fmpy.fmi1 import FMICallException

    params = dict(params)
    params.setdefault("threads", 1)
    pump = Pump(fmu_path)
    out = {"params": params, "t_end": t_end, "comm_step": comm_step,
           "inputs": inputs if isinstance(inputs, dict) else None}
    series = {"t": []}
    finished = False
    error = None
    integ = {k: 0.0 for k in INTEGRATE}
    retries_total = 0
    wall0 = time.perf_counter()
    try:
        try:
            pump.initialize(**params)
        except FMICallException as e:
            error = f"initialisation failed (status {e.status})"
            raise
        out["info"] = {}
        for name in info:
            if name in pump.var:
                v = pump.get(name)
                if name == "scene_json":
                    try:
                        v = json.loads(v)
                    except Exception:
                        pass
                out["info"][name] = v
        n = int(math.ceil(t_end / comm_step - 1e-9))
        for i in range(n):
            t = pump.t
            h = comm_step if i < n - 1 else t_end - i * comm_step
            if callable(inputs):
                pump.set(**inputs(t))
            elif isinstance(inputs, dict):
                pump.set(**inputs)
            try:
                pump.step(h)
            except FMICallException as e:
                error = f"fmi2DoStep from t = {t:.6g} s (h = {h:g} s) returned status {e.status}"
                out["failed_at"] = t
                out["failed_status"] = e.status
                raise
            o = pump.outputs()
            retries_total += int(o.get("retries", 0))
            for k in INTEGRATE:
                if k in o:
                    integ[k] += h * o[k]
            if (i + 1) % every == 0 or i == n - 1 or pump.t > t_end - dense_tail + 1e-9:
                series["t"].append(pump.t)
                for k, v in o.items():
                    if keep is None or k in keep:
                        series.setdefault(k, []).append(v)
                for k in INTEGRATE:
                    if keep is None or k in keep or True:
                        series.setdefault("int_" + k, []).append(integ[k])
        finished = True
    except FMICallException:
        pass
    finally:
        out["wall_s"] = time.perf_counter() - wall0
        out["finished"] = finished
        out["t_reached"] = pump.t if finished else out.get("failed_at", 0.0)
        out["series"] = series
        out["final"] = {k: v[-1] for k, v in series.items() if v}
        out["means"] = {k: integ[k] / out["t_reached"] for k in INTEGRATE} if out["t_reached"] > 0 else {}
        out["messages"] = [m for m in pump.messages if m[0] >= 1][-10:]
        out["retries_total"] = retries_total
        if error:
            out["error"] = error
        pump.free()
    return out


def window_mean(r, name, t0):
    """Mean of output `name` over [t0, t_end] from the running integral int_<name>."""
    import numpy as np

    t = np.asarray(r["series"]["t"])
    I = np.asarray(r["series"]["int_" + name])
    if t0 <= 0:
        return float(I[-1] / t[-1])
    j = int(np.argmin(abs(t - t0)))
    return float((I[-1] - I[j]) / (t[-1] - t[j]))


def flow_summary(r, t0=0.0):
    """The five stations' mean flux over [t0, t_end], their spread (max - min),
    the box-mean drift mean_uz and the pumping flow (Q - mean_uz * disc area,
    right end) over the same window."""
    st = [window_mean(r, f"flux_{q}", t0) for q in range(1, 6)]
    return {"stations": st, "right": st[-1], "spread": max(st) - min(st),
            "mean_uz": window_mean(r, "mean_uz", t0),
            "pumping": window_mean(r, "pumping_flow", t0)}


# ---------------------------------------------------------------------------
# Sweeps on Dask


def points_dir(study: str) -> pathlib.Path:
    d = RESULTS / study / "points"
    d.mkdir(parents=True, exist_ok=True)
    return d


def load_points(study: str) -> dict:
    d = points_dir(study)
    res = {}
    for p in sorted(d.glob("*.json")):
        with open(p) as f:
            res[p.stem] = json.load(f)
    return res


def _save(path: pathlib.Path, value):
    tmp = path.with_suffix(".json.tmp")
    with open(tmp, "w") as f:
        json.dump(value, f, separators=(",", ":"))
    os.replace(tmp, path)


def sweep(study: str, points: dict, func, scheduler: str | None = None,
          n_workers: int = 2, force: bool = False, is_done=None):
    """Run func(**kwargs) for every key -> kwargs in `points` that has no file yet.

    Each finished point is written to docs/results/<study>/points/<key>.json at
    once (so an interrupted sweep keeps what it finished and skips it the next
    time). Returns {key: result} for all points (old and new).
    """
    from dask.distributed import Client, LocalCluster, as_completed
    from tqdm import tqdm

    d = points_dir(study)
    if is_done is None:
        def is_done(path, kw):
            return path.exists()
    todo = {k: kw for k, kw in points.items() if force or not is_done(d / f"{k}.json", kw)}
    print(f"[{study}] {len(points)} points, {len(points) - len(todo)} already on disk, {len(todo)} to run",
          flush=True)
    if todo:
        if scheduler:
            client = Client(scheduler)
            cluster = None
        else:
            cluster = LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                                   dashboard_address=None, memory_limit=0)
            client = Client(cluster)
        # the task functions come from the study scripts and use this module:
        # the workers import it from this checkout's path (a remote cluster
        # needs the same checkout, FMU and CLI at the same path on its nodes)
        here = str(pathlib.Path(__file__).resolve().parent)

        def _add_path(p=here):
            if p not in sys.path:
                sys.path.insert(0, p)

        client.run(_add_path)
        try:
            futs = {}
            # the largest first: long tasks do not end up alone at the tail
            for k, kw in todo.items():
                f = client.submit(func, **kw, key=f"{study}-{k}", pure=False)
                futs[f] = k
            bar = tqdm(total=len(futs), desc=study, unit="pt", file=sys.stdout, mininterval=5)
            for f in as_completed(futs):
                k = futs[f]
                try:
                    r = f.result()
                except Exception as e:  # a crashed task: keep going, record nothing
                    print(f"[{study}] point {k} raised {e!r}", flush=True)
                    bar.update(1)
                    continue
                _save(d / f"{k}.json", compact(r) if r.get("series") and "tail" not in r else r)
                bar.update(1)
                bar.set_postfix_str(f"{k}: {r.get('wall_s', 0):.0f}s", refresh=False)
            bar.close()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    return load_points(study)


def cli(description: str):
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--scheduler", default=None,
                    help="address of a running dask scheduler (default: a local cluster)")
    ap.add_argument("--workers", type=int, default=2, help="local cluster workers (default 2)")
    ap.add_argument("--force", action="store_true", help="rerun points already on disk")
    ap.add_argument("--report-only", action="store_true", help="only rebuild CSV/PNG/table from the points on disk")
    return ap


# ---------------------------------------------------------------------------
# Helpers


def time_mean(t, q, t0=0.0):
    """(1/(t_end - t0)) int_t0^t_end q dt by the trapezoid rule over the series,
    with q(0) = 0 at t = 0 (the run starts from rest)."""
    import numpy as np

    t = np.concatenate([[0.0], np.asarray(t, float)])
    q = np.concatenate([[0.0], np.asarray(q, float)])
    m = t >= t0 - 1e-12
    t, q = t[m], q[m]
    if len(t) < 2:
        return float("nan")
    return float(np.trapezoid(q, t) / (t[-1] - t[0])) if hasattr(np, "trapezoid") else \
        float(np.trapz(q, t) / (t[-1] - t[0]))


def md_table(header, rows, floatfmt="{:.4g}"):
    def fmt(x):
        if isinstance(x, float):
            if math.isnan(x):
                return "-"
            return floatfmt.format(x)
        return str(x)

    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in rows:
        lines.append("| " + " | ".join(fmt(x) for x in r) + " |")
    return "\n".join(lines) + "\n"


def write_csv(path, header, rows):
    import csv

    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in rows:
            w.writerow([repr(x) if isinstance(x, float) else x for x in r])


def run_cli(args, check=True, timeout=None):
    """Run target/release/tubepump with the given arguments (for fields/snapshots)."""
    r = subprocess.run([str(CLI)] + [str(a) for a in args], capture_output=True, text=True, timeout=timeout)
    if check and r.returncode != 0:
        raise RuntimeError(f"tubepump {' '.join(map(str, args))}: {r.stderr.strip()}")
    return r


def scene_json(name: str, **sets) -> str:
    """`tubepump scene NAME --set k=v ...` as text (a scene file for the FMU's `scene` parameter)."""
    args = ["scene", name]
    for k, v in sets.items():
        args += ["--set", f"{k}={v}"]
    return run_cli(args).stdout


def scene_file(name: str, directory: pathlib.Path, **sets) -> str:
    """Write a scene file with the given keys changed; returns its absolute path."""
    directory = pathlib.Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    tag = name + "".join(f"_{k}-{v}" for k, v in sorted(sets.items()))
    p = directory / f"{tag}.json"
    if not p.exists():
        p.write_text(scene_json(name, **sets))
    return str(p.resolve())


FLOW_KEEP = ["mean_net_flow", "cycle_net_flow", "net_flow", "pumping_flow", "mean_uz", "wall_displacement",
             "target_displacement", "volume_change", "cycle_work", "work", "cfl", "max_abs_u",
             "flux_1", "flux_2", "flux_3", "flux_4", "flux_5", "mixing_index", "mixing_entropy", "retries"]


def flow_task(scene="fast", frequency=4.0, amplitude=0.64, duty=0.5, t_end=20.0, comm_step=0.004,
              sample=0.1, dense_tail=None, **params):
    """One forced run from rest: constant inputs, the flow outputs kept every
    `sample` s and at every communication step over the last `dense_tail` s
    (default: the last 5 cycles, at most half the run)."""
    if dense_tail is None:
        dense_tail = min(5.0 / frequency, t_end / 2)
    every = max(1, int(round(sample / comm_step)))
    p = {"scene": scene}
    p.update(params)
    r = run_point(p, t_end=t_end, comm_step=comm_step,
                  inputs={"frequency": frequency, "amplitude": amplitude, "duty": duty},
                  keep=FLOW_KEEP, every=every, dense_tail=dense_tail)
    r["forcing"] = {"frequency": frequency, "amplitude": amplitude, "duty": duty}
    r["info"].pop("scene_json", None) if "info" in r else None
    return r


def fkey(f, a=0.64, d=0.5, extra=""):
    return f"f{f:.4g}_a{a:g}_d{d:g}{extra}"


def long_task(study, key, t_end, scene="paper", frequency=4.0, amplitude=0.64, duty=0.5,
              comm_step=0.004, sample=0.1, save_every=2.0, **params):
    """A long forced run that can be extended: it resumes from the FMU state
    (fmi2SerializeFMUstate) saved under docs/results/<study>/scratch/<key>.state
    together with the partial result docs/results/<study>/points/<key>.json,
    runs to t_end, and rewrites both every `save_every` simulated seconds, so a
    killed run loses at most that. Sparse series every `sample` s (with the
    running integrals), plus `tail`: every communication step of the last 5
    cycles before the current end. Returns the result (also on disk)."""
    import numpy as np
    from fmpy.fmi1 import FMICallException

    pdir = points_dir(study)
    sdir = RESULTS / study / "scratch"
    sdir.mkdir(parents=True, exist_ok=True)
    jpath, spath = pdir / f"{key}.json", sdir / f"{key}.state"
    p = {"scene": scene, "threads": 1}
    p.update(params)
    inputs = {"frequency": frequency, "amplitude": amplitude, "duty": duty}
    pump = Pump()
    pump.initialize(**p)
    r = None
    if jpath.exists() and spath.exists():
        r = json.load(open(jpath))
        st = pump.fmu.deSerializeFMUstate(spath.read_bytes())
        pump.fmu.setFMUstate(st)
        pump.fmu.freeFMUstate(st)
        pump.t = r["t_reached"]
        if not r.get("finished_segment", True):
            r = None  # a failed run: start again
    if r is None:
        info = {}
        for name in ("h", "Nx", "Ny", "Nz", "substep_max", "station_z_1", "station_z_5"):
            info[name] = pump.get(name)
        r = {"params": p, "forcing": inputs, "comm_step": comm_step, "info": info, "wall_s": 0.0,
             "t_reached": 0.0, "series": {"t": []}, "integrals": {k: 0.0 for k in INTEGRATE},
             "finished": False}
        pump.t = 0.0
    every = max(1, int(round(sample / comm_step)))
    tail_len = 5.0 / frequency
    tail = {"t": []}
    integ = r["integrals"]
    n_total = int(round(t_end / comm_step))
    i0 = int(round(pump.t / comm_step))
    wall0 = time.perf_counter()
    last_save = pump.t

    def save(done):
        r["wall_s"] += time.perf_counter() - wall0_box[0]
        wall0_box[0] = time.perf_counter()
        r["t_reached"] = pump.t
        r["t_end"] = pump.t
        r["finished"] = done
        r["integrals"] = integ
        r["tail"] = tail
        r["means"] = {k: integ[k] / pump.t for k in INTEGRATE} if pump.t > 0 else {}
        r["final"] = {k: v[-1] for k, v in r["series"].items() if v}
        st = pump.fmu.getFMUstate()
        b = pump.fmu.serializeFMUstate(st)
        pump.fmu.freeFMUstate(st)
        tmp = spath.with_suffix(".tmp")
        tmp.write_bytes(bytes(b))
        os.replace(tmp, spath)
        _save(jpath, r)

    wall0_box = [wall0]
    try:
        for i in range(i0, n_total):
            pump.set(**inputs)
            try:
                pump.fmu.doStep(currentCommunicationPoint=pump.t, communicationStepSize=comm_step)
            except FMICallException as e:
                r["error"] = f"fmi2DoStep from t = {pump.t:.6g} s returned status {e.status}"
                r["messages"] = [m for m in pump.messages if m[0] >= 1][-10:]
                r["finished_segment"] = False
                _save(jpath, r)
                return r
            pump.t = (i + 1) * comm_step
            o = pump.outputs()
            for k in INTEGRATE:
                integ[k] += comm_step * o[k]
            if pump.t > t_end - tail_len - 1e-9:
                tail["t"].append(pump.t)
                for k in FLOW_KEEP:
                    if k in o:
                        tail.setdefault(k, []).append(o[k])
            if (i + 1) % every == 0:
                s = r["series"]
                s["t"].append(pump.t)
                for k in FLOW_KEEP:
                    if k in o:
                        s.setdefault(k, []).append(o[k])
                for k in INTEGRATE:
                    s.setdefault("int_" + k, []).append(integ[k])
            if pump.t - last_save >= save_every - 1e-9 and i + 1 < n_total:
                save(False)
                last_save = pump.t
        save(True)
    finally:
        pump.free()
    return r


TAIL_KEEP = ["flux_5", "wall_displacement", "target_displacement"]
TAIL_MAX = 600


def _round(v, digits=7):
    if isinstance(v, float) and math.isfinite(v) and v != 0.0:
        return float(f"{v:.{digits}g}")
    return v


def compact(r, sample=0.1):
    """Shrinks a flow result for the repository: the series keeps the points on
    the `sample` grid (with every running integral), the dense points after the
    first off-grid one go to `tail` (TAIL_KEEP outputs only); values are
    rounded to 7 significant digits (the integrals and t are kept exact)."""
    s = r.get("series", {})
    t = s.get("t", [])
    if not t or r.get("compact"):
        return r
    on = [i for i, x in enumerate(t) if abs(x / sample - round(x / sample)) < 1e-6 or i == len(t) - 1]
    dense = [i for i in range(len(t)) if i not in set(on)]
    first_dense = dense[0] if dense else len(t)
    tail_idx = list(range(first_dense, len(t)))
    if len(tail_idx) > TAIL_MAX:  # decimate evenly (low frequencies: 5 cycles are long)
        step = int(math.ceil(len(tail_idx) / TAIL_MAX))
        tail_idx = tail_idx[::-1][::step][::-1]
    new = {}
    for k, v in s.items():
        if len(v) != len(t):
            new[k] = v
            continue
        keep_exact = k == "t" or k.startswith("int_")
        new[k] = [v[i] if keep_exact else _round(v[i]) for i in on]
    if tail_idx and "tail" not in r:
        r["tail"] = {k: [s[k][i] if k == "t" else _round(s[k][i]) for i in tail_idx]
                     for k in ["t"] + TAIL_KEEP if k in s}
    r["series"] = new
    r["compact"] = True
    return r


def compact_dir(study, limit=150_000):
    for p in points_dir(study).glob("*.json"):
        if p.stat().st_size > limit:
            r = json.load(open(p))
            if r.get("compact") and "tail" in r:  # again with the current limits
                tl = r["tail"]
                idx = list(range(len(tl["t"])))
                if len(idx) > TAIL_MAX:
                    step = int(math.ceil(len(idx) / TAIL_MAX))
                    idx = idx[::-1][::step][::-1]
                r["tail"] = {k: [v[i] for i in idx] for k, v in tl.items() if k == "t" or k in TAIL_KEEP}
                _save(p, r)
            elif not r.get("compact"):
                _save(p, compact(r))


def compact_long(study):
    """Shrinks the long runs' files for the repository (run when they are
    stopped; a resumed run rebuilds its tail): the tail keeps TAIL_KEEP at
    most TAIL_MAX points, the series' values are rounded to 7 digits (the
    running integrals and t are kept exact)."""
    for p in points_dir(study).glob("*.json"):
        r = json.load(open(p))
        tl = r.get("tail", {})
        if tl.get("t"):
            idx = list(range(len(tl["t"])))
            if len(idx) > TAIL_MAX:
                step = int(math.ceil(len(idx) / TAIL_MAX))
                idx = idx[::-1][::step][::-1]
            r["tail"] = {k: [v[i] if k == "t" else _round(v[i]) for i in idx]
                         for k, v in tl.items() if k == "t" or k in TAIL_KEEP}
        r["series"] = {k: (v if (k == "t" or k.startswith("int_")) else [_round(x) for x in v])
                       for k, v in r.get("series", {}).items()}
        _save(p, r)
