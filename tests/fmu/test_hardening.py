"""Hardening: nothing a caller sends may end the host process, hang it, or be taken
silently. Limits on one call's work, FMU states checked on the way in, errors
always reported, values set by the user win over the scene, short messages."""
import ctypes
import json
import math
import random

import pytest

from conftest import DISCARD, ERROR, OK, custom_scene, expect, finite
from fmustate import MODES, SerializedState


# --- item 2: no call runs for hours ---

def test_a_step_of_too_many_substeps_is_refused_and_the_instance_steps_on(slave, core_ready):
    s = slave()
    s.initialize(scene="fast", threads=1)
    s.step(0.02)
    before = s.outputs()
    # 2.5e9 substeps of 0.004 s: days of work in one call
    msg = expect(s, ERROR, s.fmu.doStep, s.t, 1e7, says=["communicationStepSize", "at most 80000 substeps", "Split it", "320 s"])
    assert len(msg) < 1000
    assert s.outputs() == before
    assert s.fmu.getRealStatus(2) == pytest.approx(0.02)  # fmi2LastSuccessfulTime unchanged
    # still stepComplete: the next step is taken
    s.step(0.02)
    assert s.get("substeps") == 5
    assert all(finite(x) for x in s.outputs().values())


def test_a_dt_far_below_the_scenes_is_refused_at_initialization_with_the_rule(slave, core_ready):
    s = slave()
    s.fmu.setupExperiment(startTime=0.0)
    s.set(scene="fast", threads=1, dt=1e-9)  # 4e6 substeps per 0.004 s step
    s.fmu.enterInitializationMode()
    expect(s, ERROR, s.fmu.exitInitializationMode, says=["`dt`", "1e-9", "to 0.1 s", "1/1000 of the scene's dt 0.004 s"])
    # still in initialization mode: fix it and go on
    s.set(dt=0.0)
    s.fmu.exitInitializationMode()
    s.step(0.004)
    assert s.get("substeps") == 1


# --- item 1: no scene may abort the host by its size ---

@pytest.mark.parametrize("changes, says", [
    (dict(Nx=1024, Ny=1024, Nz=4096, Lx=256.0, Ly=256.0, Lz=1024.0), ["scene size", "GiB", "TUBEPUMP_MEMORY_LIMIT_MB"]),
    (dict(Nz=8192, Lz=2048.0), ["`Nz`", "at most 4096"]),
    (dict(M1=100000), ["scene key M1", "at most 4096"]),
    (dict(n_stations=1000000000), ["`n_stations`", "at most 1024"]),
    (dict(area_subsamples=1000000000), ["scene key area_subsamples", "at most 256"]),
    (dict(mixing=True, mixing_cells=[1000000, 1000000, 1]), ["scene key mixing_cells"]),
])
def test_a_scene_too_large_is_refused_before_anything_is_allocated(slave, core_ready, changes, says):
    # the process survives (an allocation that fails would abort it), the scene
    # is refused when it is set (its sizes are checked as it is read) and the
    # instance goes on with another scene
    text = custom_scene(slave, **changes)
    s = slave()
    s.fmu.setupExperiment(startTime=0.0)
    msg = expect(s, ERROR, s.fmu.setString, [s.vr["scene"]], [text], says=says)
    assert len(msg) < 1000
    s.set(scene="fast", threads=1)
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    s.step(0.004)
    assert all(finite(x) for x in s.outputs().values())


# --- item 3: FMU states are checked on the way in ---

def _state_bytes(s):
    st = s.fmu.getFMUstate()
    data = s.fmu.serializeFMUstate(st)
    s.fmu.freeFMUstate(st)
    return bytes(data)


@pytest.fixture
def stepped(slave, core_ready):
    s = slave()
    s.initialize(scene="fast", threads=1)
    for _ in range(3):
        s.step(0.02)
    return s


def _refused(s, data, says=()):
    """Deserializing `data` is refused, and the instance is as it was and steps on."""
    before, t = s.outputs(), s.fmu.getRealStatus(2)
    msg = expect(s, ERROR, s.fmu.deSerializeFMUstate, data, says=says)
    assert s.outputs() == before and s.fmu.getRealStatus(2) == t
    return msg


def test_serialized_states_have_a_length_and_a_checksum(stepped, md):
    s = stepped
    data = _state_bytes(s)
    st = SerializedState(data, md)  # checks the header's length and checksum
    assert st.format == 2 and st.mode == MODES["stepComplete"]
    assert st.values["scene"] == "fast" and st.values["threads"] == 1
    assert st.time == pytest.approx(0.06)
    _refused(s, data + b"\0", says=["payload", "nothing after it"])
    _refused(s, data[:-1], says=["payload"])
    _refused(s, st.bytes(length=st.length + 1), says=["payload"])
    # every single-bit flip is refused (the header's fields, the payload, the checksum)
    rng = random.Random(9)
    for bit in rng.sample(range(len(data) * 8), 300):
        damaged = bytearray(data)
        damaged[bit // 8] ^= 1 << (bit % 8)
        assert s.status_of(s.fmu.deSerializeFMUstate, bytes(damaged)) == ERROR, bit
    s.step(0.02)
    assert all(finite(x) for x in s.outputs().values())


@pytest.mark.parametrize(
    "field, value, says",
    [
        ("max_retries", 2**31 - 1, ["`max_retries`", "2147483647", "0 to 10"]),
        ("threads", 1024, ["`threads`", "1024", "0 to 64"]),
        ("frequency", math.nan, ["`frequency`", "NaN"]),
        ("amplitude", 5.0, ["`amplitude`", "5"]),
        ("duty", -1.0, ["`duty`", "-1"]),
        ("time", math.nan, ["time", "NaN"]),
        ("time", 7.0, ["last successful time 0.06 s", "model's time 7 s"]),
        ("mu", 0.03, ["`mu`", "not the one its simulation was built from"]),
        ("scheme", "typical", ["`scheme`", "not the one its simulation was built from"]),
        ("scene", "nowhere", ["`scene`", "nowhere"]),
    ],
)
def test_a_state_with_a_bad_or_inconsistent_value_is_refused(stepped, md, field, value, says):
    s = stepped
    st = SerializedState(_state_bytes(s), md)
    _refused(s, st.bytes(payload=st.with_field(field, value)), says=says + ["the state is refused"])
    s.step(0.02)
    assert all(finite(x) for x in s.outputs().values())


def test_a_state_of_a_fatal_instance_or_an_unknown_mode_is_refused(stepped, md):
    s = stepped
    st = SerializedState(_state_bytes(s), md)
    _refused(s, st.bytes(mode=MODES["fatal"]), says=["fatal"])
    _refused(s, st.bytes(mode=17), says=["17"])
    _refused(s, st.bytes(last_successful_time=math.nan), says=["last successful time", "NaN"])
    # an unchanged one still goes in, and steps on from where it was taken
    t = s.t
    s.step(0.02)
    expected = s.outputs()
    state = s.fmu.deSerializeFMUstate(st.bytes())
    s.fmu.setFMUstate(state)
    s.t = t
    s.step(0.02)
    assert s.outputs() == expected
    s.fmu.freeFMUstate(state)


# --- item 4: errors are reported whatever the debug logging says ---

def test_errors_are_reported_after_all_categories_are_switched_off(slave, core_ready):
    s = slave(logging_on=True)
    s.fmu.setDebugLogging(False, [])  # "all categories off", as fmpy does
    n = len(s.messages)
    expect(s, DISCARD, lambda: s.set(frequency=99.0), says=["`frequency`", "99", "0 to 50 Hz"])
    expect(s, ERROR, s.fmu.doStep, 0.0, 0.1, says=["illegal call sequence"])
    s.fmu.setDebugLogging(False, ["logStatusError", "logStatusDiscard", "logStatusWarning", "logStatusFatal"])
    expect(s, ERROR, lambda: s.set(mu=-1.0), says=["`mu`", "-1"])
    assert len(s.messages) == n + 3, s.messages[n:]
    # the debug categories are off: a good call says nothing
    s.initialize(scene="fast", threads=1)
    s.step(0.02)
    assert len(s.messages) == n + 3, s.messages[n + 3:]


# --- item 5: a value the user set wins over the scene, whatever it is ---

def test_inputs_set_to_their_start_value_win_over_the_scene(slave, core_ready):
    scene = custom_scene(slave)
    s = slave()
    # 4, 0.64, 0.5 and 0.01 are the start values (the paper's)
    s.initialize(scene=scene, frequency=4.0, amplitude=0.64, duty=0.5, mu=0.01)
    assert (s.get("frequency"), s.get("amplitude"), s.get("duty")) == (4.0, 0.64, 0.5)
    assert json.loads(s.get("scene_json"))["mu"] == 0.01
    s.step(0.1)
    assert s.get("phase") == pytest.approx(0.4)  # 4 Hz x 0.1 s


# --- item 7: messages ---

def test_a_huge_rejected_value_gives_a_short_message(slave):
    s = slave()
    msg = expect(s, ERROR, lambda: s.set(scene="x" * 10_000_000), says=["`scene`", "10000000 bytes"])
    assert len(msg) < 1000, len(msg)
    msg = expect(s, ERROR, lambda: s.set(scene="{" + " " * 10_000_000), says=["`scene`"])
    assert len(msg) < 1000, len(msg)


def test_numbers_in_messages_are_short(slave):
    s = slave()
    msg = expect(s, ERROR, lambda: s.set(kappa_t=-1e308), says=["`kappa_t`", "-1e308"])
    assert len(msg) < 200, msg


def test_the_resource_location_is_logged_as_a_path(slave, unzipdir):
    s = slave(logging_on=True)
    lines = [m for _, c, m in s.messages if "resources at" in m]
    assert lines and "Some(" not in lines[0] and str(unzipdir) in lines[0], lines


def test_refused_calls_are_logged_under_log_calls(slave):
    s = slave(logging_on=True)
    s.status_of(s.fmu.doStep, 0.0, 0.1)
    calls = [m for _, c, m in s.messages if c == "logCalls"]
    assert any("fmi2DoStep -> fmi2Error" in m for m in calls), calls


def test_a_name_or_guid_that_is_not_utf8_gets_that_reason(md, unzipdir):
    import conftest

    lib = ctypes.CDLL(f"{unzipdir}/binaries/linux64/TubePump.so")
    lib.fmi2Instantiate.restype = ctypes.c_void_p
    lib.fmi2Instantiate.argtypes = [ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p,
                                    ctypes.c_void_p, ctypes.c_int, ctypes.c_int]
    callbacks = conftest.fmi2CallbackFunctions()
    callbacks.logger = conftest._LOGGER
    callbacks.allocateMemory = conftest.fmi2CallbackAllocateMemoryTYPE(conftest.calloc)
    callbacks.freeMemory = conftest.fmi2CallbackFreeMemoryTYPE(conftest.free)
    conftest.addLoggerProxy(ctypes.byref(callbacks))
    guid = md.guid.encode()
    name = "\ufffd\ufffd"  # what the logger shows of b"\xff\xfe"
    conftest._MESSAGES[name] = []
    assert lib.fmi2Instantiate(b"\xff\xfe", 1, guid, None, ctypes.byref(callbacks), 0, 0) is None
    text = " ".join(m for _, _, m in conftest._MESSAGES[name])
    assert "instanceName" in text and "not valid UTF-8" in text, text
    conftest._MESSAGES["utf8-guid"] = []
    assert lib.fmi2Instantiate(b"utf8-guid", 1, b"{\xff}", None, ctypes.byref(callbacks), 0, 0) is None
    text = " ".join(m for _, _, m in conftest._MESSAGES["utf8-guid"])
    assert "fmuGUID" in text and "not valid UTF-8" in text, text
    conftest._MESSAGES[name] = None
    conftest._MESSAGES["utf8-guid"] = None


def _volume0_span(s, md):
    """Where the stepped state's volume0 lies in its payload: at t = 0 the
    diagnostics hold volume = volume0 and volume_change = 0, three doubles in a
    row (postcard writes fields in order); volume0 keeps its bytes after steps."""
    t0 = slave_state_at_start(s, md)
    for i in range(0, len(t0) - 24):
        if t0[i:i + 8] == t0[i + 8:i + 16] and t0[i + 16:i + 24] == bytes(8) and t0[i:i + 8] != bytes(8):
            v0 = t0[i + 8:i + 16]
            break
    else:
        raise AssertionError("no volume, volume0, 0 in the state at t = 0")
    return v0


def slave_state_at_start(s, md):
    st = s.fmu.getFMUstate()
    data = SerializedState(bytes(s.fmu.serializeFMUstate(st)), md).payload
    s.fmu.freeFMUstate(st)
    return data


def test_a_well_formed_state_with_a_rewritten_field_is_checked_as_the_calls_it_stands_for(slave, core_ready, md):
    s = slave()
    s.initialize(scene="fast", threads=1)
    v0 = _volume0_span(s, md)
    for _ in range(3):
        s.step(0.004)
    st = SerializedState(_state_bytes(s), md)
    # (a) a running simulation under the mode byte of an instance not yet initialized
    for mode in ("instantiated", "initializationMode"):
        _refused(s, st.bytes(mode=MODES[mode]), says=["not yet initialized", "3 steps"])
    # (b) a head on a scene without a baffle, as fmi2SetReal refuses it
    _refused(s, st.bytes(payload=st.with_field("pressure_head", 1e4)), says=["10000", "baffle"])
    # (c) a rest volume of 0: the scene's volume0 is what it is
    assert st.payload.count(v0) == 1
    _refused(s, st.bytes(payload=st.payload.replace(v0, bytes(8))), says=["volume0"])
    # the last successful time is the model's time
    _refused(s, st.bytes(last_successful_time=st.last_successful_time + 0.004), says=["last successful time"])
    # the state as it was still goes in, and the instance takes back its own next state
    state = s.fmu.deSerializeFMUstate(st.bytes())
    s.fmu.setFMUstate(state)
    s.step(0.004)
    assert all(finite(x) for x in s.outputs().values())
    nxt = s.fmu.getFMUstate()
    s.fmu.setFMUstate(nxt)
    s.fmu.freeFMUstate(state)
    s.fmu.freeFMUstate(nxt)
