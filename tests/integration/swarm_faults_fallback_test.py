#!/usr/bin/env python3
"""deploy/scenarios/faults-fallback.yaml (issue "Fault campaigns", must-show;
Remark 5.1.5): seven.yaml, vision in the loop, robot 3's controller killed at
12 s. Robot 3 brakes and stands in view of its followers; robot 6, a
two-leader follower of robots 1 and 3, tells from its odometry and
observations that robot 3 stood while robot 1 moved on, falls back to robot 1
(faults.jsonl: mode lf-fallback, leader 1) and settles there (summary.json:
the fault's "fallbacks"); robot 5 (leaders 1 and 2) is not disturbed. No
collision, nobody above vmax, the run folder complete with errors.png and
the fallback drawn on it. The launcher's own post-processing runs (plots).
Skipped (77; under CI=true a failure) when not built.
"""
import math
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fault_helpers import (BIN, SRC, SWARM, complete, fault_lines, leftover_processes, ready,  # noqa: E402
                           table, workspace)
from swarm_helpers import Checks, load_json  # noqa: E402

check = Checks()
KILL_T = 12.0


def main():
    rc = ready()
    if rc is not None:
        return rc
    out_dir = os.environ.get("VISFORM_KEEP_RUN")  # a folder to keep the run (and its plots) in
    with workspace("faults-fallback") as (tmp, env):
        scen = os.path.join(SRC, "deploy", "scenarios", "faults-fallback.yaml")
        run = out_dir or os.path.join(tmp, "run")
        p = subprocess.run([SWARM, "up", scen, "--build", BIN, "--out", run, "--mode", "lockstep",
                            "--timeout", "240"], capture_output=True, text=True, env=env, timeout=360)
        out = p.stdout + p.stderr
        print(out[-1500:])
        check(p.returncode == 0, f"swarm up exit 0 (got {p.returncode})")
        check(not complete(run), f"run folder complete: {complete(run)}")
        check(not leftover_processes(run), "no process left")
        lines = fault_lines(run)
        kill = [x for x in lines if x.get("kind") == "fault" and x.get("target") == "robot3/controller"]
        check(kill and kill[0]["t"] == KILL_T and kill[0]["result"] == "done",
              f"robot3/controller killed at {KILL_T} s ({kill[:1]})")
        modes = [x for x in lines if x.get("kind") == "mode"]
        fb = [x for x in modes if x["target"] == "robot6/controller" and x["mode"] == "lf-fallback"
              and x["t"] >= KILL_T]
        print("robot 6's modes:", [(x["t"], x["mode"], x.get("leader")) for x in modes
                                   if x["target"] == "robot6/controller"])
        check(fb and fb[0]["t"] <= KILL_T + 2.0 and fb[0].get("leader") == 1,
              f"robot 6 falls back to robot 1 within 2 s of robot 3's death ({fb[:1]})")
        check(fb and fb[0].get("ell", 0) > 0 and "alpha" in fb[0] and "d" in fb[0],
              "the mode line names the place taken (ell, alpha, d)")
        later = [x for x in modes if x["target"] == "robot6/controller" and fb and x["t"] > fb[0]["t"]]
        check(not later, f"robot 6 stays on robot 1 while robot 3 is dead ({later[:2]})")
        r5 = [x for x in modes if x["target"] == "robot5/controller" and x["t"] >= KILL_T]
        check(not r5, f"robot 5 (leaders 1, 2) keeps its mode ({r5[:2]})")

        s = load_json(os.path.join(run, "summary.json"))
        faults = [f for f in s.get("faults", []) if f.get("target") == "robot3/controller"]
        fbs = faults[0].get("fallbacks", []) if faults else []
        print("summary.json fault:", faults[:1])
        r6 = [f for f in fbs if f.get("robot") == 6]
        check(r6 and r6[0]["leader"] == 1, f"summary.json: robot 6 fell back to robot 1 ({fbs})")
        check(r6 and r6[0]["settle_s"] is not None and r6[0]["settle_s"] <= 5.0,
              f"summary.json: robot 6 settled on robot 1 within 5 s of the kill ({r6[:1]})")
        check(r6 and max(r6[0]["rms_last5s"]) < 0.02, f"robot 6's RMS on its new place, last 5 s < 0.02 ({r6[:1]})")
        check(s.get("collisions") == 0, f"no collision ({s.get('collisions')})")
        check(max(f["max_abs_v"] for f in s["followers"]) <= 1.6 + 1e-9, "no follower above vmax")

        # The truth, independently of the controller's words: robot 3 stands,
        # robot 6 holds its distance to robot 1 and passes robot 3 clear.
        gt = table(os.path.join(run, "ground_truth.csv"))
        end = gt["t"][-1]
        idx = [i for i, t in enumerate(gt["t"]) if t >= end - 5.0]
        v3 = max(abs(gt["v_3"][i]) for i in idx)
        check(v3 < 0.01, f"robot 3 stands while dead ({v3:.4f} m/s)")
        d = [math.hypot(gt["x_6"][i] - gt["x_1"][i], gt["y_6"][i] - gt["y_1"][i]) for i in idx]
        check(max(d) - min(d) < 0.05, f"robot 6 holds its distance to robot 1 ({min(d):.3f}-{max(d):.3f} m)")
        after = [i for i, t in enumerate(gt["t"]) if t >= KILL_T]
        gap = min(math.hypot(gt["x_6"][i] - gt["x_3"][i], gt["y_6"][i] - gt["y_3"][i]) for i in after)
        check(gap > 0.7, f"robot 6 passes the standing robot 3 clear (closest {gap:.3f} m)")

        png = os.path.join(run, "errors.png")
        check(os.path.exists(png) and os.path.getsize(png) > 10000, "errors.png drawn")
        # What scripts/plot_run drew (it says so in logs/plot_run.log).
        with open(os.path.join(run, "logs", "plot_run.log")) as f:
            drawn = f.read()
        check(re.search(r"robot 6's fallback on robot 1 from t=1[23]\.", drawn),
              f"errors.png draws robot 6's fallback on robot 1 ({drawn.strip()})")
        check(f"fault kill robot3/controller marked at t={KILL_T} s" in drawn, "errors.png marks the kill")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
