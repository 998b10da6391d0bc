#!/usr/bin/env python3
"""seven.yaml with the formation leader's controller killed (issue "Fault
campaigns", must-show): robots 5 and 6, two-leader followers of robot 1 and
another, fall back to their other leader (Remark 5.1.5: mode lf-fallback) and
settle there; robots 2 and 3, whose only leader died, stop safely; once the
leader is started again (its restart policy) all of them re-acquire it.
--measure oracle: with vision a dead robot is still seen (it stands where it
braked), so nothing is lost from view; with exact observations a dead
robot's process is gone and so is its observation, as when a leader leaves
the view. Skipped (77; under CI=true a failure) when not built.
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fault_helpers import (complete, fault_lines, leftover_processes, ready, scenario_copy,  # noqa: E402
                           table, up, workspace)
from swarm_helpers import Checks, load_json  # noqa: E402

check = Checks()
FAULTS = """
world: {command_timeout: 1.0}
faults:
  - {at: 8.0, target: robot1/controller, action: kill}
restart:
  "robot1/controller": {policy: on-failure, delay: 8.0, max: 1}
"""


def band_since(err, fid, t0, t1):
    """Fraction of samples in [t0, t1] with both errors of fid inside 0.05."""
    n = inside = 0
    for t, e1, e2 in zip(err["t"], err[f"e1_{fid}"], err[f"e2_{fid}"]):
        if t0 <= t <= t1:
            n += 1
            inside += abs(e1) < 0.05 and abs(e2) < 0.05
    return inside / n if n else 0.0


def main():
    rc = ready()
    if rc is not None:
        return rc
    with workspace("faults-seven") as (tmp, env):
        scen = scenario_copy(tmp, "seven-fault.yaml", "seven.yaml", FAULTS)
        run = os.path.join(tmp, "run")
        code, out = up(scen, run, env, "--measure", "oracle", timeout=240)
        print(out[-1500:])
        check(code == 0, f"swarm up exit 0 (got {code})")
        check(not complete(run), f"run folder complete: {complete(run)}")
        check(not leftover_processes(run), "no process left")
        lines = fault_lines(run)
        modes = [(x["t"], x["target"], x["mode"]) for x in lines if x.get("kind") == "mode"]
        print("modes:", modes)
        for k in (5, 6):
            fb = [t for t, who, m in modes if who == f"robot{k}/controller" and m == "lf-fallback"]
            check(fb and 8.0 <= fb[0] <= 9.5, f"robot {k} falls back to its other leader at 8-9.5 s ({fb[:1]})")
        for k in (2, 3):
            stop = [t for t, who, m in modes if who == f"robot{k}/controller" and 8.0 <= t <= 16.0
                    and m not in ("lf-fallback",)]
            check(stop, f"robot {k} changes mode (stops: leader lost) while robot 1 is dead")
        err = table(os.path.join(run, "errors.csv"))
        # robot 5 holds its fallback place behind robot 2: its lf errors are not the
        # 2lf spec's, so "settled" is read from its mode and the truth: it stays put
        # relative to robot 2 at the end of the fallback (12-16 s).
        gt = table(os.path.join(run, "ground_truth.csv"))
        idx = [i for i, t in enumerate(gt["t"]) if 12.0 <= t <= 16.0]
        for k, leader in ((5, 2), (6, 3)):
            d = [((gt[f"x_{k}"][i] - gt[f"x_{leader}"][i]) ** 2 + (gt[f"y_{k}"][i] - gt[f"y_{leader}"][i]) ** 2) ** 0.5
                 for i in idx]
            check(max(d) - min(d) < 0.05, f"robot {k} settled on robot {leader} during the fallback "
                                          f"(distance {min(d):.3f}-{max(d):.3f} m)")
        for k in (2, 3, 4, 5, 6, 7):
            frac = band_since(err, k, 27.0, 30.0)
            check(frac > 0.9, f"robot {k} back in its band at the end (27-30 s: {frac:.0%})")
        s = load_json(os.path.join(run, "summary.json"))
        check(s.get("collisions") == 0, f"no collision ({s.get('collisions')})")
        check(max(f["max_abs_v"] for f in s["followers"]) <= 1.6 + 1e-9, "no follower above vmax")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
