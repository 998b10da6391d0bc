#!/usr/bin/env python3
"""Secure mode across hosts (docs/security.md "Several hosts"): the demo
(deploy/scenarios/demo.yaml, lockstep, vision in the loop) on the namespace
testbed (`swarm up --netns`: the world and audit on one host, each robot on a
host of its own, UDP between them, simple discovery with initial peers), run
plain and run with --secure: ground_truth.csv identical byte for byte; the
secure run's audit clean and seeing every participant with endpoints, its
run.json and summary line secure, every host's profile UDP only with initial
peers; --secure with --discovery server is refused (exit 2).
Needs root and ip netns; skipped without (exit 77; under CI=true a failure)."""
import filecmp
import os
import shutil
import subprocess
import sys

from security_helpers import SRC, SWARM, BIN, Checks, finish, keys, load_json, ready_with_vision, up  # noqa: E402
from swarm_helpers import skip  # noqa: E402

check = Checks()
DEMO = os.path.join(SRC, "deploy", "scenarios", "demo.yaml")


def main():
    rc = ready_with_vision()
    if rc is not None:
        return rc
    if os.geteuid() != 0 or not shutil.which("ip") or subprocess.run(["ip", "netns", "list"],
                                                                     capture_output=True).returncode != 0:
        return skip("needs root and ip netns (scripts/setup)")
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        k = keys(DEMO, os.path.join(tmp, "keys"))
        r = subprocess.run([SWARM, "up", DEMO, "--build", BIN, "--netns", "--secure", k, "--discovery", "server",
                            "--dry-run"], capture_output=True, text=True, timeout=60)
        check(r.returncode == 2 and "discovery server" in r.stderr,
              f"--secure with --discovery server refused (exit {r.returncode}: {r.stderr.strip()[-160:]})")
        runs = {}
        for label, secure in (("plain", None), ("secure", k)):
            out = os.path.join(tmp, label)
            p = up(DEMO, out, secure, ["--netns", "--mode", "lockstep"])
            log = finish(p)
            check(p.returncode == 0, f"{label} over --netns: done (exit {p.returncode})")
            runs[label] = (out, log)
        a, b = (os.path.join(runs[x][0], "ground_truth.csv") for x in ("plain", "secure"))
        same = os.path.isfile(a) and os.path.isfile(b) and filecmp.cmp(a, b, shallow=False)
        rows = sum(1 for _ in open(a)) if os.path.isfile(a) else 0
        check(same and rows > 1000, f"ground_truth.csv identical, plain and secure over namespaces ({rows} rows)")
        out, log = runs["secure"]
        check("secure (sign)" in log and "audit clean" in log, "the summary line says secure (sign), audit clean")
        run = load_json(os.path.join(out, "run.json")) if os.path.exists(os.path.join(out, "run.json")) else {}
        check(run.get("secure", {}).get("protection") == "sign", f"run.json says secure: {run.get('secure')}")
        hosts = load_json(os.path.join(out, "hosts.json")) if os.path.exists(os.path.join(out, "hosts.json")) else {}
        placed = set((hosts.get("placement") or {}).values())
        check(len(placed) >= 3 and hosts.get("discovery") == "simple",
              f"the processes ran on {len(placed)} namespace hosts, simple discovery ({hosts.get('discovery')})")
        profiles = [os.path.join(out, "hosts", f) for f in sorted(os.listdir(os.path.join(out, "hosts")))] \
            if os.path.isdir(os.path.join(out, "hosts")) else []
        udp_only = all("<type>UDPv4</type>" in open(f).read() and "<initialPeersList>" in open(f).read()
                       and "SHM" not in open(f).read() for f in profiles)
        check(profiles and udp_only, f"every host's profile is UDP only with initial peers ({len(profiles)} profiles)")
        audit = load_json(os.path.join(out, "audit.json")) if os.path.exists(os.path.join(out, "audit.json")) else {}
        seen = [p for p in audit.get("participants", []) if p.get("readers") or p.get("writers")]
        procs = [p["name"] for p in load_json(os.path.join(out, "processes.json"))["processes"]
                 if p["name"] != "audit"]
        check(audit.get("clean") is True and len(seen) >= len(procs),
              f"the audit is clean and saw endpoints of {len(seen)} participants ({len(procs)} processes)")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
