#!/usr/bin/env python3
"""Multi-host swarms on the namespace testbed (issue "Multi-host experiments").

1. demo.yaml with the world and audit on host h1, robot 1-2 on h2, robot 3
   on h3 (`swarm up --hosts`): lockstep ground_truth.csv byte-identical to the
   single-host run; the audit (on h1) clean and seeing every participant of
   every host with endpoints; every host's switch port carried traffic, and
   no packet of the run's (10.77.0.0/24 or the domain's RTPS ports) was seen
   in the test's own network namespace.
2. The initial-peers trap: 15 robots, the world and audit on h1 and all 29
   robot services on h2: the world starts (every robot's services matched)
   and the audit sees the world and the 29 services.
3. SIGKILL of a `swarm up --netns` launcher: its namespaces are gone within
   10 s (the reaper), and so are its processes.
The test's own lab is removed however the test ends (a reaper as well).
Needs root, ip netns and nft; skipped without (exit 77; under CI=true a failure).
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from lab_helpers import BIN, SRC, SWARM, namespace_lab, netlab, ready  # noqa: E402
from swarm_helpers import Checks, load_json, wait_for  # noqa: E402
sys.path.insert(0, os.path.join(SRC, "scripts"))

check = Checks()


def swarm_up(tmp, label, scenario, *extra, timeout=150):
    out = os.path.join(tmp, label)
    env = dict(os.environ, VISFORM_SWARM_STATE=os.path.join(tmp, f"{label}.state"))
    t0 = time.monotonic()
    r = subprocess.run([SWARM, "up", scenario, "--build", BIN, "--out", out, "--mode", "lockstep", "--no-plots",
                        "--timeout", str(timeout - 20), *extra], capture_output=True, text=True, env=env,
                       timeout=timeout)
    print(f"--- {label} ({time.monotonic() - t0:.1f} s, exit {r.returncode})\n" + r.stdout[-1500:] + r.stderr[-1500:])
    return r.returncode, out


class LeakCounter:
    """nft counters in the test's own namespace: packets from/to the lab's subnet and to the domain's ports."""

    def __init__(self, domain):
        self.table = f"vfleak{os.getpid()}"
        lo, hi = 7400 + 250 * domain, 7400 + 250 * domain + 249
        chains = ""
        for hook in ("input", "output", "forward"):
            chains += (f"chain {hook} {{ type filter hook {hook} priority 0; policy accept; "
                       f"ip saddr {netlab.SUBNET}.0/24 counter; ip daddr {netlab.SUBNET}.0/24 counter; "
                       f"udp dport {lo}-{hi} counter; }}\n")
        subprocess.run(["nft", "-f", "-"], input=f"table inet {self.table} {{\n{chains}}}\n", check=True,
                       text=True, timeout=30)

    def packets(self):
        r = subprocess.run(["nft", "-j", "list", "table", "inet", self.table], capture_output=True, text=True,
                           timeout=30)
        n = 0
        for item in json.loads(r.stdout)["nftables"]:
            for e in item.get("rule", {}).get("expr", []):
                if "counter" in e:
                    n += e["counter"]["packets"]
        return n

    def remove(self):
        subprocess.run(["nft", "delete", "table", "inet", self.table], capture_output=True, timeout=30)


def hosts_file(tmp, lab, placement):
    path = os.path.join(tmp, f"hosts-{len(placement)}.yaml")
    with open(path, "w") as f:
        f.write(netlab.hosts_yaml(lab))
        f.write("placement:\n" + "".join(f'  "{k}": {v}\n' for k, v in placement.items()))
    return path


def participants(audit):
    return {p["name"]: p for p in audit.get("participants", [])}


def part_same_result(tmp, lab, leak):
    scen = os.path.join(SRC, "deploy", "scenarios", "demo.yaml")
    rc1, single = swarm_up(tmp, "single", scen)
    check(rc1 == 0, f"single-host demo run ends cleanly (exit {rc1})")
    before = {h["name"]: netlab.link_stats(lab["lab"], h["name"]) for h in lab["hosts"]}
    leaked_before = leak.packets()  # the single-host run used the domain's ports on lo
    hosts = hosts_file(tmp, lab, {"world": "h1", "audit": "h1", "robot[1-2]/*": "h2", "robot3/*": "h3"})
    rc2, multi = swarm_up(tmp, "multi", scen, "--hosts", hosts)
    check(rc2 == 0, f"three-host demo run ends cleanly (exit {rc2})")
    gt1, gt2 = os.path.join(single, "ground_truth.csv"), os.path.join(multi, "ground_truth.csv")
    same = os.path.isfile(gt1) and os.path.isfile(gt2) and open(gt1, "rb").read() == open(gt2, "rb").read()
    rows = sum(1 for _ in open(gt2)) if os.path.isfile(gt2) else 0
    check(same and rows > 1000, f"lockstep ground_truth.csv byte-identical on three hosts and on one ({rows} rows)")
    audit = load_json(os.path.join(multi, "audit.json")) if os.path.isfile(os.path.join(multi, "audit.json")) else {}
    seen = participants(audit)
    want = {"world", "robot1/controller", "robot2/vision", "robot2/controller", "robot3/vision",
            "robot3/controller"}
    check(audit.get("clean") is True and set(seen) == want,
          f"audit on h1 clean ({audit.get('clean')}) and sees every participant of every host ({sorted(seen)})")
    check(all(seen[n]["writers"] and seen[n]["readers"] for n in want if n in seen),
          "every service and the world have readers and writers in the audit")
    ref = load_json(os.path.join(single, "audit.json")) if os.path.isfile(os.path.join(single, "audit.json")) else {}
    ends = lambda a: {(p["name"], k, e["topic"]) for p in a.get("participants", [])  # noqa: E731
                      for k in ("writers", "readers") for e in p[k]}
    check(ends(audit) == ends(ref) and len(ends(ref)) > 20,
          f"the same {len(ends(ref))} endpoints (participant, kind, topic) as on one host "
          f"(missing {sorted(ends(ref) - ends(audit))[:4]}, extra {sorted(ends(audit) - ends(ref))[:4]})")
    placed = load_json(os.path.join(multi, "hosts.json"))["placement"]
    check(placed.get("world") == "h1" and placed.get("robot2/vision") == "h2" and placed.get("robot3/vision") == "h3",
          f"hosts.json records the placement ({placed})")
    after = {h["name"]: netlab.link_stats(lab["lab"], h["name"]) for h in lab["hosts"]}
    moved = {n: after[n]["rx_packets"] - before[n]["rx_packets"] for n in after}
    check(all(v > 500 for v in moved.values()), f"every host's link carried the run's traffic (packets {moved})")
    n = leak.packets() - leaked_before
    check(n == 0, f"no packet of the run outside the bridge ({n} counted in the test's own namespace)")


def part_peer_range(tmp, lab):
    import importlib.machinery
    bench = importlib.machinery.SourceFileLoader("swarm_bench", os.path.join(SRC, "scripts", "swarm_bench")).load_module()
    scen = os.path.join(tmp, "fifteen.yaml")
    with open(scen, "w") as f:
        f.write(bench.scenario(15, 1.0))
    hosts = hosts_file(tmp, lab, {"world": "h1", "audit": "h1", "robot*/*": "h2"})
    rc, out = swarm_up(tmp, "fifteen", scen, "--hosts", hosts)
    log = open(os.path.join(out, "logs", "world.log")).read() if os.path.isfile(os.path.join(out, "logs", "world.log")) else ""
    check(rc == 0 and "every robot's services matched" in log,
          f"15 robots, 29 services on one host: every robot's services matched and the run ends (exit {rc})")
    audit = load_json(os.path.join(out, "audit.json")) if os.path.isfile(os.path.join(out, "audit.json")) else {}
    n = len(audit.get("participants", []))
    check(n == 30 and audit.get("clean") is True, f"the audit sees the world and all 29 services, clean ({n})")
    prof = open(os.path.join(out, "hosts", "h2.xml")).read()
    check("<maxInitialPeersRange>37</maxInitialPeersRange>" in prof,
          "h2's profile probes participant ids 0..36 (29 + 8), not Fast DDS's default 4")


def part_sigkill(tmp):
    scen = os.path.join(SRC, "deploy", "scenarios", "demo.yaml")
    env = dict(os.environ, VISFORM_SWARM_STATE=os.path.join(tmp, "kill.state"))
    p = subprocess.Popen([SWARM, "up", scen, "--build", BIN, "--out", os.path.join(tmp, "killed"), "--netns",
                          "--no-plots", "--timeout", "100"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                         env=env, start_new_session=True)
    lab = f"vfs{p.pid % 100000}d"
    mine = lambda: [ns for ns in netlab.existing_namespaces() if ns.startswith(lab)]  # noqa: E731
    made = wait_for(lambda: len(mine()) == 5 and os.path.isfile(os.path.join(tmp, "killed", "status.json")), 60, 0.1)
    check(made, f"swarm up --netns made 5 namespaces for 3 robots ({mine()})")
    pids = []
    for ns in mine():
        pids += subprocess.run(["ip", "netns", "pids", ns], capture_output=True, text=True).stdout.split()
    os.kill(p.pid, signal.SIGKILL)
    p.wait()
    gone = wait_for(lambda: not mine(), 10, 0.1)
    check(gone, f"after SIGKILL of the launcher its namespaces are gone within 10 s (left: {mine()})")
    alive = [x for x in pids if os.path.exists(f"/proc/{x}")]
    wait_for(lambda: not [x for x in pids if os.path.exists(f"/proc/{x}")], 10, 0.1)
    alive = [x for x in pids if os.path.exists(f"/proc/{x}")]
    check(len(pids) > 0 and not alive, f"and its {len(pids)} processes in them ended (left: {alive})")


def main():
    rc, domain = ready()
    if rc is not None:
        return rc
    with namespace_lab("vft", 3, check) as lab:
        leak = LeakCounter(domain)
        try:
            with tempfile.TemporaryDirectory(prefix="visform-multihost-") as tmp:
                part_same_result(tmp, lab, leak)
                part_peer_range(tmp, lab)
                part_sigkill(tmp)
        finally:
            leak.remove()
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
