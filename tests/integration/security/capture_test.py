#!/usr/bin/env python3
"""No plaintext on the wire: DDS traffic between two network namespaces
(a veth pair, 10.233.0.1/24 and .2, UDPv4 only: shared memory would cross
namespaces unseen), captured in host B with an AF_PACKET socket.

In host A a participant with the world's identity writes robot 2's camera
image (bytes of a known marker) and one with robot2/controller's identity
writes robot 2's cmd_vel (a known double); in host B robot2/vision's and the
world's identities read them. Three runs, each asserting what it captured:
  plain    the marker and the double are on the wire; no secure submessage
  sign     every sample travels in an RTPS message with SRTPS_PREFIX (signed), readable
  encrypt  secure submessages, and neither the marker nor the double anywhere
and in each run the readers receive samples (the capture is not of silence).
Needs root (ip netns); skipped without it (exit 77; under CI=true a failure).
"""
import os
import struct
import subprocess
import sys
import tempfile

from security_helpers import BIN, TRIO, Checks, keys, not_built, rogue_result, samples  # noqa: E402
from security_helpers import ROGUE  # noqa: E402
from swarm_helpers import skip  # noqa: E402

check = Checks()
MARKER = b"VISFORM-ROGUE-MARKER-"
TWIST = struct.pack("<d", 1234.5678125)
SRTPS_PREFIX, SEC_PREFIX, SEC_BODY = 0x33, 0x31, 0x30
ADDR_A, ADDR_B = "10.233.0.1", "10.233.0.2"

PROFILE = f"""<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <transport_descriptors><transport_descriptor>
    <transport_id>veth_udp</transport_id><type>UDPv4</type>
    <interfaceWhiteList><address>{ADDR_A}</address><address>{ADDR_B}</address></interfaceWhiteList>
  </transport_descriptor></transport_descriptors>
  <participant profile_name="rogue"><rtps>
    <userTransports><transport_id>veth_udp</transport_id></userTransports>
    <useBuiltinTransports>false</useBuiltinTransports>
    <builtin>
      <metatrafficUnicastLocatorList><locator><udpv4><address>0.0.0.0</address></udpv4></locator></metatrafficUnicastLocatorList>
      <initialPeersList>
        <locator><udpv4><address>{ADDR_A}</address></udpv4></locator>
        <locator><udpv4><address>{ADDR_B}</address></udpv4></locator>
      </initialPeersList>
    </builtin>
  </rtps></participant>
</profiles></dds>
"""

# Runs inside host B: every frame on the veth for `seconds`, length-prefixed.
CAPTURE = r"""
import socket, struct, sys, time
s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(0x0003))
s.bind((sys.argv[1], 0)); s.settimeout(0.2)
end = time.monotonic() + float(sys.argv[3])
with open(sys.argv[2], "wb") as f:
    print("capturing", flush=True)
    while time.monotonic() < end:
        try:
            b = s.recv(65535)
        except socket.timeout:
            continue
        f.write(struct.pack("<I", len(b)) + b)
"""


def sh(*cmd):
    subprocess.run(list(cmd), check=True, capture_output=True, timeout=30)


class Hosts:
    def __init__(self):
        tag = f"vs{os.getpid() % 100000}"
        self.a, self.b, self.va, self.vb = f"{tag}a", f"{tag}b", f"{tag}x", f"{tag}y"

    def __enter__(self):
        try:
            sh("ip", "netns", "add", self.a)
            sh("ip", "netns", "add", self.b)
            sh("ip", "link", "add", self.va, "type", "veth", "peer", "name", self.vb)
            sh("ip", "link", "set", self.va, "netns", self.a)
            sh("ip", "link", "set", self.vb, "netns", self.b)
            for ns, dev, addr in ((self.a, self.va, ADDR_A), (self.b, self.vb, ADDR_B)):
                sh("ip", "-n", ns, "addr", "add", addr + "/24", "dev", dev)
                sh("ip", "-n", ns, "link", "set", dev, "up")
                sh("ip", "-n", ns, "link", "set", "lo", "up")
        except BaseException:
            self.__exit__()
            raise
        return self

    def __exit__(self, *exc):
        for ns in (self.a, self.b):  # deleting a namespace deletes its end of the veth, and so the pair
            subprocess.run(["ip", "netns", "del", ns], capture_output=True, timeout=30)


def frames(path):
    with open(path, "rb") as f:
        data = f.read()
    i = 0
    while i + 4 <= len(data):
        (n,) = struct.unpack_from("<I", data, i)
        yield data[i + 4:i + 4 + n]
        i += 4 + n


def submessage_ids(udp_payload):
    """Submessage ids of one RTPS message (empty if it is not RTPS or is a fragment's tail)."""
    if udp_payload[:4] != b"RTPS":
        return []
    ids, i = [], 20
    while i + 4 <= len(udp_payload):
        sid, flags = udp_payload[i], udp_payload[i + 1]
        (length,) = struct.unpack_from("<H" if flags & 1 else ">H", udp_payload, i + 2)
        ids.append(sid)
        if length == 0:
            break
        i += 4 + length
    return ids


def analyse(path):
    # unprotected: RTPS messages without a secure submessage that carry a sample's bytes
    found = {"frames": 0, "rtps": 0, "secure": 0, "marker": 0, "twist": 0, "unprotected_samples": 0}
    for fr in frames(path):
        found["frames"] += 1
        if len(fr) < 34 or fr[12:14] != b"\x08\x00":
            continue
        ihl = (fr[14] & 0x0F) * 4
        ip = fr[14:]
        found["marker"] += MARKER in fr
        found["twist"] += TWIST in fr
        frag_offset = struct.unpack_from(">H", ip, 6)[0] & 0x1FFF
        if ip[9] != 17 or frag_offset != 0:
            continue
        ids = submessage_ids(ip[ihl + 8:])
        if ids:
            secure = any(s in (SRTPS_PREFIX, SEC_PREFIX, SEC_BODY) for s in ids)
            found["rtps"] += 1
            found["secure"] += secure
            found["unprotected_samples"] += not secure and (MARKER in fr or TWIST in fr)
    return found


def run(hosts, tmp, label, keys_dir):
    profile = os.path.join(tmp, "veth.xml")
    with open(profile, "w") as f:
        f.write(PROFILE)
    pcap = os.path.join(tmp, f"{label}.frames")
    cap = subprocess.Popen(["ip", "netns", "exec", hosts.b, sys.executable, "-c", CAPTURE, hosts.vb, pcap, "9"],
                           stdout=subprocess.PIPE, text=True)
    cap.stdout.readline()  # "capturing"

    def start(ns, name, *args):
        sec = ["--security", os.path.join(keys_dir, name)] if keys_dir else []
        cmd = ["ip", "netns", "exec", ns, ROGUE, "--name", name, "--profile", profile, "--partition", "robot2",
               "--duration", "7", "--rate", "20"] + sec + list(args)
        return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    procs = [start(hosts.a, "world", "--write", "rt/robot2/camera/image_raw"),
             start(hosts.a, "robot2/controller", "--write", "rt/robot2/cmd_vel"),
             start(hosts.b, "robot2/vision", "--read", "rt/robot2/camera/image_raw"),
             start(hosts.b, "world", "--read", "rt/robot2/cmd_vel")]
    results = [rogue_result(p) for p in procs]
    cap.wait(timeout=30)
    got = analyse(pcap)
    print(f"--- {label}: captured {got}")
    return got, samples(results[2]), samples(results[3])


def main():
    missing = not_built()
    if missing:
        return skip(" / ".join(missing) + " not built")
    if os.geteuid() != 0 or subprocess.run(["ip", "netns", "list"], capture_output=True).returncode != 0:
        return skip("needs root and ip netns")
    with tempfile.TemporaryDirectory() as tmp, Hosts() as hosts:
        sign = keys(TRIO, os.path.join(tmp, "keys-sign"), "sign")
        enc = keys(TRIO, os.path.join(tmp, "keys-encrypt"), "encrypt")
        got, images, twists = run(hosts, tmp, "plain", None)
        check(images > 0 and twists > 0, f"plain: the readers in host B receive ({images} images, {twists} twists)")
        check(got["marker"] > 0 and got["twist"] > 0 and got["secure"] == 0 and got["unprotected_samples"] > 0,
              f"plain: the marker ({got['marker']} frames) and the twist ({got['twist']}) are on the wire, "
              f"no secure submessage")
        got, images, twists = run(hosts, tmp, "sign", sign)
        check(images > 0 and twists > 0, f"sign: the readers receive ({images} images, {twists} twists)")
        check(got["secure"] > 0 and got["unprotected_samples"] == 0,
              f"sign: every sample travels in a protected message ({got['secure']} of {got['rtps']} RTPS "
              f"messages with SRTPS_PREFIX, the rest discovery announcements and handshakes; "
              f"{got['unprotected_samples']} samples unprotected); signed, not hidden (marker in {got['marker']} frames)")
        got, images, twists = run(hosts, tmp, "encrypt", enc)
        check(images > 0 and twists > 0, f"encrypt: the readers receive ({images} images, {twists} twists)")
        check(got["secure"] > 0 and got["marker"] == 0 and got["twist"] == 0,
              f"encrypt: {got['secure']} of {got['rtps']} RTPS messages protected, the marker in "
              f"{got['marker']} and the twist in {got['twist']} of {got['frames']} frames")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
