"""Shared by the fault-campaign tests: run a swarm, read faults.jsonl, check
that no process is left."""
import contextlib
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import domain_spread  # noqa: E402
from swarm_helpers import SWARM_PROGRAMS, load_json, skip_unless_built  # noqa: E402

SRC = os.environ.get("VISFORM_SOURCE_DIR",
                     os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BIN = os.environ.get("VISFORM_BINARY_DIR", os.path.join(SRC, "build"))
SWARM = os.path.join(SRC, "deploy", "swarm")
# Lines whose tick depends on wall time by nature (docs/run-folder.md, faults.jsonl).
WALL_KINDS = {"resumed", "command", "exited", "mode"}


def ready():
    """skip_unless_built's exit code (for main() to return) when a program is
    missing; else None, once this run has its own DDS domain (domain_spread)."""
    rc = skip_unless_built(os.path.join(BIN, "bin"), *SWARM_PROGRAMS)
    if rc is None:
        domain_spread.apply()
    return rc


@contextlib.contextmanager
def workspace(name):
    """A temporary folder visform-<name>-* and the environment for deploy/swarm
    in it: a state file of its own, so that `swarm kill/chaos/down` address
    this test's swarm and no other."""
    with tempfile.TemporaryDirectory(prefix=f"visform-{name}-") as tmp:
        yield tmp, dict(os.environ, VISFORM_SWARM_STATE=os.path.join(tmp, "state.json"))


def scenario_copy(tmp, name, base, extra="", replace=()):
    """deploy/scenarios/<base> as tmp/<name>: each (old, new) of replace applied
    to its text, then extra (YAML) appended. Returns the new file's path."""
    with open(os.path.join(SRC, "deploy", "scenarios", base)) as f:
        text = f.read()
    for old, new in replace:
        text = text.replace(old, new)
    path = os.path.join(tmp, name)
    with open(path, "w") as f:
        f.write(text + extra)
    return path


def table(path):
    """A CSV file of numbers with a header line, as {column: [values]}."""
    with open(path) as f:
        head = f.readline().strip().split(",")
        cols = [[] for _ in head]
        for line in f:
            for i, v in enumerate(line.strip().split(",")):
                cols[i].append(float(v))
    return dict(zip(head, cols))


def up(scenario, out, env, *extra, timeout=300):
    """deploy/swarm up ... (lockstep, no plots); the launcher's exit code and output."""
    p = subprocess.run([SWARM, "up", scenario, "--build", BIN, "--out", out, "--mode", "lockstep",
                        "--no-plots", "--timeout", str(timeout), *extra],
                       capture_output=True, text=True, env=env, timeout=timeout + 120)
    return p.returncode, p.stdout + p.stderr


def fault_lines(run):
    with open(os.path.join(run, "faults.jsonl")) as f:
        return [json.loads(line) for line in f if line.strip()]


def sim_fields(lines):
    """What two lockstep runs must share: each line's sim time and what it says,
    without pids and wall times (lines of WALL_KINDS left out)."""
    keep = ("t", "kind", "action", "target", "robots", "origin", "result", "at", "duration")
    return [tuple((k, json.dumps(x.get(k))) for k in keep) for x in lines if x.get("kind") not in WALL_KINDS]


def fault_report(run):
    p = subprocess.run([os.path.join(SRC, "scripts", "fault_report"), run, "--no-plot"],
                       capture_output=True, text=True, timeout=120)
    return p.returncode, [json.loads(x) for x in p.stdout.splitlines() if x.startswith("{")]


def leftover_processes(run):
    """Pids of processes.json (and their earlier runs) that still exist."""
    procs = load_json(os.path.join(run, "processes.json")).get("processes", [])
    pids = []
    for p in procs:
        for q in [p] + p.get("previous_runs", []):
            if q.get("pid"):
                pids.append(q["pid"])
    left = []
    for pid in pids:
        try:
            with open(f"/proc/{pid}/stat") as f:
                if f.read().rsplit(")", 1)[1].split()[0] != "Z":
                    left.append(pid)
        except OSError:
            pass
    return left


def complete(run):
    """The files a run folder must hold after faults: whole lines, parseable."""
    problems = []
    for name in ("ground_truth.csv", "faults.jsonl", "processes.json", "world.log"):
        path = os.path.join(run, name)
        if not os.path.exists(path) or os.path.getsize(path) == 0:
            problems.append(f"{name} missing or empty")
            continue
        with open(path, "rb") as f:
            if not f.read().endswith(b"\n"):
                problems.append(f"{name} ends mid-line")
    try:
        fault_lines(run)
    except ValueError as e:
        problems.append(f"faults.jsonl: {e}")
    return problems
