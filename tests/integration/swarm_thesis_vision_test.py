#!/usr/bin/env python3
"""A thesis scenario whose law needs rates (RSFB, d = 0, the line) through
deploy/swarm with vision in the loop, lockstep: both followers settle and hold.
Under vision RSFB takes its rates from the high-gain observer; with the old
default eps = 0.01 this run never settled (rms ~0.09 m): 30 ms camera
measurements need eps = 0.1 (libs/control law_config.hpp).
Skipped (exit 77; under CI=true a failure) when the world, controller or vision is not built.
"""
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import domain_spread  # noqa: E402
from swarm_helpers import Checks, load_json, skip_unless_built, up_shortened  # noqa: E402

SRC = os.environ.get("VISFORM_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BIN = os.environ.get("VISFORM_BINARY_DIR", os.path.join(SRC, "build"))
SWARM = os.path.join(SRC, "deploy", "swarm")
SCENARIO = os.path.join(SRC, "deploy", "scenarios", "thesis", "lf3-line-rsfb-d0.yaml")
DURATION = 8  # settles in ~1.7 s; the steady RMS is over the last 5 s

check = Checks()


def main():
    print(f"DDS domain {domain_spread.apply()}")
    rc = skip_unless_built(os.path.join(BIN, "bin"), "visform-world", "visform-controller", "visform-vision",
                           "visform-audit", "visform-scenario-info")
    if rc is not None:
        return rc
    with tempfile.TemporaryDirectory() as tmp:
        p, out = up_shortened(SWARM, BIN, SCENARIO, DURATION, tmp, 150)
        check(p.returncode == 0, f"swarm up exits 0 (got {p.returncode})")
        s = load_json(os.path.join(out, "summary.json"))
        followers = {f["id"]: f for f in s["followers"]}
        check(sorted(followers) == [2, 3], f"two followers ({sorted(followers)})")
        for k, f in sorted(followers.items()):
            settle = f.get("settle_time_s")
            check(settle is not None and settle < 4.0, f"robot{k} settles within 4 s ({settle})")
            ell, ang = f["rms_last5s"][0], f["rms_last5s"][1]
            check(ell < 0.02 and ang < 0.02, f"robot{k} steady rms < 0.02 m and rad ({ell:.4f}, {ang:.4f})")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
