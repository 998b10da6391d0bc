#!/usr/bin/env python3
"""Bad credentials beside a secure swarm (secure_trio.yaml): permissions
re-signed by a self-made CA (robot2/controller's real certificate, the
world's grant), a complete identity from a foreign CA (as the world), an
expired certificate of the swarm's own CA (robot2/controller). Each reads
robot 1's and robot 2's odom and ground-truth-free topics for 6 s: every one
is refused (created or not, it discovers no swarm endpoint and receives 0
samples), and the audit lists the refused participants. The swarm stays done
and clean."""
import os
import sys
import tempfile

from security_helpers import (BIN, Checks, expired, foreign, not_built, resigned, rogue, rogue_result,  # noqa: E402
                              samples, secure_swarm)
from swarm_helpers import skip  # noqa: E402

check = Checks()


def main():
    missing = not_built()
    if missing:
        return skip(" / ".join(missing) + " not built")
    with tempfile.TemporaryDirectory() as tmp:
        def tries(keys_dir):
            folders = {"resigned": ("robot2/controller", resigned(keys_dir, "robot2/controller",
                                                                 os.path.join(tmp, "resigned"), BIN)),
                       "foreign": ("world", foreign(keys_dir, "world", os.path.join(tmp, "foreign"), BIN)),
                       "expired": ("robot2/controller", expired(keys_dir, "robot2/controller",
                                                               os.path.join(tmp, "expired")))}
            procs = {label: rogue("--name", name, "--security", d, "--partition", "robot1", "--partition", "robot2",
                                  "--read", "rt/robot1/odom", "--read", "rt/robot2/odom", "--duration", "6",
                                  wait=False)
                     for label, (name, d) in folders.items()}
            return {label: rogue_result(p) for label, p in procs.items()}

        results, audit = secure_swarm(tmp, check, tries)
        results = results or {}
        for label in ("resigned", "foreign", "expired"):
            r = results.get(label, {})
            check(bool(r) and r.get("endpoints_discovered") == 0 and samples(r) == 0,
                  f"{label}: refused: 0 swarm endpoints, 0 samples (participant created: "
                  f"{r.get('participant_created')}, error: {r.get('error', '-')})")
        refused = audit.get("refused", [])
        created = sum(1 for r in results.values() if r.get("participant_created"))
        check(len(refused) >= created, f"the audit lists the refused participants ({len(refused)} refused; "
                                       f"{created} of the three could create a participant)")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
