#!/usr/bin/env python3
"""The isolation audit catches exactly the misbehaving endpoint.

A deliberately bad participant robot2/vision reads rt/robot1/observations
(besides its own allowed topics); well-behaved robot1 services and a world-like
participant run next to it. visform-audit must exit 1 and report exactly that
one reader; a second run without the bad participant must exit 0 (clean).
Every process is bounded in time and killed if it overstays.
"""
import json
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import domain_spread  # noqa: E402

BIN = os.environ.get("VISFORM_BINARY_DIR", "build")
AUDIT = os.path.join(BIN, "bin", "visform-audit")
PROBE = os.path.join(BIN, "tests", "visform-dds-probe")
DEADLINE = 30  # seconds per phase, far above the ~5 s it needs


def probe(name, partition, reads=(), writes=(), duration=4.0):
    cmd = [PROBE, "--name", name, "--duration", str(duration)]
    if partition:
        cmd += ["--partition", partition]
    for t in reads:
        cmd += ["--read", t]
    for t in writes:
        cmd += ["--write", t]
    return subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)


def run_phase(tmp, label, bad):
    out = os.path.join(tmp, f"audit-{label}.json")
    audit = subprocess.Popen([AUDIT, "--out", out, "--duration", "5"], stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True)
    procs = [
        probe("robot1/vision", "robot1", reads=["rt/robot1/camera/image_raw", "rt/clock"],
              writes=["rt/robot1/observations"]),
        probe("robot1/controller", "robot1", reads=["rt/robot1/observations", "rt/clock"],
              writes=["rt/robot1/cmd_vel"]),
        probe("world", "robot1", writes=["rt/robot1/camera/image_raw"], reads=["rt/robot1/cmd_vel"]),
    ]
    if bad:
        procs.append(probe("robot2/vision", "robot2",
                           reads=["rt/robot2/camera/image_raw", "rt/robot1/observations"],
                           writes=["rt/robot2/observations"]))
    try:
        log, _ = audit.communicate(timeout=DEADLINE)
    finally:
        for p in procs + [audit]:
            if p.poll() is None:
                p.kill()
            p.wait()
    print(f"--- audit ({label}) exit {audit.returncode}\n{log}")
    with open(out) as f:
        return audit.returncode, json.load(f), [p.returncode for p in procs]


def main():
    print(f"DDS domain {domain_spread.apply()}")
    failures = []

    def check(cond, what):
        print(("ok   " if cond else "FAIL ") + what)
        if not cond:
            failures.append(what)

    with tempfile.TemporaryDirectory() as tmp:
        rc, rep, probe_rcs = run_phase(tmp, "bad", bad=True)
        names = sorted(p["name"] for p in rep["participants"])
        check(rc == 1, f"audit exits 1 on a violation (got {rc})")
        check(rep["clean"] is False, "report says not clean")
        check(len(rep["violations"]) == 1, f"exactly one violation (got {rep['violations']})")
        if rep["violations"]:
            v = rep["violations"][0]
            check(v["participant"] == "robot2/vision" and v["topic"] == "rt/robot1/observations"
                  and v["kind"] == "reader", f"it is robot2/vision's reader on rt/robot1/observations: {v}")
            check("robot1" in v["reason"], f"reason names robot1: {v['reason']}")
        for n in ["robot1/vision", "robot1/controller", "world", "robot2/vision"]:
            check(n in names, f"participant {n} seen (seen: {names})")
        check(all(r == 0 for r in probe_rcs), f"probes ended by themselves (exit codes {probe_rcs})")

        rc, rep, _ = run_phase(tmp, "clean", bad=False)
        check(rc == 0 and rep["clean"] is True and rep["violations"] == [],
              f"clean run: exit 0 and no violations (got {rc}, {rep['violations']})")
        check(len([p for p in rep["participants"] if p["name"].startswith("robot1/")]) == 2,
              "clean run saw both robot1 services")

        usage = subprocess.run([AUDIT, "--duration", "1"], capture_output=True, timeout=DEADLINE)
        check(usage.returncode == 2, f"missing --out is bad usage, exit 2 (got {usage.returncode})")

    print("PASSED" if not failures else f"FAILED: {len(failures)} checks")
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main())
