#!/usr/bin/env python3
"""A participant with no credentials beside a secure swarm (secure_trio.yaml,
oracle, realtime): for 10 s it reads robot 2's odom, observations and
cmd_vel and tries to write its cmd_vel. It discovers no endpoint of the
swarm and receives 0 samples; the audit reports it refused; the swarm runs
undisturbed (done, audit clean, every follower settled). Control, at the same
time: a participant with robot2/controller's identity reads robot 2's odom
and receives samples (so 0 is the security's doing, not an idle swarm)."""
import os
import sys
import tempfile

from security_helpers import Checks, ROGUE, not_built, rogue, rogue_result, samples, secure_swarm  # noqa: E402
from swarm_helpers import skip  # noqa: E402

check = Checks()


def tries(keys_dir):
    bare = rogue("--name", "rogue", "--partition", "robot2", "--read", "rt/robot2/odom", "--read",
                 "rt/robot2/observations", "--read", "rt/robot2/cmd_vel", "--write", "rt/robot2/cmd_vel",
                 "--duration", "10", wait=False)
    good = rogue("--name", "robot2/controller", "--security", os.path.join(keys_dir, "robot2", "controller"),
                 "--partition", "robot2", "--read", "rt/robot2/odom", "--duration", "8", wait=False)
    return rogue_result(bare), rogue_result(good)


def main():
    missing = not_built()
    if missing:
        return skip(" / ".join(missing) + " not built")
    with tempfile.TemporaryDirectory() as tmp:
        (bare, good), audit = secure_swarm(tmp, check, tries)
        check(bare.get("participant_created") is True, "the rogue's participant exists (no credentials needed to try)")
        check(bare.get("endpoints_discovered") == 0,
              f"it discovers no swarm endpoint ({bare.get('endpoints_discovered')}; participants it saw: "
              f"{bare.get('participants_discovered')})")
        check(samples(bare) == 0 and all(w["matched_max"] == 0 for w in bare.get("writers", [])),
              f"it receives 0 samples in 10 s ({samples(bare)}) and its cmd_vel writer matches no one")
        check(samples(good) > 0, f"control: robot2/controller's identity receives robot 2's odom ({samples(good)} samples)")
        refused = audit.get("refused", [])
        check(len(refused) >= 1, f"the audit reports refused participants: {refused}")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
