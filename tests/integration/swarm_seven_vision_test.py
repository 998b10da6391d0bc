#!/usr/bin/env python3
"""The seven-robot swarm (deploy/scenarios/seven.yaml: two two-leader
followers) through DDS with vision in the loop, lockstep, 30 simulated s.

Asserts on the run folder, computed from ground truth: every follower settles
(within 15 s), steady RMS errors (last 5 s) < 0.05 m and < 0.05 rad, no
collisions (bodies never overlap; no contact in the physics either), the
audit is clean, and scripts/vision_errors found every follower seeing its
leaders in >= 75 % of frames (the first seconds are spent finding them),
with median range error < 1 %.
Skipped (exit 77; under CI=true a failure) when a program is not built.
"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import domain_spread  # noqa: E402
from swarm_helpers import SWARM_PROGRAMS, Checks, skip_unless_built  # noqa: E402

SRC = os.environ.get("VISFORM_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BIN = os.environ.get("VISFORM_BINARY_DIR", os.path.join(SRC, "build"))
SCENARIO = os.path.join(SRC, "deploy", "scenarios", "seven.yaml")
check = Checks()


def main():
    rc = skip_unless_built(os.path.join(BIN, "bin"), *SWARM_PROGRAMS)
    if rc is not None:
        return rc
    domain_spread.apply()
    with tempfile.TemporaryDirectory(prefix="visform-seven-") as tmp:
        out = os.path.join(tmp, "run")
        env = dict(os.environ, VISFORM_SWARM_STATE=os.path.join(tmp, "state.json"))
        cmd = [os.path.join(SRC, "deploy", "swarm"), "up", SCENARIO, "--build", BIN, "--out", out,
               "--timeout", "300", "-q"]
        try:
            p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=360)
        except subprocess.TimeoutExpired:
            check(False, "swarm up finished within 360 s")
            return 1
        print(p.stdout[-3000:], p.stderr[-2000:])
        check(p.returncode == 0, f"swarm up exit code 0 (got {p.returncode})")
        summary = json.load(open(os.path.join(out, "summary.json")))
        check(len(summary["followers"]) == 6, "six followers in the summary")
        for f in summary["followers"]:
            st, rms = f["settle_time_s"], f["rms_last5s"]
            check(st is not None and st <= 15.0, f"robot{f['id']} ({f['mode']}) settles within 15 s (got {st})")
            check(rms[0] < 0.05 and rms[1] < 0.05, f"robot{f['id']} steady RMS < 0.05 (got {rms})")
        check(summary.get("collisions") == 0, f"no collisions (got {summary.get('collisions')})")
        contacts = [e for e in json.load(open(os.path.join(out, "events.json")))["events"] if e["kind"] == "collision"]
        check(not contacts, f"no physics contact events (got {contacts[:2]})")
        check(json.load(open(os.path.join(out, "audit.json")))["clean"], "audit clean")
        path = os.path.join(out, "vision_errors.json")
        check(os.path.exists(path), "vision_errors.json written")
        rows = json.load(open(path)) if os.path.exists(path) else []
        # Every follower has a row naming each of its leaders: an empty list or a
        # follower without leaders would pass the checks below without testing anything.
        want = {f["id"]: sorted(f["leaders"]) for f in summary["followers"]}
        got = {r["robot"]: sorted(int(k) for k in r["leader_in_view_pct"]) for r in rows}
        check(got == want, f"vision_errors.json has every follower and its leaders (want {want}, got {got})")
        for r in rows:
            for leader, pct in r["leader_in_view_pct"].items():
                check(pct >= 75.0, f"robot{r['robot']} sees leader {leader} in >= 75 % of frames (got {pct:.0f})")
            med = r.get("ell_err_pct_median")
            check(med is not None and med < 1.0, f"robot{r['robot']} median range error < 1 % (got {med})")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
