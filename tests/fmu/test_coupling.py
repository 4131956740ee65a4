"""TubePump + Windkessel coupled (issue 11, items 3, 4, 6), on short fast_loop runs:
the fmpy master and libcosim (from an OspSystemStructure.xml) agree, and the
iterated coupling (FMU states, secant on the head) converges where the explicit
exchange fails."""
import pathlib
import sys

import numpy as np
import pytest
from fmpy.validation import validate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts" / "examples"))
import cosim  # noqa: E402
import coupled_libcosim  # noqa: E402


@pytest.fixture(scope="module", autouse=True)
def built(fmu_path):
    assert cosim.WK_FMU.exists(), "scripts/build_fmu.sh builds build/Windkessel.fmu with build/TubePump.fmu"
    yield
    cosim.cleanup()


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
    with pytest.raises(cosim.Diverged):
        run(cosim.explicit, 0.03)
    r = run(lambda p, w, H, T: cosim.iterated(p, w, H, T, tol=1e-3), 0.03)
    assert swing(r, T) <= 2 * swing(reference, T), (swing(r, T), swing(reference, T))
    assert np.abs(r["dp"]).max() < 2e4
    assert r["trials"].mean() < 6, r["trials"]
