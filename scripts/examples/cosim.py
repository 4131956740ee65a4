"""A small fixed-step co-simulation master over fmpy for TubePump.fmu and
Windkessel.fmu: the explicit (Jacobi) exchange and an iterated coupling that
redoes each step with fmi2GetFMUstate/fmi2SetFMUstate until the exchanged head
converges (secant on the head). Used by coupled_fmpy.py, the stability study
(coupling_stability.py), the graft study (graft_study.py) and tests/fmu/.

Jacobi: at each communication point t_n both FMUs' outputs are read, handed to
the other (pump: pressure_head <- Windkessel's pressure_head; Windkessel: flow <-
pump's loop_flow), and both step from t_n to t_n + H with those inputs held.
This is what libcosim's fixed-step algorithm does, so the two masters take the
same steps (docs/coupling.md).
"""
import pathlib
import shutil
import tempfile

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parents[2]
PUMP_FMU = ROOT / "build" / "TubePump.fmu"
WK_FMU = ROOT / "build" / "Windkessel.fmu"


class Unit:
    """One FMU instance with values by name."""

    _extracted = {}

    def __init__(self, path, name, **values):
        path = str(path)
        if path not in Unit._extracted:
            Unit._extracted[path] = (extract(path, unzipdir=tempfile.mkdtemp(prefix="cosim")), read_model_description(path))
        unzipdir, md = Unit._extracted[path]
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.ty = {v.name: v.type for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate(loggingOn=False)
        self.fmu.setupExperiment(startTime=0.0)
        self.set(**values)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.t = 0.0

    def set(self, **values):
        for k, v in values.items():
            ty = self.ty[k]
            if ty == "Real":
                self.fmu.setReal([self.vr[k]], [float(v)])
            elif ty == "Integer":
                self.fmu.setInteger([self.vr[k]], [int(v)])
            elif ty == "Boolean":
                self.fmu.setBoolean([self.vr[k]], [bool(v)])
            else:
                self.fmu.setString([self.vr[k]], [str(v)])

    def get(self, name):
        if self.ty[name] == "Integer":
            return self.fmu.getInteger([self.vr[name]])[0]
        return self.fmu.getReal([self.vr[name]])[0]

    def step(self, h):
        self.fmu.doStep(currentCommunicationPoint=self.t, communicationStepSize=h)
        self.t += h

    def save(self):
        return self.fmu.getFMUstate(), self.t

    def restore(self, saved):
        self.fmu.setFMUstate(saved[0])
        self.t = saved[1]

    def drop(self, saved):
        self.fmu.freeFMUstate(saved[0])

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def pump(scene="fast_loop", **values):
    return Unit(PUMP_FMU, "pump", scene=scene, threads=1, **values)


def windkessel(**values):
    return Unit(WK_FMU, "windkessel", **values)


class Diverged(Exception):
    """The coupling left the pump's head range (|dp| > 2e4 dyne/cm2) or a step failed."""

    def __init__(self, t, message):
        super().__init__(f"t = {t:.4f} s: {message}")
        self.t = t


def explicit(p, w, H, t_end, record=None):
    """Jacobi exchange with communication step H from t = 0 to t_end. Returns
    arrays t, Q (loop_flow), dp (the head handed to the pump), and any `record`
    outputs of the Windkessel; raises Diverged when the head is refused."""
    n = int(round(t_end / H))
    ts, qs, dps, extra = [0.0], [p.get("loop_flow")], [w.get("pressure_head")], {k: [w.get(k)] for k in record or []}
    for k in range(n):
        q, dp = qs[-1], dps[-1]
        try:
            p.set(pressure_head=dp)
        except FMICallException:
            raise Diverged(p.t, f"head {dp:.4g} dyne/cm2 refused by TubePump (|dp| <= 2e4)")
        w.set(flow=q)
        try:
            p.step(H)
            w.step(H)
        except FMICallException as e:
            raise Diverged(p.t, f"step failed: {e}")
        ts.append((k + 1) * H)
        qs.append(p.get("loop_flow"))
        dps.append(w.get("pressure_head"))
        for key in extra:
            extra[key].append(w.get(key))
    out = {"t": np.array(ts), "Q": np.array(qs), "dp": np.array(dps)}
    out.update({k: np.array(v) for k, v in extra.items()})
    return out


def iterated(p, w, H, t_end, tol=1e-3, max_iter=20):
    """Each step redone from its start (fmi2GetFMUstate/fmi2SetFMUstate on both
    FMUs) until the head the pump held over the step equals the head the
    Windkessel ends it with, to `tol` dyne/cm2: secant on r(g) = dp_end(g) - g,
    started from the explicit guess g0 = dp(t_n) and g1 = dp_end(g0). Returns the
    arrays and the pump steps taken per communication step (1 = explicit cost)."""
    n = int(round(t_end / H))
    ts, qs, dps, iters = [0.0], [p.get("loop_flow")], [w.get("pressure_head")], []
    for k in range(n):
        sp, sw = p.save(), w.save()

        def trial(g):
            p.restore(sp)
            w.restore(sw)
            if abs(g) > 2e4:
                raise Diverged(p.t, f"iterate head {g:.4g} out of range")
            p.set(pressure_head=g)
            p.step(H)
            q = p.get("loop_flow")
            w.set(flow=q)
            w.step(H)
            return q, w.get("pressure_head")

        g0 = dps[-1]
        q, d0 = trial(g0)
        r0, used = d0 - g0, 1
        g1 = d0
        while True:
            q, d1 = trial(g1)
            used += 1
            r1 = d1 - g1
            if abs(r1) <= tol or used >= max_iter:
                break
            slope = (r1 - r0) / (g1 - g0) if g1 != g0 else -1.0
            g0, r0, g1 = g1, r1, g1 - r1 / slope
        if abs(r1) > tol:
            raise Diverged(p.t, f"no convergence in {max_iter} trials (residual {r1:.3g})")
        p.drop(sp)
        w.drop(sw)
        ts.append((k + 1) * H)
        qs.append(q)
        dps.append(d1)
        iters.append(used)
    return {"t": np.array(ts), "Q": np.array(qs), "dp": np.array(dps), "trials": np.array(iters)}


def cycle_means(t, x, f, t_from):
    """Means of x over whole forcing cycles (period 1/f) from t_from on."""
    T = 1.0 / f
    out = []
    k = max(0, int(np.ceil(t_from / T - 1e-9)))
    while (k + 1) * T <= t[-1] + 1e-9:
        m = (t >= k * T - 1e-9) & (t <= (k + 1) * T + 1e-9)
        tt, xx = t[m], x[m]
        out.append(np.trapezoid(xx, tt) / (tt[-1] - tt[0]))
        k += 1
    return np.array(out)


def cleanup():
    for d, _ in Unit._extracted.values():
        shutil.rmtree(d, ignore_errors=True)
    Unit._extracted.clear()
