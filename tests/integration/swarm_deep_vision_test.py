#!/usr/bin/env python3
"""The shipped 10-deep column behind a leader whose turn rate ramps up and
down (deploy/scenarios/column10-profile.yaml, law.string), through
deploy/swarm with vision in the loop, lockstep, the first 30 s: every
follower first settles and then stays inside the settle band >= 90 % of the
time; the launcher warns of nothing (every spec is feasible).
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
SCENARIO = os.path.join(SRC, "deploy", "scenarios", "column10-profile.yaml")
DURATION = 30  # the turn rate ramps to 0.07 rad/s, holds, and ramps through zero within it

check = Checks()


def main():
    print(f"DDS domain {domain_spread.apply()}")
    rc = skip_unless_built(os.path.join(BIN, "bin"), "visform-world", "visform-controller", "visform-vision",
                           "visform-audit")
    if rc is not None:
        return rc
    with tempfile.TemporaryDirectory() as tmp:
        p, out = up_shortened(SWARM, BIN, SCENARIO, DURATION, tmp, 300)
        check(p.returncode == 0, f"swarm up exits 0 (got {p.returncode})")
        check("WARNING" not in p.stderr, "no feasibility warning")
        s = load_json(os.path.join(out, "summary.json"))
        followers = {f["id"]: f for f in s["followers"]}
        check(sorted(followers) == list(range(2, 12)), f"ten followers ({sorted(followers)})")
        check(max(f["chain_depth"] for f in followers.values()) == 10, "a chain of depth 10")
        for k, f in sorted(followers.items()):
            band = f.get("in_band_fraction")
            check(band is not None and band >= 0.9, f"robot{k} (depth {f['chain_depth']}) in the band >= 90 % "
                                                    f"after its first settle ({band})")
        check(s["collisions"] == 0, f"no collisions ({s['collisions']})")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
