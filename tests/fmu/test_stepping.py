"""Step by step with FMU2Slave: substeps, FMU state rollback, serialization."""
import math

import pytest

from conftest import custom_scene, finite


def test_do_step_advances_exactly_the_step_with_substeps_no_longer_than_dt(slave, core_ready):
    s = slave()
    s.initialize(scene="fast", threads=1)
    dt = s.get("substep_max")
    assert dt == 0.004
    for h, n in [(0.004, 1), (0.008, 2), (0.012, 3), (0.006, 2), (0.0041, 2), (0.001, 1), (0.1, 25)]:
        s.step(h)
        assert s.get("substeps") == n, (h, n)
        assert s.get("retries") == 0
    # the FMU stands where the master does: a step from elsewhere is refused
    assert s.fmu.getRealStatus(2) == pytest.approx(s.t, abs=1e-12)
    assert all(finite(x) for x in s.outputs().values())


def test_start_time_is_taken_from_setup_experiment(slave, core_ready):
    s = slave()
    s.initialize(start_time=10.0, scene="fast", threads=1)
    s.step(0.02)
    assert s.fmu.getRealStatus(2) == pytest.approx(10.02)


def test_get_and_set_fmu_state_roll_back_and_reproduce_outputs_exactly(slave, core_ready):
    s = slave()
    s.initialize(scene="fast", threads=1)
    for _ in range(3):
        s.step(0.02)
    state = s.fmu.getFMUstate()
    t_saved = s.t
    first = []
    for f in [4.0, 3.0, 5.0]:
        s.set(frequency=f)
        s.step(0.02)
        first.append(s.outputs())
    # back, and the same again
    s.fmu.setFMUstate(state)
    s.t = t_saved
    assert s.fmu.getRealStatus(2) == t_saved
    again = []
    for f in [4.0, 3.0, 5.0]:
        s.set(frequency=f)
        s.step(0.02)
        again.append(s.outputs())
    assert again == first  # bit for bit
    s.fmu.freeFMUstate(state)


def test_serialized_state_round_trips_into_this_and_another_instance(slave, core_ready):
    a = slave("a")
    a.initialize(scene="fast", threads=1)
    for _ in range(4):
        a.step(0.02)
    state = a.fmu.getFMUstate()
    data = a.fmu.serializeFMUstate(state)
    # compact: the raw f64 of the fields (u, points) and a little more
    raw = (3 * 16 * 16 * 128 + 40 * 65 * 3) * 8
    assert len(data) <= 1.2 * raw
    t = a.t
    a.step(0.02)
    expected = a.outputs()

    restored = a.fmu.deSerializeFMUstate(data)
    a.fmu.setFMUstate(restored)
    a.t = t
    a.step(0.02)
    assert a.outputs() == expected

    # a fresh instance (default parameters) takes the whole state, scene included
    b = slave("b")
    state_b = b.fmu.deSerializeFMUstate(data)
    b.fmu.setFMUstate(state_b)
    b.t = t
    assert b.get("scene") == "fast"
    b.step(0.02)
    assert b.outputs() == expected
    for st in (state, restored):
        a.fmu.freeFMUstate(st)
    b.fmu.freeFMUstate(state_b)


def test_a_state_from_before_initialization_resets_the_parameters(slave, core_ready):
    s = slave()
    s.fmu.setupExperiment(startTime=0.0)
    s.set(scene="fast", threads=1, mu=0.02)
    early = s.fmu.getFMUstate()
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    s.step(0.02)
    s.fmu.setFMUstate(early)  # back to "instantiated", before any step
    s.set(mu=0.03)  # fixed parameters may change again
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    s.t = 0.0
    s.step(0.02)
    assert s.get("mu") == 0.03
    s.fmu.freeFMUstate(early)


def test_reset_returns_to_the_start_values(slave, core_ready):
    s = slave()
    s.initialize(scene="fast", threads=1, frequency=3.0)
    s.step(0.02)
    s.fmu.reset()
    s.fmu.setupExperiment(startTime=0.0)
    s.set(scene="fast", threads=1)
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    assert s.get("frequency") == 4.0
    assert s.get("net_flow") == 0.0


def test_parameters_take_effect_and_calculated_parameters_report_them(slave, core_ready):
    s = slave()
    s.initialize(scene="fast", threads=1, resolution=0.5, dt=0.006, tracers=True, scheme="typical")
    assert (s.get("Nx"), s.get("Ny"), s.get("Nz")) == (8, 8, 64)
    assert s.get("h") == 0.5
    assert s.get("substep_max") == 0.006
    assert s.get("tube_radius") == 0.8
    assert s.get("n_stations") == 5
    zs = [s.get(f"station_z_{i}") for i in range(1, 6)]
    assert zs == sorted(zs) and zs[-1] - zs[0] == pytest.approx(8.0)
    import json

    scene = json.loads(s.get("scene_json"))
    assert scene["scheme"] == "typical" and scene["mixing"] is True and scene["dt"] == 0.006
    for _ in range(3):
        s.step(0.03)
    assert s.get("mixing_entropy") > 0.0
    assert finite(s.get("mixing_entropy_rate"))


def test_inputs_left_unset_read_the_scene_forcing(slave, core_ready):
    import json

    # a scene whose forcing and viscosity differ from the start values (the paper's)
    s = slave()
    s.initialize(scene=custom_scene(slave))
    assert (s.get("frequency"), s.get("amplitude"), s.get("duty")) == (2.45, 0.5, 0.4)
    assert json.loads(s.get("scene_json"))["mu"] == 0.02
    assert s.get("dt") == 0.0 and s.get("substep_max") == 0.004
    s.step(0.1)
    assert s.get("phase") == pytest.approx(0.245)  # 2.45 Hz x 0.1 s


def test_a_state_of_another_grid_rebuilds_the_simulation(slave, core_ready):
    a = slave("fine")
    a.initialize(scene="fast", threads=1)
    for _ in range(3):
        a.step(0.02)
    data = a.fmu.serializeFMUstate(a.fmu.getFMUstate())
    t = a.t
    a.step(0.02)
    expected = a.outputs()
    b = slave("coarse")
    b.initialize(scene="fast", threads=1, resolution=0.5)
    b.step(0.02)
    b.fmu.setFMUstate(b.fmu.deSerializeFMUstate(data))
    b.t = t
    assert (b.get("Nx"), b.get("resolution")) == (16, 1.0)
    b.step(0.02)
    assert b.outputs() == expected
    # and a damaged state is refused, the instance unchanged
    from conftest import ERROR

    assert b.status_of(b.fmu.deSerializeFMUstate, data[:100]) == ERROR
    assert "serialized state" in b.last_message() or "too short" in b.last_message()
    b.step(0.02)
