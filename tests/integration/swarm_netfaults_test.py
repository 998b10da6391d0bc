#!/usr/bin/env python3
"""Network faults on the namespace testbed (issue 16, part 3): the demo in
realtime, the world and audit on h1 and one robot per host (h2..h4), every
robot's link losing 2 % of its packets (nftables) and the world holding
commands 20 ms +- 5 ms (swarm up --delay 20:5).

1. A 1 s partition of robot 3's host (shorter than world.command_timeout,
   2 s) at t = 6 s, 20 s run: no robot declared dead; both followers settle
   (a second attempt if not: realtime on a shared machine); each
   follower's frames mostly answered (frame loss < 35 %) at a measured packet
   loss of 1-3.5 %; latency p50 >= the 20 ms delay.
2. A 4 s partition of robot 3's host at t = 5 s: robot 3 declared dead once
   (and no other robot), revived after the heal, back in its band after it
   and to the end (a second attempt if not: that depends on where the leader
   drove meanwhile and on the machine's load); robot 2 never declared dead.
   (Robot 3 follows inside the leader's circle; robot 2, outside, needs 1.43
   of its 1.6 m/s to keep its place and closes a gap slowly if at all:
   docs/multihost.md.)
The lab is removed however the test ends (a reaper as well). Needs root,
ip netns and nft; skipped without (exit 77; under CI=true a failure).
"""
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from lab_helpers import BIN, SRC, SWARM, namespace_lab, netlab, ready  # noqa: E402
from swarm_helpers import Checks  # noqa: E402
# deploy/lib is on the path once lab_helpers is imported.
from visform_swarm import netrun  # noqa: E402

check = Checks()
ROBOT_HOSTS = {2: "h3", 3: "h4"}


def run(tmp, lab, label, duration, partition_at, partition_s, robot):
    name = lab["lab"]
    hosts = os.path.join(tmp, "hosts.yaml")
    with open(hosts, "w") as f:
        f.write(netlab.hosts_yaml(lab) + "placement:\n  world: h1\n  audit: h1\n  \"robot1/*\": h2\n"
                "  \"robot2/*\": h3\n  \"robot3/*\": h4\n")
    scen = os.path.join(tmp, f"{label}.yaml")
    with open(os.path.join(SRC, "deploy", "scenarios", "demo.yaml")) as f:
        text = f.read().replace("duration: 20", f"duration: {duration:g}")
    with open(scen, "w") as f:
        f.write(text)
    for h in ("h2", "h3", "h4"):
        netlab.clear(name, h)
        netlab.loss(name, h, 2.0)
    out = os.path.join(tmp, label)
    before = netrun.snapshot(name, list(ROBOT_HOSTS.values()))
    sched = netrun.SimTimeSchedule(out)
    host = ROBOT_HOSTS[robot]
    sched.at(partition_at, lambda: netlab.partition(name, host), lambda: netlab.heal(name, host),
             hold=partition_s, label="partition")
    env = dict(os.environ, VISFORM_SWARM_STATE=os.path.join(tmp, f"{label}.state"))
    t0 = time.monotonic()
    sched.start()
    try:
        r = subprocess.run([SWARM, "up", scen, "--build", BIN, "--out", out, "--mode", "realtime", "--no-plots",
                            "--hosts", hosts, "--delay", "20:5", "--timeout", str(int(duration + 40))],
                           capture_output=True, text=True, env=env, timeout=duration + 80)
    finally:
        sched.stop()
    print(f"--- {label} ({time.monotonic() - t0:.1f} s, exit {r.returncode})\n" + r.stdout[-1200:] + r.stderr[-1200:])
    links = netrun.link_report(out, name, ROBOT_HOSTS, before)
    for k, x in links.items():
        print(f"robot {k}: latency p50 {x['lat_p50_ms']} p99 {x['lat_p99_ms']} ms ({x['lat_samples']} frames), "
              f"packet loss {x['packet_loss']}, frames drawn {x['frames_drawn']} answered {x['frames_answered']} "
              f"(frame loss {x['frame_loss']})")
    heal = next((e["sim_t"] for e in sched.log if e["what"] == "end"), None)
    print(f"faults: {sched.log}")
    return r.returncode, out, links, netrun.errors(out), netrun.world_events(out), heal


def part_short(tmp, lab, attempt=1):
    rc, out, links, err, events, heal = run(tmp, lab, f"short{attempt}", 20.0, 6.0, 1.0, 3)
    settled = {k: netrun.settled_from(err.get(k, []), 0.0) for k in ROBOT_HOSTS}
    if None in settled.values() and attempt == 1:
        # realtime on a shared machine: under other jobs' load the followers settle late at times
        print(f"a follower did not settle ({settled}): a second attempt")
        return part_short(tmp, lab, 2)
    check(rc == 0, f"realtime demo with 2 % loss, 20+-5 ms delay and a 1 s partition ends cleanly (exit {rc})")
    check(heal is not None, f"robot 3's host was partitioned and healed ({heal})")
    dead = [e for e in events if e[1] == "dead"]
    check(not dead, f"a 1 s partition (< command_timeout 2 s) declares no robot dead ({dead})")
    s3 = err.get(3, [])
    # (not asserted: back in its band by the end; the 0.5 s cmd_vel watchdog stops it for the
    # rest of the partition and it catches up in 5-8 s: docs/multihost.md)
    print(f"robot 3 back in its band after the heal from {netrun.settled_from(s3, heal or 0.0)}")
    for k in ROBOT_HOSTS:
        # (robot 2, outside the leader's circle near its vmax, settles late or loses ground on
        # a loaded machine at times: docs/multihost.md; its band at the end is not asserted)
        check(settled[k] is not None, f"robot {k} settles (from {settled[k]}; attempt {attempt})")
        x = links.get(k, {})
        pl, fl = x.get("packet_loss"), x.get("frame_loss")
        check(pl is not None and 0.01 <= pl <= 0.035, f"robot {k}'s link lost {pl} of its packets (2 % set)")
        check(fl is not None and fl < 0.35, f"robot {k}'s vision answered most frames (frame loss {fl})")
        p50 = x.get("lat_p50_ms")
        check(p50 is not None and 20.0 <= p50 <= 80.0 and x.get("lat_p99_ms") is not None,
              f"robot {k}'s camera-to-command latency p50 {p50} ms (>= the 20 ms delay), p99 {x.get('lat_p99_ms')}")


def part_long(tmp, lab, attempt=1):
    rc, out, links, err, events, heal = run(tmp, lab, f"long{attempt}", 24.0, 5.0, 4.0, 3)
    s = err.get(3, [])
    back = netrun.settled_from(s, heal) if heal is not None else None
    resettled = back is not None and netrun.in_band_at_end(s)
    if not resettled and attempt == 1:
        # Re-settling after 4 s depends on where the leader drove meanwhile and on the load of the
        # machine (5 of 6 bench runs re-settled within the run: docs/multihost.md): once more.
        print("robot 3 did not re-settle within the run: a second attempt")
        return part_long(tmp, lab, 2)
    check(rc == 0, f"realtime demo with a 4 s partition ends cleanly (exit {rc})")
    dead = [e for e in events if e[1] == "dead"]
    revived = [e for e in events if e[1] == "revived"]
    check(len(dead) == 1 and dead[0][2] == [3] and 5.0 < dead[0][0] < 9.5,
          f"a 4 s partition declares robot 3, and only it, dead once, during the partition ({dead})")
    check(len(revived) == 1 and revived[0][2] == [3] and heal is not None and revived[0][0] >= heal - 0.2,
          f"robot 3 revived after the heal at {heal} ({revived})")
    check(resettled, f"robot 3 re-settles after the heal ({None if back is None else round(back - heal, 2)} s "
          f"after it) and is in its band at the end (attempt {attempt})")
    check(not [e for e in events if 2 in e[2]], "robot 2, not partitioned, never declared dead")


def main():
    rc, _ = ready()
    if rc is not None:
        return rc
    with namespace_lab("vfn", 4, check) as lab:
        with tempfile.TemporaryDirectory(prefix="visform-netfaults-") as tmp:
            part_short(tmp, lab)
            part_long(tmp, lab)
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
