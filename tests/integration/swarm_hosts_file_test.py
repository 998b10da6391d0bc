#!/usr/bin/env python3
"""Hosts files of `swarm up --hosts` (no DDS, no root): mistakes are one
`file:line: field: reason` line and exit 2 before anything starts; a good
file places every process, prefixes its command with its host's exec and
VISFORM_DDS_PROFILE, and the generated profiles bind UDPv4 to the host's
address with initial peers on every host and a peer range that covers the
busiest host (15 robots' 29 services on one host: 37)."""
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from swarm_helpers import Checks, skip_unless_built  # noqa: E402

SRC = os.environ.get("VISFORM_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BIN = os.environ.get("VISFORM_BINARY_DIR", os.path.join(SRC, "build"))
SWARM = os.path.join(SRC, "deploy", "swarm")
DEMO = os.path.join(SRC, "deploy", "scenarios", "demo.yaml")
sys.path.insert(0, os.path.join(SRC, "deploy", "lib"))
from visform_swarm import hosts as hostsmod, profiles  # noqa: E402
check = Checks()

GOOD_HOSTS = """hosts:
  - {name: sim, address: 10.77.0.1, exec: "ip netns exec labA-h1"}
  - {name: h1, address: 10.77.0.2, exec: "ssh -tt robot1.lab"}
"""

BAD = {  # text -> (line, words the message must hold)
    GOOD_HOSTS + "placement: {world: sim, audit: sim, \"robot[1-2]/*\": h1}\n": (4, ["placement", "robot3/vision"]),
    GOOD_HOSTS + "placement: {world: nowhere}\n": (4, ["placement.world", "no host 'nowhere'"]),
    GOOD_HOSTS + "placement: {\"robot[3-1]/*\": h1}\n": (4, ["placement.robot[3-1]/*", "empty"]),
    GOOD_HOSTS + "placement: {\"robots/*\": h1}\n": (4, ["placement.robots/*", "want world"]),
    GOOD_HOSTS + "colour: blue\n": (4, ["colour", "unknown key"]),
    "hosts:\n  - {name: a, address: 10.0.0.300}\n": (2, ["hosts[0].address", "not an IPv4"]),
    "hosts:\n  - {name: a, address: 127.0.0.1}\n": (2, ["hosts[0].address", "loopback"]),
    "hosts:\n  - {name: a, address: 10.0.0.1}\n  - {name: a, address: 10.0.0.2}\n": (3, ["hosts[1].name", "two hosts"]),
    "hosts:\n  - {name: a, address: 10.0.0.1}\n  - {name: b, address: 10.0.0.1}\n": (3, ["hosts[1].address", "also a's"]),
    "hosts:\n  - {name: a, address: 10.0.0.1, port: 5}\n": (2, ["hosts[0].port", "unknown key"]),
    "hosts:\n  - {name: a}\n": (2, ["hosts[0].address", "missing"]),
    "hosts:\n  - {name: a, address: 10.0.0.1, name: b}\n": (2, ["hosts[0].name", "given twice"]),
    "hosts: [\n": (2, ["(yaml)"]),
    "placement: {world: a}\n": (1, ["hosts", "missing"]),
}


def up(hosts_path, *extra):
    env = dict(os.environ, VISFORM_SWARM_STATE=hosts_path + ".state")
    return subprocess.run([SWARM, "up", DEMO, "--build", BIN, "--hosts", hosts_path, "--dry-run", *extra],
                          capture_output=True, text=True, timeout=60, env=env)


def main():
    rc = skip_unless_built(os.path.join(BIN, "bin"), "visform-scenario-info")
    if rc is not None:
        return rc
    with tempfile.TemporaryDirectory(prefix="visform-hosts-") as tmp:
        for i, (text, (line, words)) in enumerate(BAD.items()):
            path = os.path.join(tmp, f"bad{i}.yaml")
            with open(path, "w") as f:
                f.write(text)
            r = up(path)
            msg = r.stderr.strip()
            ok = r.returncode == 2 and msg.startswith(f"swarm: {path}:{line}: ") and all(w in msg for w in words)
            check(ok, f"bad hosts file {i}: exit {r.returncode}, '{msg}'")
        path = os.path.join(tmp, "good.yaml")
        with open(path, "w") as f:
            f.write(GOOD_HOSTS + 'placement:\n  world: sim\n  audit: sim\n  "robot[1,3]/*": h1\n  "*": sim\n')
        r = up(path)
        lines = {ln.split(":", 1)[0]: ln for ln in r.stdout.splitlines() if ":" in ln}
        check(r.returncode == 0, f"good hosts file: dry run exit {r.returncode} {r.stderr.strip()}")
        check("ip netns exec labA-h1 env " in lines.get("world", "") and "/sim.xml " in lines.get("world", ""),
              f"world on sim through its exec prefix with sim's profile ({lines.get('world')})")
        check(lines.get("robot3/vision", "").startswith("robot3/vision: ssh -tt robot1.lab env ")
              and "/h1.xml" in lines.get("robot3/vision", ""), "robot3/vision on h1 through ssh")
        check("labA-h1" in lines.get("robot2/vision", ""), "robot2 falls through to '*': sim")
        # a profile for 29 participants on one host
        layout = hostsmod.load(path)
        where = {n: layout.host("h1") for n in [f"robot{k}/{s}" for k in range(1, 16) for s in ("vision", "controller")][1:]}
        where.update(world=layout.host("sim"), audit=layout.host("sim"))
        paths = profiles.write_profiles(os.path.join(tmp, "profiles"), layout, where)
        xml = open(paths["robot2/vision"]).read()
        check(len(where) == 31 and "<maxInitialPeersRange>37</maxInitialPeersRange>" in xml,
              "29 participants on h1: maxInitialPeersRange 37 (29 + 8)")
        check("<interfaceWhiteList><address>10.77.0.2</address></interfaceWhiteList>" in xml
              and "<useBuiltinTransports>false</useBuiltinTransports>" in xml and "SHM" not in xml,
              "h1's profile: UDPv4 bound to 10.77.0.2, no builtin transports, no shared memory")
        check(xml.count("<udpv4><address>") == 2 and "10.77.0.1" in xml, "initial peers: both hosts' addresses")
        check(profiles.rtps_ports(76, 3) == {"discovery_multicast": 26400, "discovery_unicast": 26416,
                                             "user_multicast": 26401, "user_unicast": 26417},
              "RTPS ports of domain 76, participant 3: 26416 / 26417 (README's formula)")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
