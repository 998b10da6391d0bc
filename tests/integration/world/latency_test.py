#!/usr/bin/env python3
"""camera.latency in lockstep: each follower uses a frame (its observations,
its pan command) one camera period after it was taken, so drawing and vision
overlap the control ticks. Three robots, 6 s (robot 3 starts with its
leader out of view and finds it by sweeping the pan, ~1.5 s), vision in the
loop.

Checks: every process exits 0; every follower's vision answered every frame
and nobody was declared dead; run.json records the latency; the followers
still converge; two runs give the identical ground_truth.csv, and it differs
from the run without latency (the option takes effect).
"""
import os
import re
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from world_run import (HERE, VISION_BINARIES, VISION_SERVICES, Checks, Run,  # noqa: E402
                       last_errors, load_json, read, skip_unless_built)

SCENARIO = os.path.join(HERE, "three.yaml")


def run(check, scenario, out, label):
    rc, codes = Run(scenario, out, VISION_SERVICES, ["--measure", "vision"], timeout=400).finish()
    with open(os.path.join(out, "world.out")) as f:
        print(f"--- {label}\n" + f.read()[-1200:])
    check(rc == 0, f"{label}: world exits 0 (got {rc})")
    check(all(c == 0 for c in codes.values()), f"{label}: services exit 0 on SIGTERM ({codes})")
    return rc == 0


def main():
    rc = skip_unless_built(*VISION_BINARIES)
    if rc is not None:
        return rc
    check = Checks()
    with tempfile.TemporaryDirectory() as tmp:
        with open(SCENARIO) as f:
            text = re.sub(r"^seed: (\d+)$", r"seed: \1\ncamera: {latency: 0.03}", f.read(), flags=re.M)
            text = text.replace("duration: 3,", "duration: 6,")
        lat = os.path.join(tmp, "three-latency.yaml")
        with open(lat, "w") as f:
            f.write(text)
        with open(lat.replace("-latency", "-none"), "w") as f:  # the same 6 s without latency
            f.write(text.replace("camera: {latency: 0.03}\n", ""))
        outs = [os.path.join(tmp, x) for x in ("a", "b", "none")]
        ok = run(check, lat, outs[0], "latency a") and run(check, lat, outs[1], "latency b") \
            and run(check, lat.replace("-latency", "-none"), outs[2], "no latency")
        if not ok:
            return check.result()
        a = outs[0]
        check(abs(load_json(os.path.join(a, "run.json")).get("camera_latency", 0) - 0.03) < 1e-9,
              "run.json: camera_latency 0.03")
        for k in (2, 3):
            with open(os.path.join(a, f"robot{k}-vision.log")) as f:
                check(" 200 frames" in f.read(), f"robot{k} vision answered all 200 frames")
        events = load_json(os.path.join(a, "events.json"))["events"]
        check(not [e for e in events if e["kind"] == "dead"], f"nobody declared dead ({events})")
        e = last_errors(a)
        print("final errors", e)
        check(all(abs(v) < 0.1 for v in e.values()), "followers converged with the latency: final |e| < 0.1")
        gt = [read(os.path.join(o, "ground_truth.csv")) for o in outs]
        check(gt[0] == gt[1], "two latency runs: identical ground_truth.csv")
        check(gt[0] != gt[2], "the latency changes the run (ground truth differs from latency 0)")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
