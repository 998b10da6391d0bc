#!/usr/bin/env python3
"""The safety layer with vision in the loop (issue "No collisions", must-show),
three lockstep swarm runs:

1. safety_chain.yaml, robot 1's controller killed at t > 4 s (`swarm kill`):
   the world declares it dead and it stops; robots 2 and 3 behind it stop or
   steer clear: 0 collisions, closest approach >= safety.distance.
2. The same chain, robot 2's controller paused (SIGSTOP, pid from the swarm's
   state file) at t > 4 s: it stands in robot 3's way; 0 collisions.
3. safety_crossing.yaml: two three-robot formations whose leaders' paths
   cross, every robot (leaders too, safety.leaders) filtering: 0 collisions,
   closest approach >= 0.75 m less a tolerance, and the record: summary.json's
   safety, events.json's safety_start / safety_end, each follower's log.

Skipped (exit 77; under CI=true a failure) when a program is not built.
"""
import json
import os
import signal
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import domain_spread  # noqa: E402
from swarm_helpers import Checks, load_json as load, skip_unless_built, wait_running  # noqa: E402

SRC = os.environ.get("VISFORM_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BIN = os.environ.get("VISFORM_BINARY_DIR", os.path.join(SRC, "build"))
SWARM = os.path.join(SRC, "deploy", "swarm")
SCEN = os.path.join(SRC, "tests", "integration", "scenarios")
# Approaches a little closer than the distance: the world's drive lags the
# command by its velocity loop, and vision measures to centimetres.
TOLERANCE = 0.05
check = Checks()


def run(tmp, name, scenario, fault=None):
    """A lockstep vision run of `scenario`; fault(env, state) at t > 4 s. The summary."""
    out = os.path.join(tmp, name)
    state = os.path.join(tmp, f"{name}-state.json")
    env = dict(os.environ, VISFORM_SWARM_STATE=state)
    p = subprocess.Popen([SWARM, "up", scenario, "--build", BIN, "--out", out, "--mode", "lockstep",
                          "--measure", "vision", "--no-plots", "--timeout", "300"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    resume = None
    if fault:
        check(wait_running(out, p, 4.0, timeout=120), f"{name}: the world runs past t = 4 s")
        resume = fault(env, state)
    try:
        log, _ = p.communicate(timeout=400)
    except subprocess.TimeoutExpired:
        p.kill()
        log, _ = p.communicate()
        check(False, f"{name}: the run finished within 400 s")
    finally:
        if resume:
            resume()
    print(log[-2500:])
    status = load(os.path.join(out, "status.json"))
    check(status.get("state") == "done", f"{name}: the world ran to the end ({status.get('state')}, t={status.get('t')})")
    summary = load(os.path.join(out, "summary.json"))
    return out, summary


def kill_leader(env, _state):
    k = subprocess.run([SWARM, "kill", "robot1/controller"], capture_output=True, text=True, env=env, timeout=30)
    check(k.returncode == 0, f"swarm kill robot1/controller ({k.stdout.strip()}{k.stderr.strip()})")
    return None


def pause_robot2(_env, state):
    procs = load(state).get("processes") or []
    pid = next((x.get("pid") for x in procs if x.get("name") == "robot2/controller"), None)
    if pid is None:  # the state file names the run folder; processes.json the pids
        run_dir = load(state).get("run_dir")
        procs = load(os.path.join(run_dir, "processes.json")).get("processes", [])
        pid = next((x.get("pid") for x in procs if x.get("name") == "robot2/controller"), None)
    check(pid is not None, f"robot2/controller's pid from the swarm state ({pid})")
    if pid is None:
        return None
    os.kill(pid, signal.SIGSTOP)

    def resume():
        try:
            os.kill(pid, signal.SIGCONT)
        except ProcessLookupError:
            pass
    return resume


def clear(name, summary, distance):
    check(summary.get("collisions") == 0, f"{name}: 0 collisions (got {summary.get('collisions')})")
    d = summary.get("min_pair_distance_m")
    check(isinstance(d, (int, float)) and d >= distance - TOLERANCE,
          f"{name}: closest approach {d} m >= {distance} - {TOLERANCE} m")


def main():
    rc = skip_unless_built(os.path.join(BIN, "bin"), "visform-world", "visform-vision", "visform-controller",
                           "visform-audit", "visform-scenario-info")
    if rc is not None:
        return rc
    domain_spread.apply()
    chain = os.path.join(SCEN, "safety_chain.yaml")
    with tempfile.TemporaryDirectory(prefix="visform-safety-") as tmp:
        out, s = run(tmp, "kill-leader", chain, kill_leader)
        clear("killed leader", s, 0.55)
        dead = [e for e in load(os.path.join(out, "events.json"))["events"] if e["kind"] == "dead"]
        check(any(e["robots"] == [1] for e in dead), "killed leader: robot1 declared dead")

        out, s = run(tmp, "pause", chain, pause_robot2)
        clear("paused robot", s, 0.55)
        dead = [e for e in load(os.path.join(out, "events.json"))["events"] if e["kind"] == "dead"]
        check(any(e["robots"] == [2] for e in dead), "paused robot: robot2 declared dead (stopped in 3's way)")

        out, s = run(tmp, "crossing", os.path.join(SCEN, "safety_crossing.yaml"))
        clear("crossing formations", s, 0.75)
        safety = s.get("safety") or {}
        ids = sorted(r["id"] for r in safety.get("robots", []))
        check(ids == [1, 2, 3, 4, 5, 6], f"summary.json safety lists every filtering robot ({ids})")
        check(safety.get("interventions", 0) > 0, f"crossing: the filters intervened ({safety.get('interventions')})")
        events = load(os.path.join(out, "events.json"))["events"]
        starts = [e for e in events if e["kind"] == "safety_start"]
        ends = [e for e in events if e["kind"] == "safety_end"]
        check(len(starts) == safety.get("interventions"), f"events.json: one safety_start per intervention ({len(starts)})")
        check(len(ends) >= len(starts) - len(ids), "events.json: safety_end for each but those open at the end")
        check(all(e["t"] <= f["t"] for e, f in zip(events, events[1:])), "events.json in sim-time order")
        logs = [f for f in os.listdir(os.path.join(out, "logs")) if f.endswith("-safety.csv")]
        check(len(logs) == 6, f"a safety log per robot with a camera ({sorted(logs)})")
        procs = {x["name"] for x in load(os.path.join(out, "processes.json"))["processes"]}
        check({"robot1/vision", "robot4/vision"} <= procs, "safety.leaders: the leaders run a vision service")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
