#!/usr/bin/env python3
"""deploy/swarm with stand-in world and services (the real audit and real DDS
participants, a fake world): a normal run, `swarm status` and `swarm kill`
during a run, a kill -9 of the world, Ctrl-C, SIGKILL escalation for a
process that ignores SIGTERM, a run cut short by --timeout (with --state
after the command), `swarm down`, and bad usage. Every step is bounded
(waits poll for what they wait for); no process may outlive its run.
"""
import json
import mmap
import os
import signal
import stat
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import domain_spread  # noqa: E402
from swarm_helpers import Checks, wait_for  # noqa: E402

SRC = os.environ.get("VISFORM_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BIN = os.environ.get("VISFORM_BINARY_DIR", os.path.join(SRC, "build"))
SWARM = os.path.join(SRC, "deploy", "swarm")
SCENARIO = os.path.join(SRC, "deploy", "scenarios", "demo.yaml")  # robots 1, 2, 3
PROBE = os.path.join(BIN, "tests", "visform-dds-probe")

FAKE_WORLD = r'''#!/usr/bin/env python3
# Stand-in visform-world: <scenario> --out DIR ...; "runs" STANDIN_WORLD_S seconds
# of sim time at 10x, writing status.json like the real world; SIGTERM ends it.
import json, os, signal, sys, time
out = sys.argv[sys.argv.index("--out") + 1]
duration = float(os.environ.get("STANDIN_WORLD_S", "2"))
stop = []
signal.signal(signal.SIGTERM, lambda *a: stop.append(1))
def status(state, t):
    with open(os.path.join(out, "status.json.tmp"), "w") as f:
        dead = [int(x) for x in os.environ.get("STANDIN_DEAD", "").split(",") if x]
        json.dump({"state": state, "t": t, "duration": duration, "rtf": 10.0,
                   "alive": [k for k in (1, 2, 3) if k not in dead], "dead": dead}, f)
    os.replace(os.path.join(out, "status.json.tmp"), os.path.join(out, "status.json"))
t0 = time.monotonic()
print("stand-in world", sys.argv[1:], flush=True)
while not stop and time.monotonic() - t0 < duration / 10 + 1.5:
    status("running", max(0.0, (time.monotonic() - t0 - 1.5) * 10))
    time.sleep(0.1)
status("interrupted" if stop else "done", duration)
with open(os.path.join(out, "summary.json"), "w") as f:
    json.dump({"scenario": "standin", "interrupted": bool(stop)}, f)
sys.exit(0)
'''

FAKE_SERVICE = '''#!/bin/sh
# Stand-in visform-{svc}: --robot K <scenario> [...]: a real DDS participant
# robotK/{svc} with the service's own topics, up until SIGTERM.
K="$2"
IGN=""
[ "$STANDIN_IGNORE_TERM" = "robot$K/{svc}" ] && IGN="--ignore-term"
# STANDIN_ABORT_TERM: this one crashes (SIGABRT) when told to stop
[ "$STANDIN_ABORT_TERM" = "robot$K/{svc}" ] && exec python3 -c 'import os, signal, time; signal.signal(signal.SIGTERM, lambda *a: os.abort()); time.sleep(600)'
exec {probe} --name "robot$K/{svc}" --partition "robot$K" --read "rt/robot$K/{read}" --write "rt/robot$K/{write}" --read rt/clock --duration 600 $IGN
'''

check = Checks()


def make_build(tmp):
    b = os.path.join(tmp, "build")
    os.makedirs(os.path.join(b, "bin"))
    for name in ("visform-audit", "visform-scenario-info"):
        os.symlink(os.path.join(BIN, "bin", name), os.path.join(b, "bin", name))
    files = {"visform-world": FAKE_WORLD,
             "visform-vision": FAKE_SERVICE.format(svc="vision", probe=PROBE, read="camera/image_raw",
                                                   write="observations"),
             "visform-controller": FAKE_SERVICE.format(svc="controller", probe=PROBE, read="observations",
                                                       write="cmd_vel")}
    for name, text in files.items():
        p = os.path.join(b, "bin", name)
        with open(p, "w") as f:
            f.write(text)
        os.chmod(p, os.stat(p).st_mode | stat.S_IEXEC)
    return b


class Run:
    def __init__(self, tmp, build, label, extra=(), env=None):
        self.out = os.path.join(tmp, label)
        self.state = os.path.join(tmp, f"{label}.state.json")
        self.env = dict(os.environ, VISFORM_SWARM_STATE=self.state, **(env or {}))
        self.proc = subprocess.Popen([SWARM, "up", SCENARIO, "--build", build, "--out", self.out, "--no-plots"]
                                     + list(extra), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                     env=self.env)

    def swarm(self, *args):
        return subprocess.run([SWARM] + list(args), capture_output=True, text=True, env=self.env, timeout=90)

    def wait_state(self, timeout=20):
        return wait_for(lambda: os.path.exists(self.state), timeout)

    def wait_world_running(self, timeout=30):
        """Every child started and the (stand-in) world ran past t = 0: its status.json says so."""
        def running():
            try:
                with open(os.path.join(self.out, "status.json")) as f:
                    s = json.load(f)
                return s["state"] == "running" and s["t"] > 0
            except (OSError, ValueError, KeyError):
                return False
        return wait_for(running, timeout)

    def wait_recorded(self, name, timeout=20):
        """The launcher noticed that `name` ended: processes.json has its end."""
        def recorded():
            try:
                return by_name(self.processes())[name].get("end_utc") is not None
            except (OSError, ValueError, KeyError):
                return False
        return wait_for(recorded, timeout)

    def finish(self, timeout=90):
        try:
            log, _ = self.proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            log, _ = self.proc.communicate()
            check(False, f"launcher finished within {timeout} s")
        print(log)
        self.log = log
        return self.proc.returncode

    def processes(self):
        with open(os.path.join(self.out, "processes.json")) as f:
            return json.load(f)

    def no_orphans(self, label):
        left = [p for p in self.processes()["processes"] if alive(p["pid"])]
        check(not left, f"{label}: no process outlives the run (left: {[p['name'] for p in left]})")


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as f:
        return f.read().rsplit(")", 1)[1].split()[0] != "Z"


def by_name(procs):
    return {p["name"]: p for p in procs["processes"]}


def main():
    print(f"DDS domain {domain_spread.apply()}")
    with tempfile.TemporaryDirectory() as tmp:
        build = make_build(tmp)

        # 1. A normal run. Before it starts, the launcher removes Fast DDS
        # shared-memory files that nobody has open (left by kill -9), and
        # only those: one this test holds mapped stays.
        stale = f"/dev/shm/fastrtps_port_visform_test_stale_{os.getpid()}"
        held = f"/dev/shm/fastrtps_port_visform_test_held_{os.getpid()}"
        for path in (stale, held):
            with open(path, "wb") as f:
                f.write(b"\0" * 4096)
        held_f = open(held, "r+b")
        held_map = mmap.mmap(held_f.fileno(), 4096)
        held_f.close()  # mapped, no descriptor left: still in use
        r = Run(tmp, build, "normal", env={"STANDIN_WORLD_S": "10"})
        rc = r.finish()
        check(rc == 0, f"normal run exits 0 (got {rc})")
        check(not os.path.exists(stale) and "stale Fast DDS shared-memory files" in r.log,
              "a shared-memory file nobody had open was removed, and the launcher said so")
        check(os.path.exists(held), "a shared-memory file still mapped was kept")
        held_map.close()
        for path in (stale, held):
            if os.path.exists(path):
                os.unlink(path)
        p = r.processes()
        names = sorted(by_name(p))
        # robot1 leads on its trajectory: no vision service (nothing to look at).
        services_expected = ["robot1/controller"] + [f"robot{k}/{s}" for k in (2, 3) for s in ("vision", "controller")]
        check(names == sorted(["audit", "world"] + services_expected),
              f"processes.json lists audit, world and 5 services: {names}")
        services = [x for x in p["processes"] if x["role"] == "service"]
        check(all(x["exit_code"] == 0 and x["stopped_by"] == "launcher SIGTERM" and x["end_utc"] for x in services),
              "services were stopped with SIGTERM and exited 0")
        check(by_name(p)["world"]["exit_code"] == 0 and by_name(p)["world"]["stopped_by"] is None,
              "world ended by itself with 0")
        with open(os.path.join(r.out, "audit.json")) as f:
            audit = json.load(f)
        seen = {x["name"] for x in audit["participants"]}
        check(audit["clean"] and set(services_expected) <= seen,
              f"audit.json is clean and saw every service ({sorted(seen)})")
        first_lines = {"audit.log": "visform-audit: domain", "world.log": "stand-in world"}
        first_lines.update({f"robot{n.split('/')[0][5:]}-{n.split('/')[1]}.log": f"probe {n} up"
                            for n in services_expected})
        for f, line in sorted(first_lines.items()):
            path = os.path.join(r.out, "logs", f)
            text = open(path).read() if os.path.exists(path) else ""
            check(line in text, f"logs/{f} holds its process's output ('{line}')")
        check(os.path.exists(os.path.join(r.out, "scenario.yaml")), "scenario.yaml copied into the run folder")
        check(not os.path.exists(r.state), "state file removed after the run")
        check(p["audit_clean"] is True and p["world_exit_code"] == 0, "processes.json records the outcome")
        r.no_orphans("normal")

        # 2. status and kill during a run; the others carry on.
        r = Run(tmp, build, "kill", env={"STANDIN_WORLD_S": "300"})
        check(r.wait_state() and r.wait_world_running(), "state file appears, world running")
        st = r.swarm("status")
        check(st.returncode == 0 and "robot2/controller" in st.stdout and "alive" in st.stdout,
              f"swarm status lists live processes:\n{st.stdout}{st.stderr}")
        stj = r.swarm("status", "--json")
        check(stj.returncode == 0 and json.loads(stj.stdout)["launcher_alive"], "swarm status --json")
        k = r.swarm("kill", "robot2/controller")
        check(k.returncode == 0, f"swarm kill robot2/controller: {k.stdout}{k.stderr}")
        bad = r.swarm("kill", "robot9/vision")
        check(bad.returncode == 2 and "robot9/vision" in bad.stderr, f"kill of an unknown process is exit 2: {bad.stderr}")
        check(r.wait_recorded("robot2/controller"), "the launcher recorded robot2/controller's end")
        check(r.proc.poll() is None, "launcher still running after one service was killed")
        world_kill = r.swarm("kill", "world")
        check(world_kill.returncode == 0, "swarm kill world")
        rc = r.finish(timeout=60)
        check(rc == 1, f"a killed world fails the run: exit 1 (got {rc})")
        procs = by_name(r.processes())
        check(procs["robot2/controller"]["signal"] == "SIGKILL" and procs["robot2/controller"]["stopped_by"] == "swarm kill",
              f"processes.json records the kill: {procs['robot2/controller']}")
        check(procs["world"]["signal"] == "SIGKILL", "world recorded as SIGKILLed")
        check(procs["robot3/vision"]["exit_code"] == 0, "other services stopped cleanly after the world died")
        r.no_orphans("kill")

        # 3. Ctrl-C (SIGINT to the launcher) ends every process cleanly.
        r = Run(tmp, build, "sigint", env={"STANDIN_WORLD_S": "300"})
        check(r.wait_state() and r.wait_world_running(), "state file appears, world running")
        t0 = time.monotonic()
        r.proc.send_signal(signal.SIGINT)
        rc = r.finish(timeout=60)
        check(rc == 130, f"interrupted run exits 130 (got {rc})")
        check(time.monotonic() - t0 < 15, "stops within the grace period")
        procs = by_name(r.processes())
        check(all(x["exit_code"] == 0 for x in procs.values()), "every process exited 0 after SIGTERM")
        with open(os.path.join(r.out, "status.json")) as f:
            check(json.load(f)["state"] == "interrupted", "world was told to stop (status interrupted)")
        r.no_orphans("sigint")

        # 4. A process that ignores SIGTERM gets SIGKILL after --grace.
        r = Run(tmp, build, "stubborn", extra=["--grace", "1"],
                env={"STANDIN_WORLD_S": "10", "STANDIN_IGNORE_TERM": "robot3/vision"})
        rc = r.finish()
        procs = by_name(r.processes())
        check(procs["robot3/vision"]["signal"] == "SIGKILL" and procs["robot3/vision"]["stopped_by"] == "launcher SIGKILL",
              f"stubborn process SIGKILLed: {procs['robot3/vision']}")
        check(rc == 0, f"the run itself still succeeded (got {rc})")
        r.no_orphans("stubborn")

        # 4b. A crash while stopping and a robot dead at the end are reported, not hidden.
        r = Run(tmp, build, "crash", env={"STANDIN_WORLD_S": "3", "STANDIN_ABORT_TERM": "robot2/vision",
                                          "STANDIN_DEAD": "3"})
        rc = r.finish()
        procs = by_name(r.processes())
        check(procs["robot2/vision"]["signal"] == "SIGABRT", f"crash recorded: {procs['robot2/vision']}")
        check("robot2/vision ended badly while stopping: killed by SIGABRT" in r.log,
              "the launcher reports the crash while stopping")
        check("robots dead at the end [3]" in r.log, "the final line names the dead robot")
        check(rc == 0, f"the run itself still succeeded (got {rc})")
        r.no_orphans("crash")

        # 4c. --timeout cuts the run short: said so, exit 124, not "done"; --state after
        #     the command is honoured (the environment's state file is left alone).
        explicit = os.path.join(tmp, "explicit.state.json")
        r = Run(tmp, build, "timeout", extra=["--timeout", "3", "--state", explicit], env={"STANDIN_WORLD_S": "300"})
        check(wait_for(lambda: os.path.exists(explicit), 20) and not os.path.exists(r.state),
              "up --state F (after the command) writes F, not $VISFORM_SWARM_STATE")
        st = r.swarm("status", "--state", explicit)
        check(st.returncode == 0 and "robot2/vision" in st.stdout, f"status --state F finds it:\n{st.stdout}{st.stderr}")
        rc = r.finish(timeout=60)
        check(rc == 124, f"a run cut short by --timeout exits 124 (got {rc})")
        check("CUT SHORT by --timeout" in r.log and "done:" not in r.log,
              "the last line says the run was cut short, not done")
        p = r.processes()
        check("--timeout 3 s reached at t=" in p.get("end_reason", ""), f"processes.json: end_reason ({p.get('end_reason')})")
        r.no_orphans("timeout")

        # 5. swarm down.
        r = Run(tmp, build, "down", env={"STANDIN_WORLD_S": "300"})
        check(r.wait_state() and r.wait_world_running(), "state file appears, world running")
        second = r.swarm("up", SCENARIO, "--build", build, "--out", os.path.join(tmp, "second"))
        check(second.returncode == 2 and "already running" in second.stderr,
              f"a second swarm on the same state file is refused: {second.stderr}")
        d = r.swarm("down")
        check(d.returncode == 0, f"swarm down: {d.stdout}{d.stderr}")
        rc = r.finish(timeout=30)
        check(rc == 130, f"launcher stopped by swarm down exits 130 (got {rc})")
        r.no_orphans("down")
        check(r.swarm("status").returncode == 2, "status with no swarm is exit 2")

        # 6. The launcher itself is killed -9: its children still stop (parent-death
        #    signal), and `swarm down` cleans up after it.
        r = Run(tmp, build, "orphan", env={"STANDIN_WORLD_S": "300"})
        check(r.wait_state() and r.wait_world_running(), "state file appears, world running")
        r.proc.send_signal(signal.SIGKILL)
        r.finish(timeout=30)
        with open(r.state) as f:
            pids = [p["pid"] for p in json.load(f)["processes"]]
        check(wait_for(lambda: not any(alive(p) for p in pids), 15, poll=0.1),
              "children of a kill -9'd launcher stop by themselves")
        d = r.swarm("down")
        check(d.returncode == 0 and not os.path.exists(r.state), f"swarm down after a dead launcher: {d.stdout}{d.stderr}")

        # 7. Bad usage.
        env = dict(os.environ, VISFORM_SWARM_STATE=os.path.join(tmp, "usage.json"))
        for args, what in [(["up", "/nonexistent.yaml", "--build", build], "missing scenario"),
                           (["up", SCENARIO, "--build", build, "--mode", "fast"], "bad --mode"),
                           (["up", SCENARIO, "--build", os.path.join(tmp, "nobuild")], "missing build folder"),
                           (["up", os.path.join(SRC, "CMakeLists.txt"), "--build", build], "not a scenario"),
                           (["up", SCENARIO, "--build", build, "--sched", "fast"], "bad --sched"),
                           (["up", SCENARIO, "--build", build, "--out", SCENARIO], "--out is a file"),
                           (["up", SCENARIO, "--build", build, "--out", os.path.join(SCENARIO, "run")],
                            "--out under a file"),
                           (["frobnicate"], "unknown command")]:
            u = subprocess.run([SWARM] + args, capture_output=True, text=True, env=env, timeout=60)
            check(u.returncode == 2 and u.stderr.strip(), f"{what}: exit 2 with a message ({u.stderr.strip()[:120]})")
        u = subprocess.run([SWARM, "up", SCENARIO, "--build", build], capture_output=True, text=True,
                           env=dict(env, VISFORM_SCHED="fast"), timeout=60)
        check(u.returncode == 2 and "VISFORM_SCHED='fast'" in u.stderr,
              f"bad $VISFORM_SCHED: exit 2 before anything starts ({u.stderr.strip()[:120]})")
        for sub in ("up", "status", "down", "kill"):
            h = subprocess.run([SWARM, sub, "--help"], capture_output=True, text=True, timeout=30)
            check(h.returncode == 0 and "usage" in h.stdout, f"swarm {sub} --help")

    return check.result()


if __name__ == "__main__":
    sys.exit(main())
