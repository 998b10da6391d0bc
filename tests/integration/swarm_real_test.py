#!/usr/bin/env python3
"""deploy/swarm with the real world, controllers (and vision when built).

A: oracle, lockstep, 3 s: everything ends cleanly, the audit is clean and saw
   the world and every controller, the world's outputs are in the run folder.
B: the fault rule: kill -9 of robot3's controller in a realtime run must not
   hang anyone: the world declares robot3 dead and finishes; the launcher
   records the kill and stops the rest cleanly.
C: vision, lockstep, 3 s (a part skipped when visform-vision is not built;
   under CI=true a failure).
Skipped (exit 77; under CI=true a failure) when the world, the controller or
the audit is not built.
"""
import os
import re
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import domain_spread  # noqa: E402
from swarm_helpers import Checks, load_json as load, nonempty, skip_unless_built, wait_running  # noqa: E402

SRC = os.environ.get("VISFORM_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BIN = os.environ.get("VISFORM_BINARY_DIR", os.path.join(SRC, "build"))
SWARM = os.path.join(SRC, "deploy", "swarm")
SCENARIO = os.path.join(SRC, "tests", "integration", "scenarios", "three_robots_short.yaml")

check = Checks()


def built(name):
    return os.access(os.path.join(BIN, "bin", name), os.X_OK)


def scenario_with(tmp, duration):
    with open(SCENARIO) as f:
        text = f.read()
    text = re.sub(r"duration: 3\b", f"duration: {duration}", text)
    path = os.path.join(tmp, f"short-{duration}.yaml")
    with open(path, "w") as f:
        f.write(text)
    return path


def up(tmp, label, scenario, extra, state, timeout=240, plots=False):
    out = os.path.join(tmp, label)
    env = dict(os.environ, VISFORM_SWARM_STATE=state)
    p = subprocess.Popen([SWARM, "up", scenario, "--build", BIN, "--out", out, "--grace", "5",
                          "--timeout", str(timeout - 30)] + ([] if plots else ["--no-plots"]) + extra,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    return out, p, env


def finish(p, timeout=240):
    try:
        log, _ = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        log, _ = p.communicate()
        check(False, f"launcher finished within {timeout} s")
    print(log)
    return p.returncode


def procs(out):
    return {x["name"]: x for x in load(os.path.join(out, "processes.json"))["processes"]}


def check_clean_run(out, rc, services, label):
    check(rc == 0, f"{label}: swarm up exits 0 (got {rc})")
    ps = procs(out)
    check(ps["world"]["exit_code"] == 0, f"{label}: world exit 0 ({ps['world']})")
    for name in services:
        check(ps[name]["exit_code"] == 0, f"{label}: {name} exited 0 ({ps[name]['exit_code']}, {ps[name]['signal']})")
    audit = load(os.path.join(out, "audit.json"))
    seen = {x["name"] for x in audit["participants"]}
    check(audit["clean"], f"{label}: audit clean ({audit['violations']})")
    check(set(services) <= seen, f"{label}: audit saw every service ({sorted(seen)})")
    for f in ("summary.json", "status.json"):
        check(os.path.exists(os.path.join(out, f)), f"{label}: world wrote {f}")


def main():
    print(f"DDS domain {domain_spread.apply()}")
    rc = skip_unless_built(os.path.join(BIN, "bin"), "visform-world", "visform-controller", "visform-audit",
                           "visform-scenario-info")
    if rc is not None:
        return rc
    with tempfile.TemporaryDirectory() as tmp:
        state = os.path.join(tmp, "state.json")
        controllers = [f"robot{k}/controller" for k in (1, 2, 3)]

        # A
        out, p, _ = up(tmp, "oracle", SCENARIO, ["--measure", "oracle", "--mode", "lockstep"], state, plots=True)
        check_clean_run(out, finish(p), controllers, "oracle lockstep")
        for png in ("trajectories.png", "errors.png", "velocities.png"):
            check(nonempty(os.path.join(out, png)), f"oracle lockstep: scripts/plot_run drew {png}")

        # B
        scen = scenario_with(tmp, 8)
        out, p, env = up(tmp, "fault", scen, ["--measure", "oracle", "--mode", "realtime"], state)
        running = wait_running(out, p, 1.0, timeout=60, poll=0.1)
        check(running, "fault: world is running")
        k = subprocess.run([SWARM, "kill", "robot3/controller"], capture_output=True, text=True, env=env, timeout=30)
        check(k.returncode == 0, f"fault: swarm kill robot3/controller ({k.stdout}{k.stderr})")
        t_kill = time.monotonic()
        rc = finish(p)
        check(time.monotonic() - t_kill < 60, "fault: nothing hung after the kill")
        check(rc == 0, f"fault: the run completes (exit {rc})")
        ps = procs(out)
        check(ps["robot3/controller"]["signal"] == "SIGKILL" and ps["robot3/controller"]["stopped_by"] == "swarm kill",
              "fault: processes.json records the kill")
        check(ps["world"]["exit_code"] == 0, "fault: world finished with 0")
        for name in ("robot1/controller", "robot2/controller"):
            check(ps[name]["exit_code"] == 0, f"fault: {name} stopped cleanly")
        s = load(os.path.join(out, "status.json"))
        check(s.get("state") == "done" and 3 in s.get("dead", []), f"fault: world finished, robot3 dead ({s})")

        # C
        if built("visform-vision"):
            out, p, _ = up(tmp, "vision", SCENARIO, ["--measure", "vision", "--mode", "lockstep"], state)
            services = controllers + [f"robot{k}/vision" for k in (2, 3)]  # robot1 leads blind
            check_clean_run(out, finish(p), services, "vision lockstep")
        else:
            check.skipped("C: visform-vision not built, no vision run")

    return check.result()


if __name__ == "__main__":
    sys.exit(main())
