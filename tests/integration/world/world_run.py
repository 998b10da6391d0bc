"""Starts robot services and the world as real processes for one run (helpers
for the world integration tests)."""
import csv
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import swarm_helpers  # noqa: E402
from swarm_helpers import SKIP, Checks, load_json  # noqa: E402,F401 (re-exported to the world tests)

SRC = os.environ.get("VISFORM_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "..")))
BIN = os.path.join(os.environ.get("VISFORM_BINARY_DIR", os.path.join(SRC, "build")), "bin")
HERE = os.path.dirname(os.path.abspath(__file__))
# The vision-in-the-loop tests' services for three.yaml: robot1 leads on its
# trajectory (the world draws no frames for it, it has no vision service).
VISION_SERVICES = [("controller", 1)] + [(s, k) for k in (2, 3) for s in ("vision", "controller")]
VISION_BINARIES = ("visform-world", "visform-controller", "visform-vision")


def skip_unless_built(*names):
    """None when every program is built; else the test's exit code (swarm_helpers.skip:
    77, or a failure under CI=true)."""
    return swarm_helpers.skip_unless_built(BIN, *names)


def built(*names):
    return all(os.access(os.path.join(BIN, n), os.X_OK) for n in names)


class Run:
    """services: list of (service, robot); world_args: extra visform-world args;
    env: extra environment of every process."""

    def __init__(self, scenario, out, services, world_args, timeout=120, env=None):
        self.scenario, self.out, self.timeout = scenario, out, timeout
        env = dict(os.environ, **(env or {}))
        os.makedirs(out, exist_ok=True)
        self.services = {}
        for service, k in services:
            log = open(os.path.join(out, f"robot{k}-{service}.log"), "w")
            p = subprocess.Popen([os.path.join(BIN, f"visform-{service}"), "--robot", str(k), scenario],
                                 stdout=log, stderr=subprocess.STDOUT, env=env)
            self.services[(service, k)] = p
        self.world_log = open(os.path.join(out, "world.out"), "w")
        self.world = subprocess.Popen([os.path.join(BIN, "visform-world"), scenario, "--out", out] + world_args,
                                      stdout=self.world_log, stderr=subprocess.STDOUT, env=env)

    def wait_running(self, timeout=60):
        """True once the world's status.json says running (its first write: t ≈ 0);
        False if the world ended first or `timeout` wall seconds passed."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and self.world.poll() is None:
            try:
                if load_json(os.path.join(self.out, "status.json")).get("state") == "running":
                    return True
            except (OSError, ValueError):
                pass
            time.sleep(0.02)
        return False

    def kill(self, service, k, sig=signal.SIGKILL):
        self.services[(service, k)].send_signal(sig)

    def finish(self):
        """Waits for the world, then SIGTERMs the services; returns (world rc, {key: rc})."""
        try:
            rc = self.world.wait(timeout=self.timeout)
        except subprocess.TimeoutExpired:
            self.world.kill()
            rc = "timeout"
        codes = {}
        for key, p in self.services.items():
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for key, p in self.services.items():
            try:
                codes[key] = p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                codes[key] = "hung"
        return rc, codes


def last_errors(out):
    with open(os.path.join(out, "errors.csv")) as f:
        rows = list(csv.DictReader(f))
    return {k: float(v) for k, v in rows[-1].items() if k != "t"}


def read(path):
    with open(path, "rb") as f:
        return f.read()
