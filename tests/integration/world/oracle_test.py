#!/usr/bin/env python3
"""visform-world + visform-controller as real processes, oracle measurements.

A: lockstep, 3 robots, 3 s: every process exits 0, the run folder is complete
   and labelled oracle, the followers converge (final |e| small).
B: the same run again, under SCHED_FIFO instead of SCHED_BATCH
   (core/scheduling.hpp), gives a bit-identical ground_truth.csv: lockstep
   results depend on neither the run nor the scheduling. Where fifo is
   permitted, run.json says fifo and no process tripped the real-time
   watchdog (lockstep work blocks every tick; only a spin trips it).
C: robot3's controller is kill -9'd once the world runs: the world declares it dead after
   the command timeout, records it (events.json, world.log, status.json), the
   robot brakes to a stop, and the run completes.
D: robot2's controller is stopped (SIGSTOP) for 0.4 s once the world runs: the
   world sends its odometry again while the command is missing (odometry and
   cmd_vel are best effort), the controller answers the repeated tick, nobody
   is declared dead, and the ground truth is identical to A's.
"""
import os
import signal
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from world_run import HERE, Checks, Run, last_errors, load_json, read, skip_unless_built  # noqa: E402

SCENARIO = os.path.join(HERE, "three.yaml")
CONTROLLERS = [("controller", k) for k in (1, 2, 3)]


def main():
    rc = skip_unless_built("visform-world", "visform-controller")
    if rc is not None:
        return rc
    check = Checks()
    with tempfile.TemporaryDirectory() as tmp:
        runs = []
        for label, sched in (("a", "batch"), ("b", "fifo")):
            out = os.path.join(tmp, label)
            t0 = time.monotonic()
            rc, codes = Run(SCENARIO, out, CONTROLLERS, ["--measure", "oracle"], env={"VISFORM_SCHED": sched}).finish()
            print(f"run {label}: {time.monotonic() - t0:.1f} s wall")
            check(rc == 0, f"{label}: world exits 0 (got {rc})")
            check(all(c == 0 for c in codes.values()), f"{label}: controllers exit 0 on SIGTERM ({codes})")
            for f in ("ground_truth.csv", "events.json", "world.log", "summary.json", "errors.csv", "run.json",
                      "status.json"):
                check(os.path.exists(os.path.join(out, f)), f"{label}: run folder has {f}")
            runs.append(out)
        a = runs[0]
        run = load_json(os.path.join(a, "run.json"))
        check(run["measure"] == "oracle" and "ORACLE" in run.get("note", ""), "run.json is labelled oracle")
        summary = load_json(os.path.join(a, "summary.json"))
        check(summary["measure"] == "oracle" and len(summary["followers"]) == 2, "summary.json: 2 followers, oracle")
        check(summary["collisions"] == 0, "no collisions")
        e = last_errors(a)
        print("final errors", e)
        check(all(abs(v) < 0.02 for v in e.values()), "followers converged: final |e| < 0.02")
        gt = read(os.path.join(a, "ground_truth.csv"))
        lines = gt.count(b"\n")
        check(lines == 302, f"ground truth has 301 ticks + header ({lines} lines)")
        check(gt == read(os.path.join(runs[1], "ground_truth.csv")), "two runs (batch, fifo): identical ground_truth.csv")
        b_sched = load_json(os.path.join(runs[1], "run.json")).get("scheduling", "")
        if os.geteuid() == 0:
            check(b_sched == "fifo", f"b: run.json scheduling fifo ({b_sched!r})")
        else:
            check.skipped(f"b: SCHED_FIFO needs root here, the run fell back ({b_sched!r})")
        logs = ""
        for name in sorted(os.listdir(runs[1])):
            if name.endswith((".log", ".out")):
                with open(os.path.join(runs[1], name)) as f:
                    logs += f.read()
        check("real-time watchdog" not in logs, "b: no thread tripped the real-time watchdog")
        status = load_json(os.path.join(a, "status.json"))
        check(status["state"] == "done" and status["dead"] == [], f"status.json done, nobody dead ({status})")

        # C: a controller dies.
        out = os.path.join(tmp, "c")
        r = Run(SCENARIO, out, CONTROLLERS, ["--measure", "oracle", "--command-timeout", "0.5"])
        killed = r.wait_running()
        if killed:
            r.kill("controller", 3)
        rc, codes = r.finish()
        check(killed, "c: controller 3 killed while the world ran")
        check(rc == 0, f"c: world completes after the kill (exit {rc})")
        check(codes[("controller", 1)] == 0 and codes[("controller", 2)] == 0, f"c: others exit 0 ({codes})")
        events = load_json(os.path.join(out, "events.json"))["events"]
        dead = [ev for ev in events if ev["kind"] == "dead"]
        check(len(dead) == 1 and dead[0]["robots"] == [3], f"c: events.json records robot3 dead ({events})")
        with open(os.path.join(out, "world.log")) as f:
            check("dead robot3" in f.read(), "c: world.log records robot3 dead")
        status = load_json(os.path.join(out, "status.json"))
        check(status["state"] == "done" and status["dead"] == [3], f"c: status.json dead [3] ({status})")
        with open(os.path.join(out, "ground_truth.csv")) as f:
            rows = f.read().strip().split("\n")
        head = rows[0].split(",")
        last = dict(zip(head, rows[-1].split(",")))
        check(last["alive_3"] == "0" and abs(float(last["v_3"])) < 1e-3, f"c: robot3 stopped, not alive ({last['v_3']})")
        check(last["alive_2"] == "1", "c: robot2 still alive")

        # D: a controller pauses: resent odometry, same result.
        out = os.path.join(tmp, "d")
        r = Run(SCENARIO, out, CONTROLLERS, ["--measure", "oracle"])
        paused = r.wait_running()
        if paused:
            r.kill("controller", 2, signal.SIGSTOP)
            time.sleep(0.4)
            r.kill("controller", 2, signal.SIGCONT)
        rc, codes = r.finish()
        check(paused, "d: controller 2 paused while the world ran")
        check(rc == 0 and all(c == 0 for c in codes.values()), f"d: every process exits 0 ({rc}, {codes})")
        with open(os.path.join(out, "world.log")) as f:
            log = f.read()
        resent = [line for line in log.splitlines() if "odometry sent again" in line]
        print("d:", resent)
        check(len(resent) == 1, "d: world.log reports odometry sent again")
        status = load_json(os.path.join(out, "status.json"))
        check(status["state"] == "done" and status["dead"] == [], f"d: nobody dead ({status})")
        check(read(os.path.join(out, "ground_truth.csv")) == read(os.path.join(a, "ground_truth.csv")),
              "d: ground_truth.csv identical to run a's")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
