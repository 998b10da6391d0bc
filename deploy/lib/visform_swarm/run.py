"""`swarm up`: start the audit, every robot's services and the world; watch
them; stop everything cleanly; write the run folder."""
import datetime
import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time

from . import faults, multihost, safety, security, shm
from . import state as statefile
from .errors import EXIT_CUT_SHORT, EXIT_FAILED, EXIT_INTERRUPTED, EXIT_OK, UsageError
from .procs import Child, stop_all, utc_now

POLL_S = 0.2
# A DDS participant's lease (libs/dds domain.hpp, ParticipantOptions::lease):
# a killed world is noticed by the services within it.
DDS_LEASE_S = 10.0


class Options:
    def __init__(self, scenario, out, mode, measure, build, domain, grace, timeout, audit, state_path,
                 plots, dry_run, quiet, sched="batch", secure=None, hosts=None, netns=None,
                 discovery="simple", delay=None):
        self.scenario = scenario
        self.out = out
        self.mode = mode
        self.measure = measure
        self.build = build
        self.domain = domain
        self.sched = sched  # lockstep scheduling (core/scheduling.hpp): batch, fifo or normal
        self.grace = grace
        self.timeout = timeout
        self.audit = audit
        self.state_path = state_path
        self.plots = plots
        self.dry_run = dry_run
        self.quiet = quiet
        self.secure = secure  # folder of `swarm keys` files, or None (security.py)
        self.hosts = hosts          # hosts file (multihost.py), or None
        self.netns = netns          # robots per namespace host (--netns), or None
        self.discovery = discovery  # simple | server (multi-host only)
        self.delay = delay          # (ms, jitter ms) the world holds every command (realtime), or None


def repo_root():
    return os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__)))))


def run_folder_name(name, when):
    """<name>-<yyyymmddThhmmssZ> (UTC): the one naming rule of docs/run-folder.md,
    as libs/metrics' runFolderName has it (tests/unit/metrics/test_run_folder.cpp
    checks that both agree). Every byte of the name's UTF-8 outside
    [A-Za-z0-9._-] becomes '_'; an empty name is 'run'."""
    allowed = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789._-"
    raw = name.encode("utf-8", "surrogateescape") or b"run"
    safe = bytes(c if c in allowed else ord("_") for c in raw).decode("ascii")
    return f"{safe}-{when.astimezone(datetime.timezone.utc).strftime('%Y%m%dT%H%M%SZ')}"


def default_run_dir(name, when=None, root="runs"):
    """<root>/<run_folder_name>, or the first of ...-2, -3, ... that does not exist."""
    when = when or datetime.datetime.now(datetime.timezone.utc)
    base = os.path.join(root, run_folder_name(name, when))
    path, n = base, 1
    while os.path.exists(path):
        n += 1
        path = f"{base}-{n}"
    return path


def plan(info, opt, run_dir):
    """The children to start, in start order: audit, services, world."""
    bin_dir = os.path.join(opt.build, "bin")
    env = dict(os.environ, VISFORM_DOMAIN=str(opt.domain), VISFORM_SCHED=opt.sched)
    logs = os.path.join(run_dir, "logs")
    mode = ["--mode", opt.mode] if opt.mode else []
    children = []
    if opt.audit:
        children.append(Child("audit", "audit", [os.path.join(bin_dir, "visform-audit"), "--out",
                                                  os.path.join(run_dir, "audit.json")],
                              os.path.join(logs, "audit.log"), env))
    services = ["controller"] if opt.measure == "oracle" else ["vision", "controller"]
    for k in info.robots:
        for s in services:
            if s == "vision" and k not in info.watchers:
                continue
            # The vision service also logs what it saw: compare with ground truth by scripts/vision_errors.
            log = ["--log", os.path.join(logs, f"robot{k}-observations.csv")] if s == "vision" else []
            if s == "controller" and (opt.mode or info.mode) == "realtime":
                # with the world's timing.csv: camera-to-command latency (scripts/swarm_bench)
                log = ["--trace", os.path.join(logs, f"robot{k}-commands.csv")]
                if opt.delay:  # commands held on their way: the law integrates on what it sent
                    log.append("--delayed-actuation")
            if s == "controller" and k in info.watchers:
                # its safety filter's interventions, merged into events.json and summary.json after the run
                log += ["--safety-log", safety.log_path(run_dir, k)]
            children.append(Child(f"robot{k}/{s}", "service",
                                  [os.path.join(bin_dir, f"visform-{s}"), "--robot", str(k), info.path] + mode + log,
                                  os.path.join(logs, f"robot{k}-{s}.log"), env))
    children.append(Child("world", "world",
                          [os.path.join(bin_dir, "visform-world"), info.path, "--out", run_dir,
                           "--measure", opt.measure] + mode
                          + (["--command-delay", f"{opt.delay[0]:g}", "--command-jitter", f"{opt.delay[1]:g}"]
                             if opt.delay else []),
                          os.path.join(logs, "world.log"), env))
    missing = sorted({c.command[0] for c in children if not os.access(c.command[0], os.X_OK)})
    if missing and not opt.dry_run:
        raise UsageError("not built: " + ", ".join(missing) + f" (cmake --build {opt.build} --target "
                         + " ".join(os.path.basename(m) for m in missing) + ", or pass --build DIR)")
    return children


class Swarm:
    def __init__(self, info, opt, run_dir, children):
        self.info = info
        self.opt = opt
        self.run_dir = run_dir
        self.children = children
        self.stop_signal = None
        self.timed_out = False  # --timeout ended the watch: the run was cut short
        self.reported = set()  # names of children whose end was already reported
        self.started_utc = utc_now()
        self.last_progress = ""
        self.agent = None  # faults.FaultAgent: the world's fault pipes

    # --- files --------------------------------------------------------------
    def kills(self):
        """Requests recorded by `swarm kill` (name -> time)."""
        out = {}
        try:
            with open(os.path.join(self.run_dir, "kills.jsonl")) as f:
                for line in f:
                    try:
                        k = json.loads(line)
                        out[k["name"]] = k["time_utc"]
                    except (ValueError, KeyError):
                        pass
        except FileNotFoundError:
            pass
        return out

    def killed_by_cli(self, c):
        """Whether `swarm kill` (kills.jsonl) killed this run of child c."""
        try:
            with open(os.path.join(self.run_dir, "kills.jsonl")) as f:
                for line in f:
                    try:
                        k = json.loads(line)
                    except ValueError:
                        continue
                    if k.get("name") == c.name and k.get("pid") == c.pid:
                        return True
        except FileNotFoundError:
            pass
        return False

    def write_processes(self, extra=None):
        kills = self.kills()
        procs = []
        for c in self.children:
            c.poll()
            j = c.to_json()
            if c.name in kills and self.killed_by_cli(c):  # this run of it, not an earlier one
                j["stopped_by"] = "swarm kill"
                j["kill_utc"] = kills[c.name]
            procs.append(j)
        data = {"scenario": self.info.name, "scenario_path": self.info.path, "run_dir": os.path.abspath(self.run_dir),
                "domain": self.opt.domain, "mode": self.opt.mode or self.info.mode, "measure": self.opt.measure,
                "sched": self.opt.sched, "secure": bool(self.opt.secure), "launcher_pid": os.getpid(), "started_utc": self.started_utc, "processes": procs}
        if extra:
            data.update(extra)
        statefile.write(os.path.join(self.run_dir, "processes.json"), data)

    def write_state(self):
        statefile.write(self.opt.state_path, {
            "launcher_pid": os.getpid(), "run_dir": os.path.abspath(self.run_dir), "scenario": self.info.name,
            "started_utc": self.started_utc, "domain": self.opt.domain,
            "processes": [{"name": c.name, "pid": c.pid, "log": c.log_path} for c in self.children],
            "control": self.agent.control if self.agent else None})

    def world_status(self):
        try:
            with open(os.path.join(self.run_dir, "status.json")) as f:
                return json.load(f)
        except (OSError, ValueError):
            return None

    # --- progress -------------------------------------------------------------
    def say(self, msg):
        if self.last_progress and sys.stdout.isatty():
            sys.stdout.write("\n")
            self.last_progress = ""
        print(f"swarm: {msg}", flush=True)

    def progress(self):
        if self.opt.quiet:
            return
        s = self.world_status()
        alive = sum(1 for c in self.children if c.poll() is None)
        if s:
            line = (f"t={float(s.get('t', 0)):7.2f}/{float(s.get('duration', self.info.duration)):.1f} s  "
                    f"x{float(s.get('rtf', 0)):.2f} real time  {s.get('state', '?')}  "
                    f"processes {alive}/{len(self.children)}")
            if s.get("dead"):
                line += f"  dead robots {s['dead']}"
        else:
            line = f"starting ...  processes {alive}/{len(self.children)}"
        if line == self.last_progress:
            return
        if sys.stdout.isatty():
            sys.stdout.write("\r" + line.ljust(79))
            sys.stdout.flush()
            self.last_progress = line
        else:
            print(line, flush=True)
            self.last_progress = line

    # --- the run ----------------------------------------------------------------
    def on_signal(self, sig, _frame):
        if self.stop_signal is None:
            self.stop_signal = sig
        else:  # a second Ctrl-C: no more grace
            self.opt.grace = 0.5

    def start(self):
        for c in (security.start_order(self.children) if self.opt.secure else self.children):
            c.start()
            if self.opt.secure:  # one handshake wave at a time (security.START_GAP_S)
                time.sleep(security.START_GAP_S)
        if self.agent:
            self.agent.started()
        self.write_state()
        self.write_processes()
        self.say(f"{len(self.children)} processes up (domain {self.opt.domain}), run folder {self.run_dir}")

    def watch(self):
        known_dead = self.reported
        t0 = time.monotonic()
        next_progress = 0.0
        world = next(c for c in self.children if c.role == "world")
        while True:
            changed = False
            for c in self.children:
                if c.poll() is not None and c.name not in known_dead:
                    known_dead.add(c.name)
                    changed = True
                    if c is not world:
                        self.say(f"{c.name} ended: {describe(c)}")
                    if self.agent:
                        self.agent.child_ended(c)
            if changed:
                self.write_processes()
            if world.poll() is not None:
                return "world ended: " + describe(world)
            if self.stop_signal is not None:
                return f"stopping on {signal.Signals(self.stop_signal).name}"
            if self.opt.timeout and time.monotonic() - t0 > self.opt.timeout:
                self.timed_out = True
                s = self.world_status() or {}
                return (f"stopping: --timeout {self.opt.timeout:g} s reached at t={float(s.get('t', 0)):.2f} "
                        f"of {float(s.get('duration', self.info.duration)):g} s")
            now = time.monotonic()
            if now >= next_progress:
                self.progress()
                next_progress = now + (1.0 if sys.stdout.isatty() else 5.0)
            time.sleep(POLL_S)

    def await_services(self, limit):
        """The world was killed or stopped by a fault: each service notices within the
        DDS lease (its world's writers unmatched), holds a zero command and ends by itself
        (exit 0); only what is left after `limit` s is stopped by stop()."""
        services = [c for c in self.children if c.role == "service" and c.poll() is None]
        t0 = time.monotonic()
        while any(c.poll() is None for c in services) and time.monotonic() - t0 < limit \
                and self.stop_signal is None:
            time.sleep(POLL_S)
        took = time.monotonic() - t0
        by_itself = [c for c in services if c.poll() == 0]
        rest = [c.name for c in services if c not in by_itself]
        self.say(f"world gone: {len(by_itself)} of {len(services)} services noticed within {took:.1f} s and "
                 f"ended by themselves" + (f"; stopping the rest: {', '.join(rest)}" if rest else ""))
        return len(by_itself), len(services)

    def stop(self):
        """World first (it writes its outputs), then services, audit last. A process that ends
        badly while stopping (a crash in its DDS teardown, say) is reported: its outputs may
        lack their last flush."""
        killed = []
        for role in ("world", "service", "audit", "discovery"):
            group = [c for c in self.children if c.role == role]
            killed += stop_all(group, self.opt.grace, log=self.say)
        for c in self.children:
            # 255: an ssh client's own exit when the launcher ends it (the remote
            # service then stops on SIGHUP and writes its log through it).
            ok = (None, 0, -signal.SIGTERM) + ((255,) if getattr(c, "ssh", False) else ())
            if c.name not in self.reported and c.name not in killed and c.returncode not in ok:
                self.reported.add(c.name)
                self.say(f"{c.name} ended badly while stopping: {describe(c)} (log {c.log_path})")
        return killed


def describe(c):
    rc = c.poll()
    if rc is None:
        return "running"
    if rc < 0:
        return f"killed by {signal.Signals(-rc).name}"
    return f"exit code {rc}"


def clean_shm(say):
    tool = shutil.which("fastdds")
    if not tool:
        return
    try:
        subprocess.run([tool, "shm", "clean"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=30)
        say("cleaned stale shared-memory segments (fastdds shm clean)")
    except subprocess.TimeoutExpired:
        say("fastdds shm clean did not finish within 30 s")


def post_process(run_dir, say, build=None):
    """Plots (scripts/plot_run) and, for vision runs, what the cameras measured against the truth
    (scripts/vision_errors); each logs to logs/<script>.log and a failure is reported, never fatal."""
    if not os.path.exists(os.path.join(run_dir, "summary.json")):
        return
    jobs = [["plot_run", run_dir]]
    fault_log = os.path.join(run_dir, "faults.jsonl")
    if os.path.exists(fault_log) and os.path.getsize(fault_log) > 0:
        jobs.insert(0, ["fault_report", run_dir])  # summary.json's "faults" and faults.png
    if any(f.endswith("-observations.csv") for f in os.listdir(os.path.join(run_dir, "logs"))):
        jobs.append(["vision_errors", run_dir] + (["--build", build] if build else []))
    for name, *args in jobs:
        script = os.path.join(repo_root(), "scripts", name)
        if not os.access(script, os.X_OK):
            continue
        with open(os.path.join(run_dir, "logs", f"{name}.log"), "wb") as log:
            try:
                rc = subprocess.run([script] + args, stdout=log, stderr=subprocess.STDOUT, timeout=300).returncode
            except subprocess.TimeoutExpired:
                rc = "timeout"
        if rc != 0:
            say(f"scripts/{name} failed ({rc}), see logs/{name}.log")


def launcher_fifo(info, opt, say):
    """--sched fifo in lockstep: the launcher runs SCHED_FIFO at priority 2,
    above the world and services (1), so that its watch, --timeout, Ctrl-C
    and `swarm kill` stay prompt however busy they are; it sleeps between
    looks, so it takes little. SCHED_RESET_ON_FORK: its children start under
    the normal policy and choose their own (core/scheduling.hpp; the audit
    stays normal). Like theirs, its real-time time is guarded: SIGXCPU after
    2 s of CPU without blocking puts it back under the normal policy."""
    if opt.sched != "fifo" or (opt.mode or info.mode) != "lockstep":
        return
    try:
        resource.setrlimit(resource.RLIMIT_RTTIME, (2_000_000, 12_000_000))  # µs
        signal.signal(signal.SIGXCPU, lambda *_: launcher_normal())
        os.sched_setscheduler(0, os.SCHED_FIFO | os.SCHED_RESET_ON_FORK, os.sched_param(2))
    except OSError as e:
        say(f"launcher: SCHED_FIFO not permitted ({e.strerror}); the world and services try it themselves")


def launcher_normal():
    if os.sched_getscheduler(0) & ~os.SCHED_RESET_ON_FORK == os.SCHED_FIFO:
        os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))


def up(info, opt):
    run_dir = opt.out or default_run_dir(info.name)
    old = statefile.read(opt.state_path)
    if old and statefile.pid_alive(old.get("launcher_pid")):
        raise UsageError(f"a swarm is already running (launcher pid {old['launcher_pid']}, run {old['run_dir']}); "
                         f"'swarm down' first, or use --state FILE for a second one")
    if opt.dry_run:
        children = plan(info, opt, run_dir)
        built = {c.name: os.access(c.command[0], os.X_OK) for c in children}
        with tempfile.TemporaryDirectory() as tmp:  # the hosts' profiles, thrown away
            multihost.setup(info, opt, tmp, children, print)
        for c in children:
            print(f"{c.name}: {' '.join(c.command)}  > {c.log_path}"
                  + ("" if built.get(c.name, True) else "   (NOT BUILT)"))
        return EXIT_OK
    children = plan(info, opt, run_dir)
    keys = None
    if opt.secure:  # every file checked before anything starts
        keys = security.check_keys(opt.secure, [c.name for c in children])
        security.apply(children, opt.secure)
    try:
        os.makedirs(os.path.join(run_dir, "logs"), exist_ok=True)
    except OSError as e:
        raise UsageError(f"cannot create the run folder {run_dir}: {e.strerror}") from e
    for k in info.robots:  # a controller appends to its safety log (a restart keeps its predecessor's)
        try:
            os.remove(safety.log_path(run_dir, k))
        except FileNotFoundError:
            pass
    if not os.path.exists(os.path.join(run_dir, "scenario.yaml")):
        shutil.copyfile(info.path, os.path.join(run_dir, "scenario.yaml"))
    swarm = Swarm(info, opt, run_dir, children)
    net = multihost.setup(info, opt, run_dir, children, swarm.say)
    swarm.agent = faults.FaultAgent(swarm)
    shm.remove_stale(swarm.say)
    launcher_fifo(info, opt, swarm.say)
    old_handlers = {s: signal.signal(s, swarm.on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        try:
            swarm.start()
            reason = swarm.watch()
        except BaseException:
            swarm.stop()
            raise
        swarm.say(reason)
        world = next(c for c in children if c.role == "world")
        noticed = None
        if (world.stopped_by or "").startswith("fault") and swarm.stop_signal is None:
            # Before the agent closes: its thread started the restarted services, whose
            # parent-death signal fires when that thread ends (faults.py).
            noticed = swarm.await_services(DDS_LEASE_S + 8.0)  # + the services' 3 s (kWorldGoneGrace)
        swarm.agent.close()
        killed = swarm.stop()
        if killed or any((c.returncode or 0) == -signal.SIGKILL for c in children):
            clean_shm(swarm.say)
            shm.remove_stale(swarm.say)
    finally:
        for s, h in old_handlers.items():
            signal.signal(s, h)
        statefile.remove(opt.state_path, os.getpid())
        launcher_normal()  # the plots are no real-time work
        if net:
            net.finish(run_dir, swarm.say)
    world = next(c for c in children if c.role == "world")
    ended_by_fault = None
    if (world.stopped_by or "").startswith("fault"):
        for name in ("ground_truth.csv", "faults.jsonl"):
            faults.trim_partial_line(os.path.join(run_dir, name))
        t_end = (read_json(os.path.join(run_dir, "status.json")) or {}).get("t")
        ended_by_fault = f"world {world.stopped_by[len('fault '):]} by a fault at t={float(t_end or 0):.2f} s"
        line = {"t": t_end, "kind": "world_ended", "detail": reason}
        if noticed:
            line["services_ended_by_themselves"], line["services"] = noticed
        faults.record(run_dir, line)
    audit = read_json(os.path.join(run_dir, "audit.json")) if opt.audit else None
    result = {"ended_utc": utc_now(), "end_reason": reason,
              "world_exit_code": world.returncode, "audit_clean": audit.get("clean") if audit else None}
    swarm.write_processes(result)
    if keys:
        security.label_run(run_dir, opt.secure, keys)
    safety_summary = safety.merge(run_dir, info)
    if swarm.stop_signal is None and opt.plots:
        post_process(run_dir, swarm.say, opt.build)
    failed = world.returncode != 0 or (opt.audit and not (audit and audit.get("clean")))
    if opt.audit:
        if audit is None:
            swarm.say("audit.json missing: the audit did not report")
        elif not audit.get("clean"):
            for v in audit.get("violations", []):
                swarm.say(f"ISOLATION VIOLATION {v.get('participant')} {v.get('kind')} on {v.get('topic')}: "
                          f"{v.get('reason')}")
    for line in summary_lines(run_dir):
        swarm.say(line)
    if safety.line(safety_summary):
        swarm.say(safety.line(safety_summary))
    dead = (read_json(os.path.join(run_dir, "status.json")) or {}).get("dead") or []
    # A run that did not reach its duration is no success, however cleanly it stopped.
    verdict = ("interrupted" if swarm.stop_signal else "CUT SHORT by --timeout" if swarm.timed_out
               else f"ENDED EARLY: {ended_by_fault}" if ended_by_fault
               else "FAILED" if failed else "done")
    swarm.say(f"{verdict}: world {describe(world)}"
              + (f", audit {'clean' if audit and audit.get('clean') else 'NOT clean'}" if opt.audit else "")
              + (f", robots dead at the end {dead} (world.log says why)" if dead else "")
              + (f", secure ({keys.get('protection')})" if keys else "")
              + f"; run folder {run_dir}")
    if swarm.stop_signal is not None:
        return EXIT_INTERRUPTED
    if swarm.timed_out:
        return EXIT_CUT_SHORT
    return EXIT_FAILED if failed else EXIT_OK


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def summary_lines(run_dir):
    """One line per follower from the world's summary.json (README: run folders)."""
    s = read_json(os.path.join(run_dir, "summary.json"))
    if not s:
        return []
    out = []
    for f in s.get("followers", []):
        settle = f.get("settle_time_s")
        rms = f.get("rms_last5s") or []
        out.append(f"robot{f.get('id')} ({f.get('mode')} of {f.get('leaders')}): settle "
                   + (f"{settle:.2f} s" if isinstance(settle, (int, float)) else "never")
                   + ", rms last 5 s " + ", ".join(f"{x:.4f}" for x in rms if isinstance(x, (int, float))))
    if "collisions" in s:
        d = s.get("min_pair_distance_m")
        out.append(f"collisions {s['collisions']}, min pair distance "
                   + (f"{d:.3f} m" if isinstance(d, (int, float)) else "unknown"))
    return out
