"""TubePump.fmu and Windkessel.fmu coupled by libcosim (the Open Simulation
Platform's co-simulation library, through libcosimpy from PyPI) from an
OspSystemStructure.xml that names the two FMUs, their start values and the two
connections (loop_flow -> flow, pressure_head -> pressure_head). libcosim's
fixedStep algorithm steps every FMU from t_n to t_n + H with the inputs it had at
t_n (a Jacobi exchange), like scripts/examples/cosim.py's `explicit`.

    .venv/bin/python scripts/examples/coupled_libcosim.py [--t-end 3] [--H 0.01] [--R 10] [--C 0.05]

writes the system structure to scripts/examples/osp/OspSystemStructure.xml (the
committed copy is the default case) and prints the cycle means over the last 2 s.
"""
import argparse
import pathlib

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
OSP_DIR = ROOT / "scripts" / "examples" / "osp"

TEMPLATE = """<?xml version="1.0" encoding="utf-8"?>
<!-- TubePump (fast_loop) in a Windkessel loop, for libcosim (scripts/examples/coupled_libcosim.py writes it). -->
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <StartTime>0.0</StartTime>
  <BaseStepSize>{H}</BaseStepSize>
  <Algorithm>fixedStep</Algorithm>
  <Simulators>
    <Simulator name="pump" source="{pump}">
      <InitialValues>
        <InitialValue variable="scene"><String value="{scene}"/></InitialValue>
        <InitialValue variable="threads"><Integer value="1"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="windkessel" source="{wk}">
      <InitialValues>
        <InitialValue variable="C"><Real value="{C}"/></InitialValue>
        <InitialValue variable="R"><Real value="{R}"/></InitialValue>
      </InitialValues>
    </Simulator>
  </Simulators>
  <Connections>
    <VariableConnection>
      <Variable simulator="pump" name="loop_flow"/>
      <Variable simulator="windkessel" name="flow"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="windkessel" name="pressure_head"/>
      <Variable simulator="pump" name="pressure_head"/>
    </VariableConnection>
  </Connections>
</OspSystemStructure>
"""


def write_structure(H, C, R, scene="fast_loop", directory=OSP_DIR):
    directory = pathlib.Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    def rel(p):
        # relative inside the repository (the committed copy), absolute elsewhere
        try:
            return str(pathlib.Path("../" * len(directory.resolve().relative_to(ROOT).parts)) / p)
        except ValueError:
            return str(ROOT / p)

    text = TEMPLATE.format(H=repr(H), C=repr(C), R=repr(R), scene=scene, pump=rel("build/TubePump.fmu"), wk=rel("build/Windkessel.fmu"))
    path = directory / "OspSystemStructure.xml"
    path.write_text(text)
    return path


def run(H=0.01, C=0.05, R=10.0, t_end=3.0, directory=OSP_DIR):
    """Runs the system structure; returns t, Q (pump's loop_flow), dp (the head
    the Windkessel hands over) at every communication point after the first."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)

    path = write_structure(H, C, R, directory=directory)
    ex = CosimExecution.from_osp_config_file(osp_path=str(path.parent))
    pump = ex.slave_index_from_instance_name("pump")
    wk = ex.slave_index_from_instance_name("windkessel")
    vr = lambda s, name: next(v.reference for v in ex.slave_variables(s) if v.name.decode() == name)
    q_ref, dp_ref = vr(pump, "loop_flow"), vr(wk, "pressure_head")
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    n = int(round(t_end / H))
    t, q, dp = [], [], []
    for k in range(n):
        assert ex.step(), f"libcosim step {k} failed"
        t.append((k + 1) * H)
        q.append(obs.last_real_values(pump, [q_ref])[0])
        dp.append(obs.last_real_values(wk, [dp_ref])[0])
    return np.array(t), np.array(q), np.array(dp)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--t-end", type=float, default=3.0)
    ap.add_argument("--H", type=float, default=0.01)
    ap.add_argument("--C", type=float, default=0.05)
    ap.add_argument("--R", type=float, default=10.0)
    a = ap.parse_args()
    import sys

    sys.path.insert(0, str(ROOT / "scripts" / "examples"))
    from cosim import cycle_means

    t, q, dp = run(a.H, a.C, a.R, a.t_end)
    f = 4.0
    qm, pm = cycle_means(t, q, f, a.t_end - 2.0), cycle_means(t, dp, f, a.t_end - 2.0)
    print(f"libcosim: cycle means over {a.t_end - 2:g}-{a.t_end:g} s: Q = {qm.mean():.4f} +- {qm.std():.4f} cm3/s, dp = {pm.mean():.4f} +- {pm.std():.4f} dyne/cm2, dp/(R Q) = {pm.mean() / (a.R * qm.mean()):.4f}")


if __name__ == "__main__":
    main()
