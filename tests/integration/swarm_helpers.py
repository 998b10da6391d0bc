"""What the integration tests share: a check recorder, JSON loading, the
skip rule, and bounded waits (a test polls for what it waits for; it never
sleeps a fixed time and hopes)."""
import json
import os
import re
import shutil
import subprocess
import time

SKIP = 77  # ctest: skipped (SKIP_RETURN_CODE in CMakeLists.txt)
# The programs a whole swarm (deploy/swarm up) runs or asks.
SWARM_PROGRAMS = ("visform-world", "visform-vision", "visform-controller", "visform-audit", "visform-scenario-info")


def in_ci():
    """CI=true (as CI services set it): a test that cannot run here must fail, not
    skip, or a broken CI machine passes silently."""
    return os.environ.get("CI", "").strip().lower() in ("true", "1", "yes")


def skip(reason):
    """The exit code of a test that cannot run here: SKIP after saying why, or
    1 under CI=true."""
    if in_ci():
        print(f"FAIL cannot run: {reason} (CI=true: a skip is a failure)", flush=True)
        return 1
    print(f"skipped: {reason}", flush=True)
    return SKIP


def missing_programs(bin_dir, *names):
    """The names of bin_dir/<name> that are not built (empty when all are)."""
    return [n for n in names if not os.access(os.path.join(bin_dir, n), os.X_OK)]


def skip_unless_built(bin_dir, *names):
    """None when every program is built; else skip()'s exit code, naming what is missing."""
    missing = missing_programs(bin_dir, *names)
    return skip(" / ".join(missing) + f" not built in {bin_dir}") if missing else None


def wait_for(cond, timeout, poll=0.05):
    """Polls cond() until it is true (returns True) or `timeout` seconds pass (False)."""
    deadline = time.monotonic() + timeout
    while True:
        if cond():
            return True
        if time.monotonic() >= deadline:
            return False
        time.sleep(poll)


class Checks:
    """check(cond, what) prints ok/FAIL and records failures; result() is the exit code."""

    def __init__(self):
        self.failures = []

    def __call__(self, cond, what):
        print(("ok   " if cond else "FAIL ") + what, flush=True)
        if not cond:
            self.failures.append(what)

    def skipped(self, what):
        """A part of a test that cannot run here: said, and a failure under CI=true."""
        if in_ci():
            self(False, f"{what} (CI=true: a skipped part is a failure)")
        else:
            print(f"skip {what}", flush=True)

    def result(self):
        print("PASSED" if not self.failures else f"FAILED: {len(self.failures)} checks: {self.failures}")
        return 0 if not self.failures else 1


def nonempty(path):
    """A file that exists and holds something (os.path.getsize >= 0 holds for any file)."""
    return os.path.isfile(path) and os.path.getsize(path) > 0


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


def up_shortened(swarm, bin_dir, scenario, duration, tmp, timeout, *extra):
    """Runs `swarm up` (lockstep, vision in the loop, no plots) on a copy of
    `scenario` cut to `duration` simulated seconds, in tmp with its own state
    file; returns (CompletedProcess, run folder). The output is printed."""
    with open(scenario) as f:
        text, n = re.subn(r"(time: \{[^}]*duration: )[0-9.e+]+", rf"\g<1>{duration}", f.read(), count=1)
    assert n == 1, f"{scenario}: no time: {{... duration: ...}} to shorten"
    path = os.path.join(tmp, "scenario.yaml")
    with open(path, "w") as f:
        f.write(text)
    out = os.path.join(tmp, "run")
    env = dict(os.environ, VISFORM_SWARM_STATE=os.path.join(tmp, "state.json"))
    p = subprocess.run([swarm, "up", path, "--build", bin_dir, "--out", out, "--no-plots", "--mode", "lockstep",
                        "--measure", "vision", "--timeout", str(timeout)] + list(extra),
                       capture_output=True, text=True, env=env, timeout=timeout + 60)
    print(p.stdout, p.stderr)
    return p, out


def skip_unless_testbed(bin_dir, *names):
    """None when the programs are built and a namespace testbed can be made here
    (root, ip netns, nft: scripts/setup); else skip()'s exit code, saying why."""
    rc = skip_unless_built(bin_dir, *names)
    if rc is not None:
        return rc
    if os.geteuid() != 0 or not shutil.which("nft") or subprocess.run(["ip", "netns", "list"],
                                                                    capture_output=True).returncode != 0:
        return skip("needs root, ip netns and nft (scripts/setup)")
    return None
