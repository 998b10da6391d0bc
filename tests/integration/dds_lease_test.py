#!/usr/bin/env python3
"""A participant killed with kill -9 is dropped by its peers within the
project's lease (10 s, dds::ParticipantOptions), not Fast DDS's default 20 s.

The audit watches; a probe participant is SIGKILLed; the audit's report must
mark it not alive within 14 s of the kill (lease 10 s + announcement slack).
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import domain_spread  # noqa: E402

BIN = os.environ.get("VISFORM_BINARY_DIR", "build")
AUDIT = os.path.join(BIN, "bin", "visform-audit")
PROBE = os.path.join(BIN, "tests", "visform-dds-probe")
LIMIT_S = 14.0


def probe_state(out, name):
    try:
        with open(out) as f:
            rep = json.load(f)
    except (OSError, ValueError):
        return None
    for p in rep["participants"]:
        if p["name"] == name:
            return p["alive"]
    return None


def main():
    print(f"DDS domain {domain_spread.apply()}")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "audit.json")
        audit = subprocess.Popen([AUDIT, "--out", out, "--duration", "30"], stdout=subprocess.DEVNULL)
        probe = subprocess.Popen([PROBE, "--name", "robot1/victim", "--partition", "robot1",
                                  "--write", "rt/robot1/observations", "--duration", "60"], stdout=subprocess.DEVNULL)
        try:
            deadline = time.monotonic() + 15
            while time.monotonic() < deadline and probe_state(out, "robot1/victim") is not True:
                time.sleep(0.05)
            if probe_state(out, "robot1/victim") is not True:
                print("FAIL the audit never saw the probe")
                return 1
            probe.send_signal(signal.SIGKILL)
            probe.wait()
            t_kill = time.monotonic()
            while time.monotonic() - t_kill < 25 and probe_state(out, "robot1/victim") is not False:
                time.sleep(0.05)
            dt = time.monotonic() - t_kill
            dropped = probe_state(out, "robot1/victim") is False
            print(f"killed participant dropped after {dt:.2f} s (limit {LIMIT_S} s)")
            ok = dropped and dt < LIMIT_S
            print("PASSED" if ok else "FAILED")
            return 0 if ok else 1
        finally:
            for p in (probe, audit):
                if p.poll() is None:
                    p.kill()
                p.wait()
            subprocess.run(["fastdds", "shm", "clean"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                           timeout=30)


if __name__ == "__main__":
    sys.exit(main())
