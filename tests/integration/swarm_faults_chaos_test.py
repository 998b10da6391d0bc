#!/usr/bin/env python3
"""`deploy/swarm chaos` on seven.yaml (issue "Fault campaigns", must-show):
a bounded random campaign of >= 20 kills, each followed by a start, over 60 s
simulated. No hang (the launcher ends within a bound), no process left, a
complete run folder, every follower back in spec within 5 s (sim) of the
last recovery in its chain. --measure oracle, so that it fits the test budget (every
process kind but the world is then the controllers; the vision services'
campaign is the longer documented run, README "Fault experiments").
Skipped (77; under CI=true a failure) when not built.

usage: swarm_faults_chaos_test.py [--vision] [--keep DIR]
  --vision    vision in the loop (no --measure oracle): the longer documented
              run of deploy/swarm.md, "Fault campaigns: what they measured"
  --keep DIR  the run folder at DIR (kept) instead of a temporary one
"""
import argparse
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fault_helpers import (BIN, SWARM, complete, fault_lines, leftover_processes, ready,  # noqa: E402
                           scenario_copy, table, workspace)
from swarm_helpers import Checks, load_json, wait_running  # noqa: E402

check = Checks()
BOUND_S = 170  # wall seconds the whole run may take (oracle)
BOUND_VISION_S = 600  # with vision in the loop: every frame drawn and searched
VMAX = 1.6  # seven.yaml
ELL_D = {2: 1.3454, 3: 1.3454, 4: 1.3454, 7: 1.5811}  # seven.yaml's lf specs


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vision", action="store_true", help="vision in the loop (the longer documented run)")
    ap.add_argument("--keep", metavar="DIR", help="the run folder at DIR (kept)")
    args = ap.parse_args()
    rc = ready()
    if rc is not None:
        return rc
    bound = BOUND_VISION_S if args.vision else BOUND_S
    with workspace("faults-chaos") as (tmp, env):
        scen = scenario_copy(tmp, "seven-chaos.yaml", "seven.yaml", "\nworld: {command_timeout: 1.0}\n",
                             replace=[("duration: 30", "duration: 72")])
        run = os.path.abspath(args.keep) if args.keep else os.path.join(tmp, "run")
        t0 = time.monotonic()
        measure = [] if args.vision else ["--measure", "oracle"]
        p = subprocess.Popen([SWARM, "up", scen, "--build", BIN, "--out", run, "--mode", "lockstep",
                              *measure, "--no-plots", "--timeout", str(bound)],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
        check(wait_running(run, p, 0.5), "the swarm runs")
        # 0.35 kills per simulated second: ~21 over 60 s, one every ~3 s. At
        # 0.8 a robot far down a chain stands through outage after outage and
        # falls metres behind, more than 5 s at vmax can close.
        c = subprocess.run([SWARM, "chaos", "--rate", "0.35", "--seed", "7", "--duration", "60"],
                           capture_output=True, text=True, env=env, timeout=30)
        check(c.returncode == 0, f"swarm chaos accepted ({c.stdout.strip()}{c.stderr.strip()})")
        try:
            out, _ = p.communicate(timeout=bound + 60)
        except subprocess.TimeoutExpired:
            p.kill()
            out, _ = p.communicate()
            check(False, "no hang: the launcher ended within its bound")
        print(out[-2000:])
        check(p.returncode == 0, f"swarm up exit 0 (got {p.returncode}) after {time.monotonic() - t0:.0f} s")
        check(not complete(run), f"run folder complete: {complete(run)}")
        check(not leftover_processes(run), f"no process left: {leftover_processes(run)}")
        lines = fault_lines(run)
        print("chaos:", [x for x in lines if x.get("kind") == "chaos"])
        print("not done:", [(x["t"], x["action"], x["target"], x.get("detail")) for x in lines
                            if x.get("kind") == "fault" and x.get("result") != "done"])
        faults = [x for x in lines if x.get("kind") == "fault" and x.get("result") == "done"]
        kills = [x for x in faults if x["action"] == "kill"]
        starts = [x for x in faults if x["action"] in ("start", "restart")]
        print(f"{len(kills)} kills, {len(starts)} starts, "
              f"{sum(1 for x in lines if x.get('kind') == 'not_matched')} starts that did not match at once")
        check(len(kills) >= 20 and len(starts) >= 20, f">= 20 kills and >= 20 restarts ({len(kills)}, {len(starts)})")
        status = load_json(os.path.join(run, "status.json"))
        check(status.get("state") == "done" and not status.get("dead"), f"ran to its end, nobody dead ({status})")
        err = table(os.path.join(run, "errors.csv"))
        summary = load_json(os.path.join(run, "summary.json"))
        leaders = {f["id"]: f["leaders"] for f in summary["followers"]}
        print(f"collision episodes {summary.get('collisions')}, closest approach "
              f"{summary.get('min_pair_distance_m')} m")

        def upstream(k):
            out = {k}
            for j in leaders.get(k, []):
                out |= upstream(j)
            return out

        with open(os.path.join(run, "ground_truth.csv")) as f:
            head_gt = f.readline().strip().split(",")
            gt = [dict(zip(head_gt, map(float, line.split(",")))) for line in f]

        def slot_distance(fid, i):
            """How far follower fid is from its place at errors.csv row i [m]: lf, by the
            law of cosines from e = (l_d - l, alpha_d - alpha); 2lf, at least the larger
            length error."""
            e1, e2 = err[f"e1_{fid}"][i], err[f"e2_{fid}"][i]
            if fid not in ELL_D:
                return max(abs(e1), abs(e2))
            ld = ELL_D[fid]
            ell = ld - e1
            return math.sqrt(max(0.0, ld * ld + ell * ell - 2 * ld * ell * math.cos(e2)))

        for fid in sorted(leaders):
            chain = upstream(fid)
            last = max([x["t"] for x in lines if x.get("kind") == "revived" and set(x["robots"]) & chain] or [0.0])
            settled = None  # first time after `last` from which both errors stay in the band
            for t, e1, e2 in zip(err["t"], err[f"e1_{fid}"], err[f"e2_{fid}"]):
                if t < last:
                    continue
                if abs(e1) < 0.05 and abs(e2) < 0.05:
                    settled = t if settled is None else settled
                else:
                    settled = None
            took = None if settled is None else settled - last
            # How far it was from its place then, and how long closing that
            # at vmax (less its place's speed, the last 5 s) takes: for the log.
            i0 = next(i for i, t in enumerate(err["t"]) if t >= last)
            d = slot_distance(fid, i0)
            v_slot = sorted(abs(r[f"v_{fid}"]) for r in gt[-500:])[250]
            check(took is not None and took <= 5.0,
                  f"robot {fid} back in spec {took if took is None else round(took, 2)} s (<= 5 s; "
                  f"{d:.2f} m from its place, {VMAX - v_slot:.2f} m/s to spare) after the last recovery "
                  f"in its chain (t={last:.2f} s)")
        if check.failures and not args.keep:  # kept for a look: the temporary folder goes
            keep = os.path.join(tempfile.gettempdir(), f"visform-faults-chaos-failed-{os.getpid()}")
            shutil.copytree(run, keep, ignore=shutil.ignore_patterns("*.csv"), dirs_exist_ok=True)
            print(f"run folder kept in {keep} (without its CSV files)")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
