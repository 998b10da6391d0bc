#!/usr/bin/env python3
"""Multi-host DDS on one machine: two network namespaces joined by a veth
pair (10.231.0.1/24 and .2, the addresses of deploy/profiles/udp_only.xml).

* With VISFORM_DDS_PROFILE=udp_only.xml a participant in host A is
  discovered by the audit in host B (UDPv4 unicast across the link).
* With localhost-only UDP (the default configuration minus shared memory,
  which crosses namespaces by design) it is not: nothing leaves host A.
Needs root (ip netns); skipped without it (exit 77; under CI=true a failure).
"""
import json
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import domain_spread  # noqa: E402
from swarm_helpers import skip  # noqa: E402

SRC = os.environ.get("VISFORM_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BIN = os.environ.get("VISFORM_BINARY_DIR", os.path.join(SRC, "build"))
AUDIT = os.path.join(BIN, "bin", "visform-audit")
PROBE = os.path.join(BIN, "tests", "visform-dds-probe")
UDP_ONLY = os.path.join(SRC, "deploy", "profiles", "udp_only.xml")

LOCALHOST_UDP_ONLY = """<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <transport_descriptors><transport_descriptor>
    <transport_id>lo_udp</transport_id><type>UDPv4</type>
    <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
  </transport_descriptor></transport_descriptors>
  <participant profile_name="test_localhost_udp" is_default_profile="true"><rtps>
    <userTransports><transport_id>lo_udp</transport_id></userTransports>
    <useBuiltinTransports>false</useBuiltinTransports>
  </rtps></participant>
</profiles></dds>
"""


def sh(*cmd):
    subprocess.run(list(cmd), check=True, capture_output=True, timeout=30)


class Hosts:
    def __init__(self):
        tag = f"vf{os.getpid() % 100000}"
        self.a, self.b = f"{tag}a", f"{tag}b"
        self.va, self.vb = f"{tag}x", f"{tag}y"

    def __enter__(self):
        sh("ip", "netns", "add", self.a)
        sh("ip", "netns", "add", self.b)
        sh("ip", "link", "add", self.va, "type", "veth", "peer", "name", self.vb)
        sh("ip", "link", "set", self.va, "netns", self.a)
        sh("ip", "link", "set", self.vb, "netns", self.b)
        for ns, dev, addr in ((self.a, self.va, "10.231.0.1/24"), (self.b, self.vb, "10.231.0.2/24")):
            sh("ip", "-n", ns, "addr", "add", addr, "dev", dev)
            sh("ip", "-n", ns, "link", "set", dev, "up")
            sh("ip", "-n", ns, "link", "set", "lo", "up")  # without lo nothing matches (PLATFORM-NOTES)
        return self

    def __exit__(self, *exc):
        for ns in (self.a, self.b):
            subprocess.run(["ip", "netns", "del", ns], capture_output=True, timeout=30)


def run_pair(hosts, tmp, label, probe_profile, audit_profile):
    out = os.path.join(tmp, f"audit-{label}.json")
    env_a = dict(os.environ, VISFORM_DDS_PROFILE=probe_profile)
    env_b = dict(os.environ, VISFORM_DDS_PROFILE=audit_profile)
    audit = subprocess.Popen(["ip", "netns", "exec", hosts.b, AUDIT, "--out", out, "--duration", "6"],
                             env=env_b, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    probe = subprocess.Popen(["ip", "netns", "exec", hosts.a, PROBE, "--name", "robot1/remote", "--partition",
                              "robot1", "--write", "rt/robot1/observations", "--duration", "5"],
                             env=env_a, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        alog, _ = audit.communicate(timeout=40)
        plog, _ = probe.communicate(timeout=40)
    finally:
        for p in (audit, probe):
            if p.poll() is None:
                p.kill()
                p.wait()
    print(f"--- {label}\naudit: {alog.strip()}\nprobe: {plog.strip()} (exit codes: audit {audit.returncode}, "
          f"probe {probe.returncode})")
    with open(out) as f:
        # Both ran their whole time (the probe's exit code), or "not seen" proves nothing.
        return {p["name"] for p in json.load(f)["participants"]}, audit.returncode == 0 and probe.returncode == 0


def main():
    print(f"DDS domain {domain_spread.apply()}")
    if os.geteuid() != 0 or subprocess.run(["ip", "netns", "list"], capture_output=True).returncode != 0:
        return skip("needs root and ip netns")
    failures = []
    with tempfile.TemporaryDirectory() as tmp, Hosts() as hosts:
        seen, ran = run_pair(hosts, tmp, "udp_only", UDP_ONLY, UDP_ONLY)
        ok = ran and "robot1/remote" in seen
        print(("ok   " if ok else "FAIL ") + f"udp_only.xml: host B's audit sees host A's participant ({sorted(seen)})")
        if not ok:
            failures.append("udp_only")
        local = os.path.join(tmp, "localhost_udp.xml")
        with open(local, "w") as f:
            f.write(LOCALHOST_UDP_ONLY)
        seen, ran = run_pair(hosts, tmp, "localhost", local, UDP_ONLY)
        ok = ran and "robot1/remote" not in seen
        print(("ok   " if ok else "FAIL ") + f"localhost-only UDP never reaches host B ({sorted(seen)}; "
              f"the probe and the audit ran to their end: {ran})")
        if not ok:
            failures.append("localhost")
    print("PASSED" if not failures else f"FAILED: {failures}")
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main())
