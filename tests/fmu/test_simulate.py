"""fmpy's simulate_fmu drives the pump with a time-varying frequency."""
import numpy as np
import pytest
from fmpy import simulate_fmu

OUTPUTS = ["net_flow", "mean_net_flow", "cycle_net_flow", "wall_displacement", "target_displacement",
           "volume_change", "pump_power", "cfl", "flux_1", "flux_3", "flux_5"]


def run(fmu_path, frequency_table, stop_time=0.5):
    signals = np.array(frequency_table, dtype=[("time", np.float64), ("frequency", np.float64)])
    return simulate_fmu(
        fmu_path,
        stop_time=stop_time,
        output_interval=0.02,
        start_values={"scene": "fast", "threads": 1},
        input=signals,
        output=OUTPUTS,
    )


def test_a_time_varying_frequency_gives_finite_outputs_and_flow_that_responds(fmu_path, core_ready):
    # at rest until 0.1 s, then pumping at 4 Hz (fmpy interpolates the table)
    still = run(fmu_path, [(0.0, 0.0), (0.5, 0.0)])
    pumped = run(fmu_path, [(0.0, 0.0), (0.1, 0.0), (0.1, 4.0), (0.5, 4.0)])
    for r in (still, pumped):
        for name in OUTPUTS:
            assert np.all(np.isfinite(r[name])), name
    assert np.allclose(pumped["time"][-1], 0.5)
    # no forcing, no motion
    assert np.max(np.abs(still["net_flow"])) < 1e-9
    assert np.max(np.abs(still["wall_displacement"])) < 1e-9
    # the pump starts when the frequency does
    before = pumped["time"] <= 0.1 + 1e-9
    after = pumped["time"] > 0.2
    assert np.max(np.abs(pumped["net_flow"][before])) < 1e-9
    assert np.max(np.abs(pumped["net_flow"][after])) > 0.1
    assert np.max(np.abs(pumped["target_displacement"][after])) > 0.1
    assert np.max(np.abs(pumped["wall_displacement"][after])) > 1e-3


def test_frequency_changes_the_flow(fmu_path, core_ready):
    slow = run(fmu_path, [(0.0, 2.0), (0.5, 2.0)])
    fast = run(fmu_path, [(0.0, 4.0), (0.5, 4.0)])
    assert not np.allclose(slow["net_flow"], fast["net_flow"])
    assert not np.allclose(slow["wall_displacement"], fast["wall_displacement"])
