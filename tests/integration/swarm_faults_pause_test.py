#!/usr/bin/env python3
"""A pause longer than the command timeout (issue "Fault campaigns"): on
faults-demo (its leader at 0.6 m/s) with world.command_timeout 0.5 s, robot
3's vision (at 9 s) and then its controller (at 25 s) are paused (SIGSTOP)
for 0.9 s wall. Each time the robot is declared dead, and once the process
goes on (SIGCONT) both of its services answer the world's probes: it is
revived within 3 s (sim) of the resume, without a restart, and is back in
its band (for 1 s) before the next pause or the end; robot 2 never dies; no
collision, nobody dead at the end, no process left, a complete run folder.
Before the world sent a dead camera robot's odometry probes on the ticks of
its probe frames (and took a late answer to the newest probe), such a robot
stayed dead to the end. Skipped (77; under CI=true a failure) when not
built.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fault_helpers import (SRC, complete, fault_lines, leftover_processes, ready, scenario_copy,  # noqa: E402
                           table, up, workspace)
from swarm_helpers import Checks, load_json  # noqa: E402

check = Checks()
BAND = 0.05  # summary.json's settle band
HOLD_S = 1.0  # in the band this long counts as back (fault_report's HOLD_S)
ROBOT = 3  # inside on the circle: 1.1 m/s to spare for catching up
PAUSES = [("robot3/vision", 9.0), ("robot3/controller", 25.0)]
# Wall seconds (the launcher's timer): past the 0.5 s command timeout, and
# short, since the world without the paused robot runs at up to 17x real
# time (1.5 s were 33 s simulated under load: the leader went round the
# circle and back through where the followers stood).
PAUSE_S = 0.9


def main():
    rc = ready()
    if rc is not None:
        return rc
    with workspace("faults-pause") as (tmp, env):
        with open(os.path.join(SRC, "deploy", "scenarios", "faults-demo.yaml")) as f:
            text = f.read()
        head = text[:text.index("\nfaults:")]
        old_world = next(line for line in head.splitlines() if line.startswith("world:"))
        scen = scenario_copy(
            tmp, "faults-pause.yaml", "faults-demo.yaml",
            replace=[(text[len(head):], "\nfaults:\n"
                      + "".join(f"  - {{at: {at}, target: {t}, action: pause, duration: {PAUSE_S}}}\n"
                                for t, at in PAUSES)),
                     (old_world, "world: {command_timeout: 0.5}"),
                     ("duration: 20,", "duration: 45,"),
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
        dead = [x for x in lines if x.get("kind") == "dead"]
        check(all(x["robots"] == [ROBOT] for x in dead), f"only robot {ROBOT} died ({dead})")
        ends = [at for _, at in PAUSES[1:]] + [err["t"][-1]]
        for (target, at), end in zip(PAUSES, ends):
            died = [x["t"] for x in dead if at <= x["t"] < end]
            resumed = [x["t"] for x in lines if x.get("kind") == "resumed" and x.get("target") == target]
            revived = [x for x in lines if x.get("kind") == "revived" and at <= x["t"] < end]
            check(len(died) == 1 and died[0] <= at + 0.1, f"{target} paused: robot {ROBOT} declared dead ({died})")
            check(len(resumed) == 1, f"{target} resumed once ({resumed})")
            check(len(revived) == 1 and "answers again" in revived[0].get("detail", ""),
                  f"robot {ROBOT} revived once, by its services' answers ({revived})")
            if len(resumed) != 1 or len(revived) != 1:
                continue
            # The launcher sends SIGCONT before it tells the world (whose
            # "resumed" line has the tick it read that at): a tick or two before it.
            t_back = revived[0]["t"]
            check(-0.1 <= t_back - resumed[0] <= 3.0,
                  f"robot {ROBOT} revived {t_back - resumed[0]:.2f} s (<= 3 s) after {target} went on")
            # How long catching up takes depends on how far the leader went
            # on meanwhile (the simulated length of a wall-time pause).
            since, band = None, None
            for t, e1, e2 in zip(err["t"], err[f"e1_{ROBOT}"], err[f"e2_{ROBOT}"]):
                if t < t_back or t >= end:
                    continue
                since = (since if since is not None else t) if abs(e1) < BAND and abs(e2) < BAND else None
                if since is not None and t - since >= HOLD_S:
                    band = since
                    break
            check(band is not None,
                  f"robot {ROBOT} back in its band {None if band is None else round(band - t_back, 2)} s "
                  f"after its revival at {t_back:.2f} s (for {HOLD_S} s, before {end:.1f} s)")
        status = load_json(os.path.join(run, "status.json"))
        check(status.get("state") == "done" and not status.get("dead"), f"ran to its end, nobody dead ({status})")
        summary = load_json(os.path.join(run, "summary.json"))
        check(summary.get("collisions") == 0, f"no collision ({summary.get('collisions')})")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
