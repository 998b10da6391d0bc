#!/usr/bin/env python3
"""The scripts keep their word on the command line: `--help` prints help,
exits 0 and changes nothing (no tracked file rewritten, no folder left in
$TMPDIR); a bad argument exits 2 with a message and leaves nothing behind
either; the tracked thesis scenarios are what scripts/gen_thesis_scenarios
makes. No DDS, no build needed.
"""
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from swarm_helpers import Checks  # noqa: E402

SRC = os.environ.get("VISFORM_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
THESIS = os.path.join(SRC, "deploy", "scenarios", "thesis")
check = Checks()

# script -> a bad command line of it
SCRIPTS = {
    "scripts/gen_thesis_scenarios": ["--frobnicate"],
    "scripts/gen_chain_scenarios": ["--frobnicate"],
    "scripts/string_bench": ["--laws", "pid"],
    "scripts/plot_string": [],                         # OUT.png and REPORT.json missing
    "scripts/plot_eps_sweep": [],                      # DIR missing
    "scripts/plot_run": [],                            # RUN_DIR missing
    "scripts/vision_errors": [],                       # RUN_DIR missing
    "scripts/fault_report": [],                        # RUN_DIR missing
    "scripts/contacts": [],                            # RUN_DIR missing
    "scripts/swarm_bench": ["--robots", "x"],
    "scripts/security_bench": ["--robots", "x"],
    "scripts/swarm_ab": ["--robots", "3", "--a-env", "NOEQUALS"],
    "deploy/swarm": ["up"],                            # scenario missing
    "deploy/netlab": ["up", "0"],                      # no hosts
    "scripts/net_bench": ["faults", "--loss", "200"],  # loss outside 0..100 (checked before root)
}


def undocumented_options(help_text):
    """Options of an argparse help text with no help of their own: an option line
    ("  --rounds R") with neither text after the option nor an indented line below."""
    lines = help_text.splitlines()
    bare = []
    for i, line in enumerate(lines):
        text = line.strip()
        if not line.startswith("  -"):  # argparse indents an option by 2, its wrapped help by more
            continue
        nxt = lines[i + 1] if i + 1 < len(lines) else ""
        if not re.search(r"\S {2,}\S", text) and not (nxt.startswith(" " * 8) and not nxt.strip().startswith("-")):
            bare.append(text)
    return bare


def snapshot():
    return {f: os.stat(os.path.join(THESIS, f)).st_mtime_ns for f in sorted(os.listdir(THESIS))}


def main():
    before = snapshot()
    check(len(before) == 24, f"deploy/scenarios/thesis holds the 24 generated files ({len(before)})")
    with tempfile.TemporaryDirectory() as tmp:
        scratch = os.path.join(tmp, "tmpdir")
        os.makedirs(scratch)
        env = dict(os.environ, TMPDIR=scratch)
        for script, bad in SCRIPTS.items():
            path = os.path.join(SRC, script)
            h = subprocess.run([path, "--help"], capture_output=True, text=True, env=env, cwd=tmp, timeout=60)
            check(h.returncode == 0 and "usage" in h.stdout.lower() and not h.stderr.strip(),
                  f"{script} --help: exit 0, usage on stdout (exit {h.returncode}, stderr {h.stderr.strip()[-200:]!r})")
            bare = undocumented_options(h.stdout)
            check(not bare, f"{script} --help: every option has a line of help (without: {bare})")
            b = subprocess.run([path] + bad, capture_output=True, text=True, env=env, cwd=tmp, timeout=60)
            lines = [x for x in b.stderr.strip().splitlines() if x.strip()]
            check(b.returncode == 2 and lines and "Traceback" not in b.stderr,
                  f"{script} {' '.join(bad)}: exit 2 with a message, no traceback (exit {b.returncode}: "
                  f"{lines[-1] if lines else ''!r})")
        check(os.listdir(scratch) == [], f"nothing left in $TMPDIR ({os.listdir(scratch)})")
        check(sorted(os.listdir(tmp)) == ["tmpdir"], f"nothing written to the working folder ({os.listdir(tmp)})")
    check(snapshot() == before, "no tracked scenario file was rewritten")
    c = subprocess.run([os.path.join(SRC, "scripts", "gen_thesis_scenarios"), "--check"], capture_output=True,
                       text=True, timeout=60)
    check(c.returncode == 0, f"the tracked thesis scenarios are what gen_thesis_scenarios makes ({c.stdout.strip()}"
                             f"{c.stderr.strip()})")
    c = subprocess.run([os.path.join(SRC, "scripts", "gen_chain_scenarios"), "--check"], capture_output=True,
                       text=True, timeout=60)
    check(c.returncode == 0, f"the tracked deep formations are what gen_chain_scenarios makes ({c.stdout.strip()}"
                             f"{c.stderr.strip()})")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
