"""The step-mean flows (docs/coupling.md "Step-mean flows"): `step_loop_flow`
and `step_net_flow` are the volume that crossed during the last fmi2DoStep over
its length, every substep counted, and a master that hands them on conserves
volume; the sampled `loop_flow` does not."""
import math
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts" / "examples"))
import cosim  # noqa: E402


pytestmark = pytest.mark.usefixtures("coupled_fmus")


def test_step_means_are_the_integrals_difference_over_the_step_and_not_the_sample():
    # fast_loop: dt = 0.0005 s, so a step of 0.02 s takes 40 substeps; the running
    # integrals are mean_*_flow times the time (the run starts at t = 0).
    p = cosim.pump()
    H = 0.02
    try:
        assert p.get("step_loop_flow") == 0.0 and p.get("step_net_flow") == 0.0, "0 before the first step"
        integrals = (0.0, 0.0)
        worst_sample = 0.0
        for _ in range(8):
            p.step(H)
            assert p.get("substeps") == 40
            now = (p.get("mean_loop_flow") * p.t, p.get("mean_net_flow") * p.t)
            for name, a, b in (("step_loop_flow", integrals[0], now[0]), ("step_net_flow", integrals[1], now[1])):
                # rounding: that of the integrals (|I| eps) divided by H
                expected = (b - a) / H
                assert abs(p.get(name) - expected) <= 1e-12 * (1 + abs(a) + abs(b)) / H, (name, p.get(name), expected)
            worst_sample = max(worst_sample, abs(p.get("step_loop_flow") - p.get("loop_flow")))
            integrals = now
        # the loop's flow swings by cm^3/s within a 0.25 s cycle: over 40 substeps
        # its mean is not its last value
        assert worst_sample > 1e-2, worst_sample
    finally:
        p.free()


def bed_balance(exchange, H=0.01, t_end=0.3, C=0.05, R=10.0):
    """A Jacobi exchange handing the pump's `exchange` output to the Windkessel
    (C_v = 0, no source). Returns the pump's volume (its own integral of Q_loop
    over every substep) less what the bed holds: stored C p_a, drained through R
    (the exact integral of p_a/R over each step with the flow held, from the
    closed form of the Windkessel's step) and the pump's last step, not yet handed
    over (the Jacobi exchange hands a step's flow on at the next step)."""
    p, w = cosim.pump(), cosim.windkessel(C=C, R=R)
    tau = R * C
    drained = 0.0
    try:
        for _ in range(int(round(t_end / H))):
            q, dp, pa = p.get(exchange), w.get("pressure_head"), w.get("arterial_pressure")
            p.set(pressure_head=dp)
            w.set(flow=q)
            p.step(H)
            w.step(H)
            drained += q * H + (pa - q * R) * tau * -math.expm1(-H / tau) / R
        pumped = p.get("mean_loop_flow") * p.t
        held = C * w.get("arterial_pressure") + drained + H * p.get(exchange)
        return pumped - held, pumped
    finally:
        p.free()
        w.free()


def test_the_beds_volume_balance_closes_with_the_step_mean_and_not_with_the_sample():
    miss, pumped = bed_balance("step_loop_flow")
    assert abs(pumped) > 1e-2, "the loop moves"
    assert abs(miss) < 1e-12 * 300, (miss, pumped)
    miss_sampled, _ = bed_balance("loop_flow")
    assert abs(miss_sampled) > 1e-4, miss_sampled
