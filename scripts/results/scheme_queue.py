"""The new scheme's background runs, in priority order, shared by workers:
the grid ladder's points (scheme_ladder.py), Table 3 on the `paper` scene to
10 s, the spin-up runs of `paper_loop` at mu = 0.16, 0.04 and 0.01 (the last
also the creep run), and `fast_loop`'s creep run to 60 s, all with
time_scheme = midpoint and advection = skew_symmetric.

    python3 scripts/results/scheme_queue.py --worker 0   # and --worker 1 beside it
    python3 scripts/results/scheme_queue.py --list       # the jobs and which are done

Each worker takes the next job no worker has claimed (a claim is a file made
atomically in build/queue/); a ladder point is done when its point file
exists, a long run resumes by itself (long_run.py), so after a stop the same
commands go on where the jobs stopped (claims of a dead worker: delete
build/queue/). Every job uses the binary copy build/runs/tubepump.
"""
from __future__ import annotations

import argparse
import os
import pathlib
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).parent))
import graft_ladder  # noqa: E402
import passive_loop  # noqa: E402
import scheme_ladder  # noqa: E402
from loop_window import run_point  # noqa: E402
import json  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = ROOT / "build" / "runs" / "tubepump"
CLAIMS = ROOT / "build" / "queue"
NEW = ["--set", "time_scheme=midpoint", "--set", "advection=skew_symmetric"]
TABLE3_F = (4.0, 2.45, 1.2, 3.25, 6.4, 7.1)


def long_job(name, scene, sets, t_end, chunk=5.0, every=100):
    cmd = [sys.executable, str(ROOT / "scripts" / "results" / "long_run.py"), "--name", name, "--scene", scene,
           *NEW, *[a for s in sets for a in ("--set", s)], "--chunk", repr(chunk), "--t-end", repr(t_end),
           "--every", str(every), "--threads", "1", "--bin", str(BIN)]
    return dict(kind="long", name=name, cmd=cmd, t_end=t_end)


def graft_job(refine, dp, beats=6.0):
    """One point of graft_loop's ladder (graft_ladder.py) in the new scheme."""
    key = graft_ladder.key_of("midpoint", refine, dp, beats)
    cmd = [sys.executable, str(ROOT / "scripts" / "results" / "graft_ladder.py"), "--refine", repr(refine),
           "--heads", repr(dp), "--beats", repr(beats), "--label", "midpoint", "--cli", str(BIN),
           *[a for s in NEW[1::2] for a in ("--set", s)]]
    return dict(kind="graft", name="graft_" + key, key=key, cmd=cmd)


def heads_job(heads, t_end):
    """graft_loop's head range (scripts/graft_heads.py) at the scene's own scheme."""
    cmd = [sys.executable, str(ROOT / "scripts" / "graft_heads.py"), "--heads=" + ",".join(f"{h:g}" for h in heads),
           "--t-end", f"{t_end:g}", "--cli", str(BIN)]
    files = [ROOT / "docs" / "similarity" / "heads" / f"graft_loop_dp{h:g}_t{t_end:g}.json" for h in heads]
    return dict(kind="cmd", name=f"graft_heads_t{t_end:g}", cmd=cmd, files=files)


def jobs():
    ladder = {p["key"]: p for p in scheme_ladder.cases()}

    def rungs(scheme, mu, refines, halve):
        half = "half" if halve else "1"
        return [dict(kind="ladder", name=k, point=ladder[k]) for r in refines for dp in scheme_ladder.HEADS
                for k in [f"{scheme}_mu{mu:g}_r{r:g}_dt{half}_dp{dp:g}"] if not scheme_ladder.borrowed(k)]

    t3 = [long_job(f"table3_f{f:g}_midpoint", "paper", [f"f={f:g}"], 10.0) for f in TABLE3_F]
    convergence = dict(kind="cmd", name="midpoint_convergence",
                       files=[ROOT / "docs" / "results" / "midpoint_convergence" / "convergence.md"],
                       cmd=[sys.executable, str(ROOT / "scripts" / "results" / "midpoint_convergence.py"), "--bin", str(BIN)])
    out = t3[:3]
    out += rungs("midpoint", 0.16, (0.75, 1.0), True)
    out += [dict(kind="passive", name=c["key"], point=c) for c in passive_loop.cases()]
    out += rungs("paper", 0.16, (0.75, 1.0, 1.25), False)
    out += [graft_job(r, dp) for r in (0.75, 1.0) for dp in (0.0, 10.0)]
    out += [heads_job((0, 20), 3.0), heads_job((-500, 0, 5, 20, 100, 500, 2000, 5000, 10000, 20000), 1.0)]
    out += rungs("midpoint", 0.16, (1.5,), False)  # the fourth grid: is there an asymptotic range?
    out += t3[3:]
    out += [long_job("paper_loop_f4_dp0_midpoint_mu0.16", "paper_loop", ["mu=0.16", "dp=0"], 30.0)]
    out += [long_job("fast_loop_f4_dp0_midpoint", "fast_loop", ["dp=0"], 60.0, chunk=10.0)]
    out += [convergence]
    out += [long_job("graft_loop_dp0_midpoint", "graft_loop", ["dp=0"], 24.0, chunk=4.0)]
    out += [graft_job(1.25, dp) for dp in (0.0, 10.0)]
    out += [long_job("paper_loop_f4_dp0_midpoint", "paper_loop", ["dp=0"], 60.0)]
    out += [graft_job(1.5, dp) for dp in (0.0, 10.0)]
    out += rungs("midpoint", 0.16, (1.25,), True)
    out += rungs("midpoint", 0.01, (1.5,), False)
    out += [long_job("paper_loop_f4_dp0_midpoint_mu0.04", "paper_loop", ["mu=0.04", "dp=0"], 30.0)]
    out += rungs("midpoint", 0.01, (0.75, 1.0, 1.25), True)
    # the dt/2 twins left: the paper scheme's cheap ones, then the new
    # scheme's at water's mu on the finest grid, before the paper scheme's dear ones
    out += rungs("paper", 0.16, (0.75, 1.0, 1.25), True) + rungs("paper", 0.16, (1.5,), False)
    out += rungs("paper", 0.01, (0.75, 1.0), True) + rungs("midpoint", 0.01, (1.5,), True)
    seen = {j["name"] for j in out}
    out += [dict(kind="ladder", name=k, point=p) for k, p in ladder.items() if k not in seen and not scheme_ladder.borrowed(k)]
    return out


def done(job):
    if job["kind"] == "ladder":
        return (scheme_ladder.POINTS / f"{job['name']}.json").exists()
    if job["kind"] == "passive":
        return (passive_loop.POINTS / f"{job['name']}.json").exists()
    if job["kind"] == "graft":
        return (graft_ladder.OUT / f"{job['key']}.json").exists()
    if job["kind"] == "cmd":
        return all(f.exists() for f in job["files"])
    # a long run whose thin copy in docs/ already reaches t_end is done even
    # where records/ (its full record and last state) is absent, as on a
    # fresh clone: re-running it from rest would only repeat it
    status = ROOT / "docs" / "results" / "long" / job["name"] / "status.json"
    if status.exists():
        chunks = json.loads(status.read_text()).get("chunks", [])
        return bool(chunks) and chunks[-1]["t_end"] >= job["t_end"] - 1e-9
    return False


def claim(job):
    CLAIMS.mkdir(parents=True, exist_ok=True)
    try:
        fd = os.open(CLAIMS / job["name"], os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        return False
    os.write(fd, str(os.getpid()).encode())
    os.close(fd)
    return True


def run(job):
    if job["kind"] in ("ladder", "passive"):
        folder = scheme_ladder.POINTS if job["kind"] == "ladder" else passive_loop.POINTS
        rec = run_point(str(BIN), job["point"])
        folder.mkdir(parents=True, exist_ok=True)
        (folder / f"{job['name']}.json").write_text(json.dumps(rec, indent=1) + "\n")
        print(job["name"], rec.get("Q_window", rec.get("error")), f"{rec['wall_s']:.0f} s", flush=True)
    else:
        print(job["kind"], job["name"], flush=True)
        subprocess.run(job["cmd"], check=False)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--worker", type=int, default=0)
    ap.add_argument("--list", action="store_true")
    a = ap.parse_args()
    if a.list:
        for j in jobs():
            print(("done " if done(j) else "     ") + ("claimed " if (CLAIMS / j["name"]).exists() else "        ") + j["name"])
        return
    for j in jobs():
        if not done(j) and claim(j):
            run(j)
            # the next job from the queue as it now stands on disk (this file may
            # have been edited while the job ran)
            os.execv(sys.executable, [sys.executable, *sys.argv])


if __name__ == "__main__":
    sys.exit(main())
