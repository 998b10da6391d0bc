#!/usr/bin/env python3
"""The world and the launcher killed (issue "Fault campaigns", parts 2 and 4):

1. demo.yaml with a scheduled kill of robot3/vision, a `swarm kill robot2/vision`
   from the command line and a scheduled kill of the world at t = 6 s: every
   service notices within the DDS lease, holds a zero command and ends by
   itself (exit 0); the launcher ends with a clear message (exit 1); the
   command-line kill is a faults.jsonl line with the same fields as the
   scheduled one; every wall_utc has one format; every file of the run
   folder parses, ground_truth.csv and faults.jsonl end in whole lines.
2. SIGKILL of the launcher mid-run: its children stop (parent-death
   signal), the run folder is complete and parses (ground truth, logs,
   faults.jsonl whole lines), no process is left, `swarm down` cleans up.
Skipped (77; under CI=true a failure) when not built.
"""
import csv
import glob
import json
import os
import re
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fault_helpers import (BIN, SWARM, complete, fault_lines, leftover_processes, ready,  # noqa: E402
                           scenario_copy, workspace)
from swarm_helpers import Checks, load_json  # noqa: E402

check = Checks()
WALL = re.compile(r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z$")
FAULTS = """
faults:
  - {at: 2.0, target: robot3/vision, action: kill}
  - {at: 9.0, target: world, action: kill}
restart:
  "robot*/vision": {policy: on-failure, delay: 0.5, max: 2}
"""


def sim_t(run):
    try:
        with open(os.path.join(run, "status.json")) as f:
            return float(json.load(f).get("t", 0))
    except (OSError, ValueError):
        return 0.0


def wait_t(run, p, t, limit=120):
    deadline = time.monotonic() + limit
    while time.monotonic() < deadline and p.poll() is None:
        if sim_t(run) >= t:
            return True
        time.sleep(0.1)
    return False


def parse_all(run):
    """Every file of the run folder parses: JSON, JSON lines, CSV (same width every row)."""
    problems = []
    for path in sorted(glob.glob(os.path.join(run, "**", "*"), recursive=True)):
        name = os.path.relpath(path, run)
        if os.path.isdir(path):
            continue
        try:
            if path.endswith(".json"):
                with open(path) as f:
                    json.load(f)
            elif path.endswith(".jsonl"):
                with open(path) as f:
                    data = f.read()
                if data and not data.endswith("\n"):
                    problems.append(f"{name} ends mid-line")
                for line in data.splitlines():
                    json.loads(line)
            elif path.endswith(".csv"):
                with open(path, newline="") as f:
                    data = f.read()
                if data and not data.endswith("\n"):
                    problems.append(f"{name} ends mid-line")
                rows = list(csv.reader(data.splitlines()))
                if rows and any(len(r) != len(rows[0]) for r in rows):
                    problems.append(f"{name}: rows of different widths")
        except ValueError as e:
            problems.append(f"{name}: {e}")
    return problems


def world_killed(tmp, env):
    run = os.path.join(tmp, "world-kill")
    scen = scenario_copy(tmp, "demo-world.yaml", "demo.yaml", FAULTS)
    p = subprocess.Popen([SWARM, "up", scen, "--build", BIN, "--out", run, "--mode", "lockstep",
                          "--no-plots", "--timeout", "200"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         text=True, env=env)
    check(wait_t(run, p, 2.6), "the swarm runs past t=2.6 s")
    k = subprocess.run([SWARM, "kill", "robot2/vision"], capture_output=True, text=True, env=env, timeout=30)
    check(k.returncode == 0, f"swarm kill robot2/vision ({k.stdout.strip()}{k.stderr.strip()})")
    t0 = time.monotonic()
    out, _ = p.communicate(timeout=240)
    print(out[-2500:])
    lines = [x for x in out.splitlines() if x.startswith("swarm:")]
    check(p.returncode == 1, f"swarm up exit 1: the world was killed (got {p.returncode})")
    check(lines and "ENDED EARLY: world kill by a fault at t=9.00 s" in lines[-1],
          f"the last line says the world was killed by a fault at 9 s ({lines[-1] if lines else None})")
    m = [re.search(r"world gone: (\d+) of (\d+) services noticed within ([0-9.]+) s", x) for x in lines]
    m = next((x for x in m if x), None)
    check(m is not None and m.group(1) == m.group(2) and int(m.group(2)) >= 4 and float(m.group(3)) <= 15.0,
          f"every live service noticed the world's end within the lease and ended by itself "
          f"({m.group(0) if m else 'no such line'})")
    procs = {x["name"]: x for x in load_json(os.path.join(run, "processes.json"))["processes"]}
    for name in ("robot1/controller", "robot2/controller", "robot3/controller", "robot2/vision", "robot3/vision"):
        x = procs.get(name, {})
        if name == "robot2/vision" and not x.get("previous_runs"):
            continue  # its kill came too late (wall time) for the restart before the world's end
        with open(x.get("log", "/dev/null")) as f:
            log = f.read()
        if "world gone" not in log:
            print(f"{name}'s log ends:", log[-600:])
        check(x.get("exit_code") == 0 and x.get("stopped_by") is None and "world gone" in log,
              f"{name}: noticed the world gone, ended by itself, exit 0 "
              f"(exit {x.get('exit_code')}, stopped_by {x.get('stopped_by')})")
        if name.endswith("controller"):
            check("holding zero commands" in log, f"{name} holds a zero command")
    check(procs["world"].get("signal") == "SIGKILL", "the world was SIGKILLed")
    check(not complete(run), f"run folder complete: {complete(run)}")
    check(not parse_all(run), f"every file of the run folder parses: {parse_all(run)}")
    check(not leftover_processes(run), f"no process left: {leftover_processes(run)}")
    with open(os.path.join(run, "ground_truth.csv")) as f:
        last_t = float(f.read().splitlines()[-1].split(",")[0])
    check(8.0 <= last_t <= 9.0, f"ground_truth.csv reaches the last whole second before the kill ({last_t})")
    fl = fault_lines(run)
    check(fl[-1].get("kind") == "world_ended", f"faults.jsonl ends with world_ended ({fl[-1].get('kind')})")
    bad = [x.get("wall_utc") for x in fl if not WALL.match(str(x.get("wall_utc")))]
    check(not bad, f"every wall_utc is yyyy-mm-ddThh:mm:ss.mmmZ ({bad[:3]})")
    sched = next((x for x in fl if x.get("kind") == "fault" and x.get("target") == "robot3/vision"
                  and x.get("action") == "kill"), None)
    cli = next((x for x in fl if x.get("kind") == "fault" and x.get("origin") == "swarm kill"), None)
    print("scheduled:", sched, "\ncommand line:", cli)
    check(sched is not None and cli is not None and set(sched) == set(cli) and cli["target"] == "robot2/vision"
          and cli["result"] == "done" and cli["pid_before"] and cli["pid_after"] is None,
          "swarm kill from the command line: a fault line with the same fields as a scheduled kill")
    check(any(x.get("kind") == "restart_scheduled" and x.get("target") == "robot2/vision" for x in fl),
          "the command-line kill gets the restart policy like any other")
    return time.monotonic() - t0


def launcher_killed(tmp, env):
    run = os.path.join(tmp, "launcher-kill")
    scen = scenario_copy(tmp, "demo-world.yaml", "demo.yaml", FAULTS.replace("at: 9.0", "at: 19.0"))
    p = subprocess.Popen([SWARM, "up", scen, "--build", BIN,
                          "--out", run, "--mode", "lockstep", "--no-plots", "--timeout", "200"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    check(wait_t(run, p, 4.0), "the second swarm runs past t=4 s")
    state = load_json(env["VISFORM_SWARM_STATE"])
    pids = [x["pid"] for x in state.get("processes", []) if x.get("pid")]
    os.kill(p.pid, signal.SIGKILL)
    p.communicate(timeout=30)
    deadline = time.monotonic() + 30
    alive = pids
    while alive and time.monotonic() < deadline:
        alive = [x for x in alive if os.path.exists(f"/proc/{x}") and
                 open(f"/proc/{x}/stat").read().rsplit(")", 1)[1].split()[0] != "Z"]
        time.sleep(0.2)
    check(not alive, f"SIGKILL of the launcher: every child ended within 30 s (left: {alive})")
    check(not complete(run), f"run folder complete after the launcher's SIGKILL: {complete(run)}")
    # The world's end-of-run files (errors.csv, summary.json, events.json) are
    # written whole or not at all (core::writeFileAtomically): a world stopped
    # while it writes them leaves the old file or none, never a cut one.
    problems = parse_all(run)
    check(not problems, f"every file parses (ground truth, faults.jsonl, logs, processes.json, the end-of-run files): {problems}")
    logs = glob.glob(os.path.join(run, "logs", "*.log"))
    check(len(logs) >= 6, f"every process's log is there ({len(logs)})")
    with open(os.path.join(run, "ground_truth.csv")) as f:
        last_t = float(f.read().splitlines()[-1].split(",")[0])
    with open(os.path.join(run, "world.log")) as f:
        print("world.log ends:", f.read()[-400:])
    # Flushed every simulated second, and at the end when the world stops on
    # the parent-death SIGTERM.
    check(last_t >= 3.99, f"ground_truth.csv holds the run up to the kill ({last_t} s)")
    d = subprocess.run([SWARM, "down"], capture_output=True, text=True, env=env, timeout=60)
    check(d.returncode == 0 and not os.path.exists(env["VISFORM_SWARM_STATE"]),
          f"swarm down after a dead launcher: exit 0, state file gone ({d.stdout.strip()})")


def main():
    rc = ready()
    if rc is not None:
        return rc
    with workspace("faults-world") as (tmp, env):
        world_killed(tmp, env)
        launcher_killed(tmp, env)
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
