"""What the launcher needs of a scenario: its name and robot ids.

Asked from `visform-scenario-info` (tools/scenario_info), which validates the
scenario with libs/scenario and prints JSON, so the launcher never parses YAML.
"""
import json
import os
import subprocess

from .errors import UsageError


class ScenarioInfo:
    def __init__(self, path, data):
        self.path = path
        self.name = data["name"]
        self.robots = [int(r["id"]) for r in data["robots"]]
        # Robots with a camera: those with leaders to look at; a formation leader
        # follows its trajectory blind (the world draws no frames for it, it runs
        # no vision service) unless its safety filter runs (safety.leaders).
        safety = data.get("safety") or {}
        leaders_see = bool(safety.get("enabled", True) and safety.get("leaders", False))
        self.watchers = [int(r["id"]) for r in data["robots"] if r.get("leaders") or leaders_see]
        self.duration = float(data.get("duration", 0.0))
        self.mode = data.get("world_mode", "lockstep")
        self.raw = data


def load(path, build_dir):
    if not os.path.isfile(path):
        raise UsageError(f"scenario file '{path}' does not exist")
    tool = os.path.join(build_dir, "bin", "visform-scenario-info")
    if not os.access(tool, os.X_OK):
        raise UsageError(f"{tool} not found: build it "
                         f"(cmake --build {build_dir} --target visform-scenario-info) or pass --build DIR")
    try:
        out = subprocess.run([tool, path], capture_output=True, text=True, timeout=60)
    except subprocess.TimeoutExpired:
        raise UsageError(f"{tool} {path}: no answer within 60 s")
    if out.returncode != 0:
        msg = (out.stderr or out.stdout).strip() or f"exit code {out.returncode}"
        raise UsageError(msg)
    try:
        data = json.loads(out.stdout)
        return ScenarioInfo(os.path.abspath(path), data)
    except (ValueError, KeyError, TypeError) as e:
        raise UsageError(f"{tool} printed unexpected output for {path}: {e}")


def feasibility_warnings(path, build_dir):
    """Followers whose spec asks more than vmax or their turn bound along the
    leader's trajectory (`visform-scenario-info --check`): one line each, none if feasible."""
    tool = os.path.join(build_dir, "bin", "visform-scenario-info")
    try:
        out = subprocess.run([tool, "--check", path], capture_output=True, text=True, timeout=120)
    except (OSError, subprocess.TimeoutExpired) as e:
        return [f"feasibility check not run: {e}"]
    if out.returncode == 0:
        return []
    lines = out.stdout.strip().splitlines()
    return lines[:-1] if out.returncode == 3 else [(out.stderr or out.stdout).strip()]
