#!/usr/bin/env python3
"""kill -9 of a follower's vision process in the middle of a lockstep run
with vision in the loop (issue "distributed system", must-show).

The run must complete (no hang: bounded wall time after the kill), the world
must log that robot as dead once (no dead/revived churn while its controller
still answers), the other follower must be unaffected (settles, steady RMS
< 0.05), and the launcher must report the killed process in processes.json.
Skipped (exit 77; under CI=true a failure) when a program is not built.
"""
import os
import re
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import domain_spread  # noqa: E402
from swarm_helpers import SWARM_PROGRAMS, Checks, load_json as load, skip_unless_built, wait_running  # noqa: E402

SRC = os.environ.get("VISFORM_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BIN = os.environ.get("VISFORM_BINARY_DIR", os.path.join(SRC, "build"))
SWARM = os.path.join(SRC, "deploy", "swarm")
SCENARIO = os.path.join(SRC, "tests", "integration", "scenarios", "three_robots_short.yaml")
check = Checks()


def main():
    rc = skip_unless_built(os.path.join(BIN, "bin"), *SWARM_PROGRAMS)
    if rc is not None:
        return rc
    domain_spread.apply()
    with tempfile.TemporaryDirectory(prefix="visform-killvision-") as tmp:
        with open(SCENARIO) as f:
            text = f.read()
        # 12 s, and the HGO eps that suits vision noise (README: eps 0.1 with vision).
        text = re.sub(r"duration: 3\b", "duration: 12", text).replace("eps: 0.01", "eps: 0.1")
        scen = os.path.join(tmp, "kill-vision.yaml")
        with open(scen, "w") as f:
            f.write(text)
        out = os.path.join(tmp, "run")
        env = dict(os.environ, VISFORM_SWARM_STATE=os.path.join(tmp, "state.json"))
        p = subprocess.Popen([SWARM, "up", scen, "--build", BIN, "--out", out, "--mode", "lockstep",
                              "--measure", "vision", "--no-plots", "--timeout", "240"],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
        running = wait_running(out, p, 3.0)
        check(running, "world is running past t = 3 s")
        k = subprocess.run([SWARM, "kill", "robot3/vision"], capture_output=True, text=True, env=env, timeout=30)
        check(k.returncode == 0, f"swarm kill robot3/vision ({k.stdout.strip()}{k.stderr.strip()})")
        t_kill = time.monotonic()
        try:
            log, _ = p.communicate(timeout=120)
        except subprocess.TimeoutExpired:
            p.kill()
            log, _ = p.communicate()
            check(False, "the run finished within 120 s of the kill")
        print(log[-3000:])
        check(time.monotonic() - t_kill < 60, f"no hang: the run ended {time.monotonic() - t_kill:.1f} s after the kill")
        check(p.returncode == 0, f"launcher exit code 0 (got {p.returncode})")
        status = load(os.path.join(out, "status.json"))
        check(status.get("state") == "done" and status.get("t") == 12.0, f"the world ran to the end ({status})")
        check(3 in status.get("dead", []), "robot3 is dead at the end")
        events = load(os.path.join(out, "events.json"))["events"]
        dead3 = [e for e in events if e["kind"] == "dead" and e["robots"] == [3]]
        revived3 = [e for e in events if e["kind"] == "revived" and e["robots"] == [3]]
        check(len(dead3) == 1, f"robot3 declared dead once (got {len(dead3)})")
        check(not revived3, f"robot3 not revived while its vision is dead (got {len(revived3)})")
        check(bool(dead3) and "pan command" in dead3[0].get("detail", ""), f"the reason names the silent vision ({dead3[:1]})")
        procs = {x["name"]: x for x in load(os.path.join(out, "processes.json"))["processes"]}
        check(procs["robot3/vision"].get("signal") == "SIGKILL" and procs["robot3/vision"].get("stopped_by") == "swarm kill",
              "processes.json reports robot3/vision killed (SIGKILL, by swarm kill)")
        for name in ("world", "robot1/controller", "robot2/controller", "robot2/vision", "robot3/controller"):
            check(procs[name].get("exit_code") == 0, f"{name} ended cleanly")
        summary = load(os.path.join(out, "summary.json"))
        r2 = next(f for f in summary["followers"] if f["id"] == 2)
        check(r2["settle_time_s"] is not None and max(r2["rms_last5s"]) < 0.05,
              f"robot2 unaffected: settles, steady RMS < 0.05 ({r2['settle_time_s']}, {r2['rms_last5s']})")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
