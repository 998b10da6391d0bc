#!/usr/bin/env python3
"""A participant holding robot 1's vision identity (its real certificate,
key and permissions) beside a secure swarm (secure_trio.yaml): the
permissions deny it everything outside robot1/vision's grant, at creation:
a reader of rt/robot2/camera/image_raw, a writer of rt/robot2/cmd_vel, its own
camera in partition robot2, robot 1's odom (the controller's topic), a writer
of robot 1's cmd_vel. What the grant allows it gets: rt/clock in partition
robot1, with samples. The swarm stays done and clean."""
import os
import sys
import tempfile

from security_helpers import Checks, not_built, rogue, rogue_result, secure_swarm  # noqa: E402
from swarm_helpers import skip  # noqa: E402

check = Checks()


def tries(keys_dir):
    ident = ["--name", "robot1/vision", "--security", os.path.join(keys_dir, "robot1", "vision"), "--duration", "6"]
    other = rogue(*ident, "--partition", "robot2", "--read", "rt/robot2/camera/image_raw", "--write",
                  "rt/robot2/cmd_vel", "--read", "rt/robot1/camera/image_raw", wait=False)
    own = rogue(*ident, "--partition", "robot1", "--read", "rt/robot1/odom", "--write", "rt/robot1/cmd_vel",
                "--read", "rt/clock", wait=False)
    return rogue_result(other), rogue_result(own)


def created(result, topic, kind="readers"):
    return [e["created"] for e in result.get(kind, []) if e["topic"] == topic]


def main():
    missing = not_built()
    if missing:
        return skip(" / ".join(missing) + " not built")
    with tempfile.TemporaryDirectory() as tmp:
        (other, own), _ = secure_swarm(tmp, check, tries)
        check(other.get("participant_created") is True and own.get("participant_created") is True,
              "robot1/vision's identity authenticates (its participants exist)")
        check(created(other, "rt/robot2/camera/image_raw") == [False], "reader of rt/robot2/camera/image_raw: denied")
        check(created(other, "rt/robot2/cmd_vel", "writers") == [False], "writer of rt/robot2/cmd_vel: denied")
        check(created(other, "rt/robot1/camera/image_raw") == [False],
              "its own camera in partition robot2: denied (the grant names partition robot1)")
        check(created(own, "rt/robot1/odom") == [False], "reader of rt/robot1/odom (the controller's): denied")
        check(created(own, "rt/robot1/cmd_vel", "writers") == [False], "writer of rt/robot1/cmd_vel: denied")
        clock = [e for e in own.get("readers", []) if e["topic"] == "rt/clock"]
        check(bool(clock) and clock[0]["created"] and clock[0]["samples"] > 0,
              f"allowed by its grant: rt/clock in partition robot1 ({clock[0]['samples'] if clock else 0} samples)")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
