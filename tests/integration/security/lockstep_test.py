#!/usr/bin/env python3
"""Security changes nothing a run computes: the demo (deploy/scenarios/demo.yaml,
lockstep, vision in the loop) run plain and run with --secure gives the same
ground_truth.csv byte for byte; the secure run's run.json and summary line say
secure and its audit is clean."""
import filecmp
import os
import sys
import tempfile

from security_helpers import SRC, Checks, finish, keys, load_json, ready_with_vision, startup_failed, up  # noqa: E402

check = Checks()
DEMO = os.path.join(SRC, "deploy", "scenarios", "demo.yaml")


def explain_difference(a, b, run_dirs):
    """What a failure needs to be traced: the first differing row and, per run,
    the world's deaths and stalls (a lockstep run differs only through a
    wall-clock decision: a robot declared dead, docs/architecture.md §3)."""
    try:
        with open(a) as fa, open(b) as fb:
            for n, (x, y) in enumerate(zip(fa, fb), 1):
                if x != y:
                    print(f"first difference at row {n}:\n  plain  {x.strip()}\n  secure {y.strip()}")
                    break
    except OSError as e:
        print(f"cannot compare: {e}")
    for label, d in run_dirs.items():
        events = load_json(os.path.join(d, "events.json")).get("events", [])
        print(f"{label}: events.json {events[:6]}")
        try:
            with open(os.path.join(d, "logs", "world.log")) as f:
                for line in f:
                    if any(w in line for w in ("dead", "answered t=", "revived", "restarting", "matched after")):
                        print(f"{label}: {line.rstrip()}")
        except OSError:
            pass


def main():
    rc = ready_with_vision()
    if rc is not None:
        return rc
    with tempfile.TemporaryDirectory() as tmp:
        k = keys(DEMO, os.path.join(tmp, "keys"))
        runs = {}
        for label, secure in (("plain", None), ("secure", k)):
            for attempt in (1, 2):
                out = os.path.join(tmp, f"{label}{attempt}")
                p = up(DEMO, out, secure)
                log = finish(p)
                if p.returncode == 0 or attempt == 2 or not (secure and startup_failed(out)):
                    break
                print("NOTE: the world's start-up check failed (Fast DDS 2.9 key-exchange race); starting once more")
            check(p.returncode == 0, f"{label}: done (exit {p.returncode}, attempt {attempt})")
            runs[label] = (out, log)
        a, b = (os.path.join(runs[x][0], "ground_truth.csv") for x in ("plain", "secure"))
        same = os.path.isfile(a) and os.path.isfile(b) and filecmp.cmp(a, b, shallow=False)
        rows = sum(1 for _ in open(a)) if os.path.isfile(a) else 0
        check(same and rows > 1000, f"ground_truth.csv identical, plain and secure ({rows} rows)")
        if not same:
            explain_difference(a, b, {x: runs[x][0] for x in runs})
        run = load_json(os.path.join(runs["secure"][0], "run.json"))
        check(run.get("secure", {}).get("protection") == "sign", f"run.json says secure: {run.get('secure')}")
        check("secure (sign)" in runs["secure"][1] and "audit clean" in runs["secure"][1],
              "the summary line says secure (sign), audit clean")
        check("secure" not in load_json(os.path.join(runs["plain"][0], "run.json")), "the plain run.json does not")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
