#!/usr/bin/env python3
"""A pause longer than the command timeout (issue "Fault campaigns"): on
faults-demo (its leader at 0.6 m/s) with world.command_timeout 0.5 s, robot
2's vision and robot 3's controller are paused (SIGSTOP) for 1.5 s wall at
9 s. Each robot is declared dead, and once its process goes on (SIGCONT)
both of its services answer the world's probes: it is revived within 3 s
(sim) of the resume, without a restart, and is back in spec within 5 s of
that; no collision, nobody dead at the end, no process left, a complete run
folder. Before the world sent a dead camera robot's odometry probes on the
ticks of its probe frames (and took a late answer to the newest probe),
such a robot stayed dead to the end. Skipped (77; under CI=true a failure)
when not built.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fault_helpers import (complete, fault_lines, leftover_processes, ready, scenario_copy,  # noqa: E402
                           table, up, workspace)
from swarm_helpers import Checks, load_json  # noqa: E402

check = Checks()
BAND = 0.05  # summary.json's settle band
PAUSED = {2: "robot2/vision", 3: "robot3/controller"}


def main():
    rc = ready()
    if rc is not None:
        return rc
    with workspace("faults-pause") as (tmp, env):
        with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "deploy",
                               "scenarios", "faults-demo.yaml")) as f:
            text = f.read()
        head = text[:text.index("\nfaults:")]
        old_world = next(line for line in head.splitlines() if line.startswith("world:"))
        scen = scenario_copy(
            tmp, "faults-pause.yaml", "faults-demo.yaml",
            replace=[(text[len(head):], "\nfaults:\n"
                      + "".join(f"  - {{at: 9.0, target: {t}, action: pause, duration: 1.5}}\n"
                                for t in PAUSED.values())),
                     (old_world, "world: {command_timeout: 0.5}"),
                     ("duration: 20,", "duration: 50,"),
                     # Slower: robot 2, outside on the circle, needs 1.48 of its 1.6 m/s at
                     # v 1.0 and cannot close what an outage costs it.
                     ("trajectory: {type: circle, v: 1.0, w: 0.3}", "trajectory: {type: circle, v: 0.6, w: 0.3}")])
        run = os.path.join(tmp, "run")
        code, out = up(scen, run, env, timeout=240)
        print(out[-1500:])
        check(code == 0, f"swarm up exit 0 (got {code})")
        check(not complete(run), f"run folder complete: {complete(run)}")
        check(not leftover_processes(run), f"no process left: {leftover_processes(run)}")
        lines = fault_lines(run)
        print([(x["t"], x["kind"], x.get("target") or x.get("robots"), x.get("detail")) for x in lines
               if x.get("kind") in ("fault", "dead", "revived", "resumed")])
        err = table(os.path.join(run, "errors.csv"))
        for rid, target in PAUSED.items():
            dead = [x["t"] for x in lines if x.get("kind") == "dead" and rid in x["robots"]]
            resumed = [x["t"] for x in lines if x.get("kind") == "resumed" and x.get("target") == target]
            revived = [x for x in lines if x.get("kind") == "revived" and rid in x["robots"]]
            check(len(dead) == 1 and 9.0 <= dead[0] <= 9.1, f"robot {rid} declared dead once, at its pause ({dead})")
            check(len(resumed) == 1, f"{target} resumed once ({resumed})")
            check(len(revived) == 1 and "answers again" in revived[0].get("detail", ""),
                  f"robot {rid} revived once, by its services' answers ({revived})")
            if len(resumed) != 1 or len(revived) != 1:
                continue
            # The launcher sends SIGCONT before it tells the world (whose
            # "resumed" line has the tick it read that at): a tick or two before it.
            back = revived[0]["t"] - resumed[0]
            check(-0.1 <= back <= 3.0, f"robot {rid} revived {back:.2f} s (<= 3 s) after {target} went on")
            settled = None  # from then on in the band to the end
            for t, e1, e2 in zip(err["t"], err[f"e1_{rid}"], err[f"e2_{rid}"]):
                if t < revived[0]["t"]:
                    continue
                if abs(e1) < BAND and abs(e2) < BAND:
                    settled = t if settled is None else settled
                else:
                    settled = None
            took = None if settled is None else settled - revived[0]["t"]
            check(took is not None and took <= 5.0,
                  f"robot {rid} back in spec {None if took is None else round(took, 2)} s (<= 5 s) "
                  f"after its revival (t={revived[0]['t']:.2f} s)")
        status = load_json(os.path.join(run, "status.json"))
        check(status.get("state") == "done" and not status.get("dead"), f"ran to its end, nobody dead ({status})")
        summary = load_json(os.path.join(run, "summary.json"))
        check(summary.get("collisions") == 0, f"no collision ({summary.get('collisions')})")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
