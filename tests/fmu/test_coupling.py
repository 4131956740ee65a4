"""TubePump + Windkessel coupled, on short fast_loop runs: the fmpy master and
libcosim (from an OspSystemStructure.xml) agree, the iterated coupling (FMU
states, secant on the head) converges where the explicit exchange fails, and a
master stops with the FMU's message when TubePump answers fmi2Discard
(docs/coupling.md "When TubePump answers fmi2Discard")."""
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from fmpy.fmi2 import fmi2LastSuccessfulTime
from fmpy.validation import validate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts" / "examples"))
import cosim  # noqa: E402
import coupled_libcosim  # noqa: E402
from conftest import DISCARD, ERROR  # noqa: E402


pytestmark = pytest.mark.usefixtures("coupled_fmus")


@pytest.mark.parametrize("fmu", ["TubePump.fmu", "Windkessel.fmu"])
def test_both_fmus_validate(fmu):
    assert validate_fmu(str(ROOT / "build" / fmu)) == []


def test_fmpy_master_and_libcosim_agree(tmp_path):
    # Both are Jacobi masters taking the same steps on the same deterministic FMUs:
    # they must agree to rounding (seen: 3e-13); 1e-9 leaves room for the order of
    # floating-point operations, and a wrong connection or step differs by O(0.1).
    H, C, R, T = 0.01, 0.05, 10.0, 0.3
    p, w = cosim.pump(), cosim.windkessel(C=C, R=R)
    r = cosim.explicit(p, w, H, T)
    p.free()
    w.free()
    t, q, dp = coupled_libcosim.run(H, C, R, T, directory=tmp_path)
    assert len(t) == len(r["t"]) - 1
    assert np.allclose(t, r["t"][1:])
    assert np.abs(q - r["Q"][1:]).max() < 1e-9, np.abs(q - r["Q"][1:]).max()
    assert np.abs(dp - r["dp"][1:]).max() < 1e-9, np.abs(dp - r["dp"][1:]).max()
    assert np.abs(q).max() > 0.1 and np.abs(dp).max() > 0.1, "the loop moves"


def swing(r, T):
    late = r["dp"][r["t"] >= T / 2]
    return np.abs(late - late.mean()).max()


def test_iterated_coupling_converges_where_the_explicit_one_fails():
    # A stiff bed (R = 500 >> the pump's R_p ~ 48-70, C = 1e-4: R C = 0.05 s) at
    # H = 0.03 s, three times the lumped limit of 0.009-0.011 s (docs/coupling.md):
    # the explicit exchange's head grows out of TubePump's range at t = 0.54 s.
    # The reference is the explicit exchange at H = 0.005 (stable): the head swings
    # there too (the pump's pulsating flow through R), by some hundreds of dyne/cm2.
    C, R, T = 1e-4, 500.0, 0.8

    def run(scheme, H):
        p, w = cosim.pump(), cosim.windkessel(C=C, R=R)
        try:
            return scheme(p, w, H, T)
        finally:
            p.free()
            w.free()

    reference = run(cosim.explicit, 0.005)
    with pytest.raises(cosim.Diverged) as refused:
        run(cosim.explicit, 0.03)
    # the explicit master stops at the refused head, with TubePump's own words
    assert refused.value.status == DISCARD and "fmi2SetReal(pressure_head" in str(refused.value), refused.value
    assert "`pressure_head`: allowed -20000 to 20000 dyne/cm2; not applied" in refused.value.fmu_message
    r = run(lambda p, w, H, T: cosim.iterated(p, w, H, T, tol=1e-3), 0.03)
    assert swing(r, T) <= 2 * swing(reference, T), (swing(r, T), swing(reference, T))
    assert np.abs(r["dp"]).max() < 2e4
    assert r["trials"].mean() < 6, r["trials"]


# fast_loop at dt = 0.004 s (8 times its own; the baffle's tethers are explicit and
# go unstable) with no retries: the FMU discards the step from t = 0.09 s.
UNSTABLE = {"dt": 0.004, "max_retries": 0}


def test_a_discarded_step_stops_the_master_with_the_fmus_message():
    p, w = cosim.pump(**UNSTABLE), cosim.windkessel()
    try:
        with pytest.raises(cosim.Discarded) as stopped:
            cosim.explicit(p, w, 0.01, 1.0)
        e = stopped.value
        assert e.status == DISCARD and "pump: fmi2DoStep" in str(e), e
        assert "went unstable" in e.fmu_message and "max_retries" in e.fmu_message, e.fmu_message
        # the step did not happen: the pump stands at its start, and the master
        # stepped the Windkessel no further
        assert 0 < e.t < 1.0
        assert p.t == w.t == e.t == p.fmu.getRealStatus(fmi2LastSuccessfulTime)
        # the instance is in stepFailed: the master could not have set the next head
        with pytest.raises(cosim.Discarded) as refused:
            p.set(pressure_head=1.0)
        assert refused.value.status == ERROR and "stepFailed" in refused.value.fmu_message
    finally:
        p.free()
        w.free()


def test_the_example_master_stops_with_the_fmus_message():
    r = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "examples" / "coupled_fmpy.py"), "--t-end", "1", *[f"--pump={k}={v}" for k, v in UNSTABLE.items()]],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 1, (r.returncode, r.stdout, r.stderr)
    assert "the coupled run stopped at t = 0.0900 s: pump: fmi2DoStep" in r.stderr and "went unstable" in r.stderr, r.stderr
    assert "Traceback" not in r.stderr and "cycle means" not in r.stdout
