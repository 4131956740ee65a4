"""The lumped model of the explicit exchange's stability (scripts/examples/
coupling_theory.py, docs/coupling.md "Why a limit") against the limits measured
with the FMUs (docs/coupling/stability.json, written by coupling_stability.py):
the step-mean exchange the masters use must be predicted inside each measured
bracket, and the model without the step mean's half step of delay must not be."""
import json
import math
import pathlib
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts" / "examples"))
import coupling_theory as theory  # noqa: E402

MEASURED = json.loads((ROOT / "docs" / "coupling" / "stability.json").read_text())


def brackets():
    """(C, R) -> (largest stable H, smallest unstable H) from the explicit runs."""
    out = {}
    for x in MEASURED["explicit"]:
        key = (x["C"], x["R"])
        lo, hi = out.get(key, (0.0, math.inf))
        if x["stable"]:
            lo = max(lo, x["H"])
        else:
            hi = min(hi, x["H"])
        out[key] = (lo, hi)
    return out


@pytest.mark.parametrize("bed", [(1e-4, 500.0), (1e-3, 2000.0)])
def test_the_step_mean_model_predicts_the_measured_limit(bed):
    lo, hi = brackets()[bed]
    assert 0 < lo < hi < math.inf, (lo, hi)
    L, R_p = MEASURED["L_eff"], MEASURED["R_p"]
    est = theory.max_stable_H_step_mean(L, R_p, *bed)
    assert lo < est < hi, f"step-mean estimate {est:.4g} s outside the measured bracket ({lo:g}, {hi:g})"
    # the sample's model (no delay) overestimates the limit past the bracket
    sample = theory.max_stable_H(L, R_p, *bed)
    assert sample > hi, f"sample estimate {sample:.4g} s inside the step-mean bracket ({lo:g}, {hi:g})"


def test_the_step_mean_reduces_to_the_sample_for_short_steps_and_a_soft_bed():
    L, R_p = MEASURED["L_eff"], MEASURED["R_p"]
    # R < R_p: stable at every step, as the sample's model is
    for H in np.geomspace(1e-4, 10.0, 50):
        assert theory.step_mean_radius(L, R_p, 0.05, 10.0, H) < 1.0, H
    assert theory.max_stable_H_step_mean(L, R_p, 0.05, 10.0) == math.inf
    # H -> 0: the mean is the sample (phi -> 1) and both maps tend to the identity
    for bed in [(1e-4, 500.0), (1e-3, 2000.0)]:
        h = 1e-7
        assert abs(theory.step_mean_radius(L, R_p, *bed, h) - theory.jacobi_radius(L, R_p, *bed, h)) < 1e-5
