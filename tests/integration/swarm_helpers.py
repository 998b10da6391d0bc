"""What the integration tests share: a check recorder, JSON loading, and the
bounded wait for a run's world to pass a simulated time."""
import json
import os
import time


class Checks:
    """check(cond, what) prints ok/FAIL and records failures; result() is the exit code."""

    def __init__(self):
        self.failures = []

    def __call__(self, cond, what):
        print(("ok   " if cond else "FAIL ") + what, flush=True)
        if not cond:
            self.failures.append(what)

    def result(self):
        print("PASSED" if not self.failures else f"FAILED: {len(self.failures)} checks: {self.failures}")
        return 0 if not self.failures else 1


def load_json(path):
    with open(path) as f:
        return json.load(f)


def wait_running(run_dir, proc, past_t, timeout=90.0, poll=0.05):
    """True once the world's status.json says running at t > past_t (bounded;
    False if `proc`, the launcher or world, ends first or the timeout passes)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and proc.poll() is None:
        try:
            s = load_json(os.path.join(run_dir, "status.json"))
            if s.get("state") == "running" and float(s.get("t", 0)) > past_t:
                return True
        except (OSError, ValueError):
            pass
        time.sleep(poll)
    return False
