#!/usr/bin/env python3
"""deploy/swarm keys and the checks of `up --secure` (no DDS traffic: every
bad folder is refused before anything starts).

* keys for secure_trio.yaml: one folder per process (audit, world, each
  controller and vision), every permissions document signed by the
  permissions CA and generated from the access grant: robot1/vision may
  subscribe its own camera topics only and publish its observations, pan_cmd
  and status, in partition robot1 only.
* up --secure with a missing file, an expired certificate, a certificate of a
  foreign CA, permissions re-signed by a self-made CA, a key of another
  process: exit 2, one line naming the bad file, no process started.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

from security_helpers import (BIN, SWARM, TRIO, Checks, expired, foreign, keys, not_built,  # noqa: E402
                              resigned, security)
from swarm_helpers import skip  # noqa: E402

check = Checks()


def up_refused(label, scenario, keys_dir, bad_file, tmp):
    out = os.path.join(tmp, "run-" + label)
    r = subprocess.run([SWARM, "up", scenario, "--build", BIN, "--out", out, "--secure", keys_dir, "--no-plots"],
                       capture_output=True, text=True, timeout=120,
                       env=dict(os.environ, VISFORM_SWARM_STATE=out + ".state"))
    err = r.stderr.strip()
    print(f"--- {label}: exit {r.returncode}: {err}")
    check(r.returncode == 2, f"{label}: exit code 2 ({r.returncode})")
    check(bad_file in err and len(err.splitlines()) == 1, f"{label}: one line naming {os.path.relpath(bad_file, tmp)}")
    check(not os.path.exists(os.path.join(out, "logs")), f"{label}: nothing started (no run folder logs)")


def main():
    missing = not_built()
    if missing:
        return skip(" / ".join(missing) + " not built")
    with tempfile.TemporaryDirectory() as tmp:
        good = keys(TRIO, os.path.join(tmp, "keys"))
        with open(os.path.join(good, "keys.json")) as f:
            names = json.load(f)["participants"]
        want = ["audit", "robot3/controller", "robot1/vision", "robot1/controller", "robot2/vision",
                "robot2/controller", "world"]
        check(sorted(names) == sorted(want), f"keys.json names every process: {names}")
        for n in want:
            d = os.path.join(good, n)
            check(all(os.path.isfile(os.path.join(d, f)) for f in security.PROCESS_FILES), f"{n}: all six files")
        perm = security.signed_content(os.path.join(good, "robot1", "vision", "permissions.p7s"),
                                       os.path.join(good, "ca", "permissions_ca.pem"), "permissions")
        pub = re.search(r"<publish>(.*?)</publish>", perm, re.S).group(1)
        sub = re.search(r"<subscribe>(.*?)</subscribe>", perm, re.S).group(1)
        topics = lambda s: re.findall(r"<topic>(.*?)</topic>", s)  # noqa: E731
        parts = lambda s: re.findall(r"<partition>(.*?)</partition>", s)  # noqa: E731
        check(sorted(topics(sub)) == sorted(["rt/robot1/camera/image_raw", "rt/robot1/camera/camera_info",
                                             "rt/robot1/camera/pan", "rt/clock"]),
              f"robot1/vision subscribes its camera and the clock only: {topics(sub)}")
        check(sorted(topics(pub)) == sorted(["rt/robot1/observations", "rt/robot1/camera/pan_cmd",
                                             "rt/robot1/status"]),
              f"robot1/vision publishes observations, pan_cmd, status: {topics(pub)}")
        check(parts(pub) == ["robot1"] and parts(sub) == ["robot1"], "in partition robot1 only")
        subj = security.subject(os.path.join(good, "robot1", "vision", "cert.pem"))
        check("<default>DENY</default>" in perm and f"<subject_name>{subj}</subject_name>" in perm
              and "CN=robot1/vision" in subj, f"default DENY, grant for the certificate's subject {subj}")
        gov = open(os.path.join(good, "ca", "governance.xml")).read()
        check("<allow_unauthenticated_participants>false<" in gov and "<enable_join_access_control>true<" in gov
              and "<rtps_protection_kind>SIGN<" in gov, "governance: no unauthenticated, join control, RTPS SIGN")

        def variant(label, damage):
            d = os.path.join(tmp, label)
            shutil.copytree(good, d)
            return d, damage(d)

        def rm(d):
            f = os.path.join(d, "robot2", "vision", "key.pem")
            os.remove(f)
            return f

        def exp(d):
            shutil.rmtree(os.path.join(d, "robot2", "controller"))
            expired(good, "robot2/controller", os.path.join(d, "robot2", "controller"))
            return os.path.join(d, "robot2", "controller", "cert.pem")

        def alien(d):
            shutil.rmtree(os.path.join(d, "world"))
            foreign(good, "world", os.path.join(d, "world"), BIN)
            return os.path.join(d, "world", "identity_ca.pem")

        def alien_cert(d):  # the swarm's CA files, a certificate of another CA
            f = os.path.join(tmp, "f2")
            foreign(good, "world", f, BIN)
            for n in ("cert.pem", "key.pem"):
                shutil.copyfile(os.path.join(f, n), os.path.join(d, "world", n))
            return os.path.join(d, "world", "cert.pem")

        def resign(d):
            shutil.rmtree(os.path.join(d, "robot1", "vision"))
            resigned(good, "robot1/vision", os.path.join(d, "robot1", "vision"), BIN)
            return os.path.join(d, "robot1", "vision", "permissions_ca.pem")

        def resign_only(d):  # the swarm's CA file kept, permissions signed by another CA
            f = os.path.join(tmp, "r2")
            resigned(good, "robot1/vision", f, BIN)
            shutil.copyfile(os.path.join(f, "permissions.p7s"), os.path.join(d, "robot1", "vision", "permissions.p7s"))
            return os.path.join(d, "robot1", "vision", "permissions.p7s")

        def swapped_key(d):
            shutil.copyfile(os.path.join(d, "world", "key.pem"), os.path.join(d, "audit", "key.pem"))
            return os.path.join(d, "audit", "key.pem")

        for label, damage in (("missing", rm), ("expired", exp), ("foreign_ca", alien), ("foreign_cert", alien_cert),
                              ("resigned_ca", resign), ("resigned", resign_only), ("wrong_key", swapped_key)):
            d, bad = variant(label, damage)
            up_refused(label, TRIO, d, bad, tmp)
        # keys refuses a folder in use and a scenario it cannot read
        r = subprocess.run([SWARM, "keys", TRIO, "--out", good, "--build", BIN], capture_output=True, text=True)
        check(r.returncode == 2 and "--out" in r.stderr, f"keys into a non-empty folder: exit 2 ({r.stderr.strip()})")
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
