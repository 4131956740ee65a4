"""Warm starts (parameter initial_state, docs/fmu.md "Warm starts"): a run begun
from a saved state steps on as the CLI does from that state; a state of another
scene, or a damaged file, is refused with the reason and the instance lives on;
inputs set by the user apply from the start."""
import gzip
import json
import math
import pathlib
import subprocess

import pytest

from conftest import ERROR, OK, ROOT, finite

CLI = ROOT / "target" / "release" / "tubepump"
FAST_LOOP = "states/fast_loop_t20.json.gz"
DT = 0.0005  # fast_loop's dt


def refused_at_initialization(s, says):
    s.fmu.setupExperiment(startTime=0.0)
    s.set(scene="fast_loop", threads=1, initial_state=says[0])
    s.fmu.enterInitializationMode()
    assert s.status_of(s.fmu.exitInitializationMode) == ERROR
    message = s.last_message()
    for word in says[1:]:
        assert word in message, (word, message)
    # the instance lives: from rest once the file is taken away
    s.set(initial_state="")
    s.fmu.exitInitializationMode()
    s.step(0.004)
    assert all(finite(x) for x in s.outputs().values())
    return message


def test_the_shipped_states_are_in_the_fmu(unzipdir):
    names = sorted(p.name for p in (pathlib.Path(unzipdir) / "resources" / "states").iterdir())
    assert names == ["fast_loop_t20.json.gz", "paper_f4_t10.json.gz", "paper_loop_t20.json.gz"]


def test_a_warm_start_steps_on_as_the_cli_does_from_the_same_state(slave, unzipdir, tmp_path):
    # the README's test command builds the CLI (cargo test --release --workspace) before these tests
    assert CLI.exists(), f"{CLI} is needed to compare with: cargo build --release"
    state = json.load(gzip.open(pathlib.Path(unzipdir) / "resources" / FAST_LOOP))
    plain = tmp_path / "state.json"
    plain.write_text(json.dumps(state))
    out = tmp_path / "after.json"
    n = 20
    subprocess.run([str(CLI), "run", "--scene", "fast_loop", "--set", "threads=1", "--restore-state", str(plain),
                    "--steps", str(n), "--save-state", str(out), "-q"], check=True)
    after = json.load(open(out))
    s = slave()
    s.initialize(start_time=5.0, scene="fast_loop", threads=1, initial_state=FAST_LOOP)
    # at the start time: the state's flow, no running mean yet
    assert s.get("loop_flow") == state["diagnostics"]["looped"]["flow"]
    assert s.get("mean_loop_flow") == 0.0
    assert s.get("phase") == state["phase"]
    for _ in range(n):
        s.step(DT)
    d = after["diagnostics"]
    assert s.get("loop_flow") == d["looped"]["flow"]
    assert [s.get(f"flux_{i}") for i in range(1, 6)] == d["flux"]
    assert s.get("wall_displacement") == d["wall_displacement"]
    assert s.get("volume_change") == d["volume_change"]
    assert s.get("phase") == after["phase"]
    assert s.fmu.getRealStatus(2) == pytest.approx(5.0 + n * DT)


def test_a_state_of_another_scene_is_refused_naming_what_differs(slave):
    # a CLI state holds no scene: its size, grid and parts tell
    refused_at_initialization(slave(), ["states/paper_loop_t20.json.gz", "grid 16 x 16 x 128", "a state of a larger scene"])


@pytest.mark.parametrize("how", ["truncated", "damaged", "oversized", "not a state"])
def test_a_bad_gzip_is_refused_with_the_reason_and_the_instance_lives(slave, unzipdir, tmp_path, how):
    good = (pathlib.Path(unzipdir) / "resources" / FAST_LOOP).read_bytes()
    if how == "truncated":
        data, says = good[: len(good) // 3], "not a whole gzip file"
    elif how == "damaged":
        data = bytearray(good)
        for i in range(2000, 2100):
            data[i] ^= 0x5A
        data, says = bytes(data), "not a whole gzip file"
    elif how == "oversized":
        data, says = gzip.compress(b" " * (200 << 20)), "unpacks to more than a state of this scene's"
    else:
        data, says = gzip.compress(b"hello"), "neither a serialized FMU state"
    path = tmp_path / "state.json.gz"
    path.write_bytes(data)
    refused_at_initialization(slave(), [str(path), says, "`initial_state`"])


def test_an_initial_state_that_is_no_file_is_refused_when_set(slave):
    s = slave()
    assert s.status_of(lambda: s.set(initial_state="states/none.json.gz")) == ERROR
    message = s.last_message()
    assert "`initial_state`" in message and FAST_LOOP in message, message


def test_inputs_set_by_the_user_apply_from_the_start(slave):
    s = slave()
    s.initialize(scene="fast_loop", threads=1, initial_state=FAST_LOOP, frequency=3.0, pressure_head=10.0)
    assert (s.get("frequency"), s.get("pressure_head")) == (3.0, 10.0)
    p0 = s.get("phase")
    s.step(DT)
    assert s.get("phase") == pytest.approx(p0 + 3.0 * DT, abs=1e-12)
    assert s.get("hydraulic_power") == pytest.approx(10.0 * s.get("loop_flow"), rel=1e-12)
