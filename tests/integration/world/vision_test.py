#!/usr/bin/env python3
"""Vision in the loop: visform-world renders every follower's camera, each
follower's visform-vision reads its leader's markers, its visform-controller
closes the formation on those measurements alone. Lockstep, 3 robots, 3 s.

Checks: every process exits 0; the run folder is labelled vision; every
follower's vision answered every frame (one Observations per frame) and saw
its leader; the followers converge close to the spec (vision noise allowed);
a second run, under the normal policy instead of SCHED_BATCH, gives the
identical ground_truth.csv.
"""
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from world_run import (HERE, VISION_BINARIES, VISION_SERVICES, Checks, Run,  # noqa: E402
                       last_errors, load_json, read, skip_unless_built)

SCENARIO = os.path.join(HERE, "three.yaml")


def main():
    rc = skip_unless_built(*VISION_BINARIES)
    if rc is not None:
        return rc
    check = Checks()
    with tempfile.TemporaryDirectory() as tmp:
        outs = []
        for label, sched in (("a", "batch"), ("b", "normal")):
            out = os.path.join(tmp, label)
            t0 = time.monotonic()
            rc, codes = Run(SCENARIO, out, VISION_SERVICES, ["--measure", "vision"], timeout=400,
                            env={"VISFORM_SCHED": sched}).finish()
            print(f"run {label}: {time.monotonic() - t0:.1f} s wall")
            with open(os.path.join(out, "world.out")) as f:
                print(f.read()[-1500:])
            check(rc == 0, f"{label}: world exits 0 (got {rc})")
            check(all(c == 0 for c in codes.values()), f"{label}: services exit 0 on SIGTERM ({codes})")
            outs.append(out)
            if rc != 0:
                break
        a = outs[0]
        for f in ("run.json", "events.json", "errors.csv", "ground_truth.csv"):
            check(os.path.exists(os.path.join(a, f)), f"run folder has {f}")
        if check.failures:  # the checks below read files a failed run may not have written
            return check.result()
        check(load_json(os.path.join(a, "run.json"))["measure"] == "vision", "run.json: measure vision")
        for k in (2, 3):
            with open(os.path.join(a, f"robot{k}-vision.log")) as f:
                log = f.read()
            print(f"robot{k} vision: {log.strip().splitlines()[-1] if log.strip() else ''}")
            check(" 100 frames" in log, f"robot{k} vision answered all 100 frames")
        events = load_json(os.path.join(a, "events.json"))["events"]
        check(not [e for e in events if e["kind"] == "dead"], f"nobody declared dead ({events})")
        e = last_errors(a)
        print("final errors", e)
        check(sorted(e) == ["e1_2", "e1_3", "e2_2", "e2_3"], f"errors.csv has both followers' errors ({sorted(e)})")
        check(all(abs(v) < 0.1 for v in e.values()), "followers converged on vision: final |e| < 0.1")
        check(read(os.path.join(a, "ground_truth.csv")) == read(os.path.join(outs[1], "ground_truth.csv")),
              "two vision runs (batch, normal): identical ground_truth.csv")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
