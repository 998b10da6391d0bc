#!/usr/bin/env python3
"""A secure writer survives frames of every size around one RTPS fragment: the
world's identity sends robot 2's camera frames of 64000..66000 bytes (every 4th
size) to robot 2's vision identity, with sign and with encrypt keys. Those just
longer than a fragment end in a short last fragment that Fast DDS 2.9.1 packs
behind the full one; libs/dds/src/rtps_room.cpp keeps room for the RTPS
protection there. Asserts: with the room, the writer ends 0 having written every
frame and the reader receives nearly all (best effort); without it
(VISFORM_RTPS_ROOM=0, the control) the writer aborts on Fast DDS's statistics
submessage assert, so this test fails if the room stops working."""
import json
import os
import subprocess
import sys
import tempfile

from security_helpers import BIN, SRC, Checks, keys  # noqa: E402
from swarm_helpers import skip  # noqa: E402

check = Checks()
DEMO = os.path.join(SRC, "deploy", "scenarios", "demo.yaml")
PROBE = os.path.join(BIN, "tests", "visform-room-probe")
SIZES = range(64000, 66001, 4)
ASSERT = "add_statistics_submessage"


def last_json(text):
    for line in reversed(text.strip().splitlines()):
        try:
            return json.loads(line)
        except ValueError:
            continue
    return {}


def probe(k, room):
    env = dict(os.environ)
    if not room:
        env["VISFORM_RTPS_ROOM"] = "0"
    common = ["--robot", "2", "--timeout", "60"]
    reader = subprocess.Popen([PROBE, "--role", "reader", "--name", "robot2/vision",
                               "--security", os.path.join(k, "robot2", "vision")] + common,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    writer = subprocess.run([PROBE, "--role", "writer", "--name", "world", "--security", os.path.join(k, "world"),
                             "--from", str(SIZES.start), "--to", str(SIZES.stop - 1), "--step", str(SIZES.step)]
                            + common, capture_output=True, text=True, env=env, timeout=120)
    try:
        r_out, r_err = reader.communicate(timeout=90)
    except subprocess.TimeoutExpired:
        reader.kill()
        r_out, r_err = reader.communicate()
    w, r = last_json(writer.stdout), last_json(r_out)
    print(f"room {'on' if room else 'off'}: writer exit {writer.returncode} {w}; reader {r}")
    if writer.returncode != 0:
        print(writer.stderr.strip()[-600:])
    return writer.returncode, writer.stderr, w, r


def main():
    if not os.access(PROBE, os.X_OK):
        return skip("tests/visform-room-probe not built")
    with tempfile.TemporaryDirectory() as tmp:
        for protection in ("sign", "encrypt"):
            k = keys(DEMO, os.path.join(tmp, protection), protection)
            rc, _, w, r = probe(k, room=True)
            check(rc == 0 and w.get("room") is True and w.get("written") == len(SIZES),
                  f"{protection}, room on: the writer wrote all {len(SIZES)} frames and ended 0 "
                  f"(exit {rc}, written {w.get('written')}, room {w.get('room')})")
            check(r.get("received", 0) >= 0.9 * len(SIZES) and r.get("largest") == SIZES[-1],
                  f"{protection}, room on: the reader received {r.get('received')} frames, up to "
                  f"{r.get('largest')} bytes")
            rc, err, w, r = probe(k, room=False)
            check(rc == -6 and ASSERT in err,
                  f"{protection}, room off (control): the writer aborted on Fast DDS's statistics assert "
                  f"(exit {rc}) after the reader had frames up to {r.get('largest')} bytes")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
