#!/usr/bin/env python3
"""deploy/scenarios/faults-demo.yaml twice in lockstep (issue "Fault campaigns",
must-show): the same ground_truth.csv and the same faults.jsonl sim-time
fields; the follower whose vision was killed and started again is back in its
settle band <= 3 s (sim) after the start; the pause shorter than the command
timeout causes no death; the leader's killed controller is started again by
its restart policy; no collision, no follower above vmax, no process left,
complete run folders. Skipped (77; under CI=true a failure) when not built.
"""
import filecmp
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fault_helpers import (SRC, complete, fault_lines, fault_report, leftover_processes, ready,  # noqa: E402
                           sim_fields, up, workspace)
from swarm_helpers import Checks, load_json  # noqa: E402

SCENARIO = os.path.join(SRC, "deploy", "scenarios", "faults-demo.yaml")
VMAX = 1.6
check = Checks()


def main():
    rc = ready()
    if rc is not None:
        return rc
    with workspace("faults-demo") as (tmp, env):
        runs = [os.path.join(tmp, "a"), os.path.join(tmp, "b")]
        for run in runs:
            code, out = up(SCENARIO, run, env)
            print(out[-1500:])
            check(code == 0, f"swarm up {os.path.basename(run)} exit 0 (got {code})")
            check(not complete(run), f"run folder complete: {complete(run)}")
            check(not leftover_processes(run), f"no process left: {leftover_processes(run)}")
        a, b = runs
        check(filecmp.cmp(os.path.join(a, "ground_truth.csv"), os.path.join(b, "ground_truth.csv"), shallow=False),
              "two lockstep runs: identical ground_truth.csv")
        fa, fb = fault_lines(a), fault_lines(b)
        check(sim_fields(fa) == sim_fields(fb), "two lockstep runs: the same faults.jsonl sim-time fields")
        modes = lambda lines: sorted((x["t"], x["target"], x["mode"]) for x in lines if x.get("kind") == "mode")  # noqa: E731
        check(modes(fa) == modes(fb), "the same follower mode changes at the same sim times")

        faults = [x for x in fa if x.get("kind") == "fault"]
        check(len(faults) == 6 and all(x.get("result") in ("done", "applied") for x in faults),
              f"5 scheduled faults and the restart policy's start, all carried out ({len(faults)})")
        kill3 = [x for x in faults if x["target"] == "robot3/vision" and x["action"] == "kill"]
        start3 = [x for x in faults if x["target"] == "robot3/vision" and x["action"] == "start"]
        check(kill3 and start3 and start3[0]["pid_after"] not in (None, kill3[0]["pid_before"]),
              "robot3/vision killed at 6.0 s and started at 6.5 s as a new process")
        dead = [x for x in fa if x.get("kind") == "dead"]
        check(sorted(r for x in dead for r in x["robots"]) == [1, 3],
              f"deaths: robot 3 (vision killed) and robot 1 (controller killed), not robot 2 (paused "
              f"shorter than the timeout): {[(x['t'], x['robots']) for x in dead]}")
        revived = [x for x in fa if x.get("kind") == "revived"]
        check(sorted(r for x in revived for r in x["robots"]) == [1, 3], "both revived after their start")
        check(any(x.get("kind") == "restart_scheduled" and x["target"] == "robot1/controller" for x in fa),
              "the leader's controller restarted by its restart policy")

        code, report = fault_report(a)
        check(code == 0, "scripts/fault_report exit 0")
        start = next((r for r in report if r["target"] == "robot3/vision" and r["action"] == "start"), None)
        print("fault report:", report)
        check(start is not None and start["resettle_s"] is not None and start["resettle_s"] <= 3.0,
              f"robot 3 back in its settle band <= 3 s after its vision's start ({start and start['resettle_s']})")
        s = load_json(os.path.join(a, "summary.json"))
        check(s.get("collisions") == 0, f"no collision ({s.get('collisions')})")
        vmax = max(f["max_abs_v"] for f in s["followers"])
        check(vmax <= VMAX + 1e-9, f"no follower above vmax ({vmax:.4f} <= {VMAX})")
        check(len(s.get("faults", [])) == 6, "summary.json has the per-fault numbers")
        procs = {p["name"]: p for p in load_json(os.path.join(a, "processes.json"))["processes"]}
        check(len(procs["robot3/vision"]["previous_runs"]) == 1, "processes.json keeps the killed robot3/vision run")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
