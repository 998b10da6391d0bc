#!/usr/bin/env python3
"""scripts/contacts on a made-up run folder: robot 2 backs into robot 1
standing behind it, robot 3 drives into robot 4 standing ahead of it; each
pair is one episode, named by what brought it about, at the time the boxes
(0.50 x 0.46 m, heading 0: touching at 0.50 m apart) start to overlap, and a
body given with --body moves that time. No DDS, no build needed.
"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from swarm_helpers import Checks  # noqa: E402

SRC = os.environ.get("VISFORM_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
check = Checks()
DT = 0.01
V = 0.5


def write_run(d):
    """t in [0, 2] s: robot 2 from x = 1.0 backward at V, robot 3 from x = -1.0 forward at V."""
    cols = ["t"] + [f"{k}_{i}" for i in (1, 2, 3, 4) for k in ("x", "y", "theta", "v", "w", "alive")]
    with open(os.path.join(d, "ground_truth.csv"), "w") as f:
        f.write(",".join(cols) + "\n")
        for n in range(201):
            t = n * DT
            x2, x3 = 1.0 - V * t, -1.0 + V * t
            robots = [(0.0, 0.0, 0.0), (x2, 0.0, -V), (x3, 5.0, V), (0.0, 5.0, 0.0)]
            row = [t] + [z for x, y, v in robots for z in (x, y, 0.0, v, 0.0, 1)]
            f.write(",".join(f"{z:.6f}" for z in row) + "\n")


def run(d, *extra):
    out = os.path.join(d, "contacts.json")
    p = subprocess.run([os.path.join(SRC, "scripts", "contacts"), d, "--json", out, *extra],
                       capture_output=True, text=True, timeout=60)
    print(p.stdout, p.stderr)
    with open(out) as f:
        return p.returncode, p.stdout, json.load(f)["episodes"]


def main():
    with tempfile.TemporaryDirectory(prefix="visform-contacts-") as d:
        write_run(d)
        code, text, eps = run(d)
        check(code == 0, f"exit 0 ({code})")
        check([e["robots"] for e in eps] == [[1, 2], [3, 4]], f"one episode per pair ({[e['robots'] for e in eps]})")
        # 0.5 m apart (touching) after (1.0 - 0.5) / V = 1.0 s.
        check(all(abs(e["t"] - 1.0) < 0.015 for e in eps), f"each starts at 1.0 s ({[e['t'] for e in eps]})")
        by = {tuple(e["robots"]): e for e in eps}
        r2 = by[(1, 2)]["robot2"]
        check(r2["cause"] == "reverses into" and abs(abs(r2["bearing_deg"]) - 180) <= 1,
              f"robot 2 reverses into robot 1 behind it ({r2})")
        check(by[(1, 2)]["robot1"]["cause"] is None, "robot 1, standing, brought nothing about")
        r3 = by[(3, 4)]["robot3"]
        check(r3["cause"] == "drives into" and r3["bearing_deg"] == 0, f"robot 3 drives into robot 4 ahead ({r3})")
        check("2 collision episodes: drives into 1, reverses into 1" in text, "the count line names both causes")
        # Bodies of 0.30 m length touch at 0.30 m apart: after 1.4 s.
        code, _, eps = run(d, "--body", "0.30x0.46")
        check(code == 0 and len(eps) == 2 and all(abs(e["t"] - 1.4) < 0.015 for e in eps),
              f"--body 0.30x0.46: episodes at 1.4 s ({[e['t'] for e in eps]})")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
