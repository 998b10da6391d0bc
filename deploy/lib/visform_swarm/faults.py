"""The launcher's side of fault campaigns (docs/architecture.md §3, "Faults").

The world owns the schedule (the scenario's `faults:` and `restart:`) and
acts in sim time; what needs a process (kill, stop, start, restart, pause,
resume) it asks of the launcher through two pipes, one JSON object a line
(visform-world --fault-fds R,W). In lockstep the world holds its tick until
the answer comes, so a fault lands on the same tick every run. The launcher
tells the world what happened outside the schedule: a process that ended by
itself or by `swarm kill`, the command-line actions and `swarm chaos`
campaigns (these come in through the control FIFO next to the state file).
"""
import datetime
import json
import os
import re
import signal
import stat
import threading
import time



MODE_LINE = re.compile(rb"controller robot(\d+): t=([0-9.eE+-]+) s: mode ([A-Za-z0-9-]+)")  # 2lf too
# lf-fallback: "..., fallback to robotN... (place: ell X m, alpha Y rad, d Z m)" on the same line.
FALLBACK = re.compile(rb"fallback to robot(\d+)[^\n]*?\(place: ell ([0-9.eE+-]+) m, alpha ([0-9.eE+-]+) rad, "
                      rb"d ([0-9.eE+-]+) m\)")


def control_path(state_path):
    return state_path + ".ctl"


class FaultAgent:
    def __init__(self, swarm):
        self.swarm = swarm
        self.lock = threading.Lock()
        self.expected = set()  # children whose end the world (or a command) asked for
        self.paused = {}  # name -> threading.Timer of its resume
        self.to_world = None
        self.world = next(c for c in swarm.children if c.role == "world")
        w_read, self._w_write = os.pipe()  # world -> launcher
        self._l_read, l_write = os.pipe()  # launcher -> world
        self.from_world = w_read
        self.to_world = l_write
        self.world.command += ["--fault-fds", f"{self._l_read},{self._w_write}"]
        self.world.pass_fds = (self._l_read, self._w_write)
        self.control = control_path(swarm.opt.state_path)
        self.stopping = False
        self._closed = threading.Event()  # close() was called

    # --- life -------------------------------------------------------------------
    def started(self):
        """After the world started: our copies of its ends go, the readers start."""
        for fd in (self._l_read, self._w_write):
            os.close(fd)
        try:
            if os.path.exists(self.control):
                os.remove(self.control)
            os.mkfifo(self.control, 0o600)
        except OSError as e:
            self.swarm.say(f"no control FIFO {self.control} ({e.strerror}): swarm stop|start|chaos unavailable")
            self.control = None
        threading.Thread(target=self._world_loop, daemon=True).start()
        if self.control:
            threading.Thread(target=self._control_loop, daemon=True).start()
        threading.Thread(target=self._mode_loop, daemon=True).start()

    def close(self):
        self.stopping = True
        self._closed.set()
        for t in list(self.paused.values()):
            t.cancel()
        for name in list(self.paused):  # nothing stays stopped: SIGTERM must reach it
            c = self._child(name)
            if c:
                c.signal_group(signal.SIGCONT)
        if self.control:
            try:
                os.remove(self.control)
            except OSError:
                pass
        try:
            os.close(self.to_world)
        except OSError:
            pass

    # --- pipes ------------------------------------------------------------------
    def send(self, obj):
        with self.lock:
            try:
                os.write(self.to_world, (json.dumps(obj) + "\n").encode())
            except OSError:
                pass  # the world is gone

    def _lines(self, fd):
        buf = b""
        while True:
            try:
                chunk = os.read(fd, 4096)
            except OSError:
                return
            if not chunk:
                return
            buf += chunk
            while b"\n" in buf:
                line, buf = buf.split(b"\n", 1)
                try:
                    yield json.loads(line)
                except ValueError:
                    pass

    def _world_loop(self):
        try:
            self._serve_world()
        finally:
            # The processes this thread started again carry a parent-death signal
            # (procs.py), which Linux ties to the thread that forked them: it must
            # outlive the world (a killed world's services end by themselves).
            self._closed.wait()

    def _serve_world(self):
        for req in self._lines(self.from_world):
            if req.get("type") != "fault":
                continue
            try:
                ack = self.act(req.get("action"), req.get("target"), float(req.get("duration") or 0),
                               by="fault schedule")
            except OSError as e:  # e.g. the program cannot be started again: the world hears why
                ack = {"ok": False, "detail": f"{req.get('action')} {req.get('target')}: {e}"}
            if ack is not None:
                self.send(dict(ack, type="ack", seq=req.get("seq")))

    def _control_loop(self):
        # O_RDWR: the FIFO never reports end-of-file between writers.
        fd = os.open(self.control, os.O_RDWR)
        for req in self._lines(fd):
            if self.stopping:
                return
            kind = req.get("type")
            if kind in ("inject", "chaos"):
                self.send(req)  # the world schedules them in sim time
            elif kind == "act":
                # Through the world, like a scheduled fault: it lands on a tick, and a
                # start gets the world's rejoin (it holds the tick until the new process matched).
                self.send({"type": "inject", "action": req.get("action"), "target": req.get("target"),
                           "duration": float(req.get("duration") or 0)})

    def _mode_loop(self):
        """A follower's mode changes (stopped, lf-fallback, re-acquired: tracking ...) as its
        controller logs them, with the controller's own sim time, to faults.jsonl."""
        offsets = {}
        while not self.stopping:
            for c in list(self.swarm.children):
                if not c.name.endswith("/controller"):
                    continue
                try:
                    with open(c.log_path, "rb") as f:
                        f.seek(offsets.get(c.name, 0))
                        data = f.read()
                except OSError:
                    continue
                end = data.rfind(b"\n") + 1
                offsets[c.name] = offsets.get(c.name, 0) + end
                for m in MODE_LINE.finditer(data[:end]):
                    msg = {"type": "mode", "target": c.name, "t": round(float(m.group(2)), 6),
                           "mode": m.group(3).decode()}
                    line_end = data.find(b"\n", m.end())
                    fb = FALLBACK.search(data, m.end(), line_end if line_end >= 0 else end)
                    if fb:
                        msg.update(leader=int(fb.group(1)), ell=float(fb.group(2)),
                                   alpha=float(fb.group(3)), d=float(fb.group(4)))
                    self.send(msg)
            time.sleep(0.2)

    # --- actions ----------------------------------------------------------------
    def _child(self, name):
        return next((c for c in self.swarm.children if c.name == name), None)

    def act(self, action, target, duration, by):
        """Carries out one process action; the answer (ok, pid_before, pid_after, detail),
        or None when the world itself is ended (no answer can reach it)."""
        c = self._child(target)
        if c is None:
            return {"ok": False, "detail": f"no process {target} in this swarm"}
        before = c.pid if c.alive() else None
        if c is self.world:
            if action in ("kill", "stop"):
                self.swarm.say(f"fault: {action} world ({by})")
                c.stopped_by = f"fault {action}"
                c.signal_group(signal.SIGKILL if action == "kill" else signal.SIGTERM)
                return None
            return {"ok": False, "detail": "the world is only killed or stopped"}
        if action in ("kill", "stop", "restart"):
            if before is None:
                if action != "restart":
                    return {"ok": False, "pid_before": None, "detail": "not running"}
            else:
                self.expected.add(c.name)
                c.stopped_by = f"fault {action}" if by == "fault schedule" else by
                self._cont(c)
                c.signal_group(signal.SIGTERM if action == "stop" else signal.SIGKILL)
                if not c.wait(self.swarm.opt.grace):
                    c.signal_group(signal.SIGKILL)
                    c.wait(5.0)
                self.swarm.write_processes()
            if action != "restart":
                return {"ok": True, "pid_before": before, "pid_after": None, "exit": c.poll()}
            action = "start"
        if action == "start":
            if c.alive():
                return {"ok": False, "pid_before": before, "pid_after": before, "detail": "already running"}
            self.expected.discard(c.name)
            c.restart()
            self.swarm.reported.discard(c.name)
            self.swarm.write_state()
            self.swarm.write_processes()
            self.swarm.say(f"{c.name} started again (pid {c.pid}, {by})")
            return {"ok": True, "pid_before": before, "pid_after": c.pid}
        if action == "pause":
            if before is None:
                return {"ok": False, "detail": "not running"}
            c.signal_group(signal.SIGSTOP)
            if duration > 0:
                t = threading.Timer(duration, self._resume_later, args=(c.name, before))
                t.daemon = True
                self.paused[c.name] = t
                t.start()
            else:
                self.paused[c.name] = threading.Timer(0, lambda: None)
            return {"ok": True, "pid_before": before, "pid_after": before}
        if action == "resume":
            if before is None:
                return {"ok": False, "detail": "not running"}
            self._cont(c)
            return {"ok": True, "pid_before": before, "pid_after": before}
        return {"ok": False, "detail": f"unknown action {action}"}

    def _cont(self, c):
        t = self.paused.pop(c.name, None)
        if t:
            t.cancel()
            c.signal_group(signal.SIGCONT)

    def _resume_later(self, name, pid):
        c = self._child(name)
        if c is None or self.stopping or self.paused.get(name) is None:
            return
        self.paused.pop(name, None)
        c.signal_group(signal.SIGCONT)
        self.send({"type": "resumed", "target": name, "pid": pid, "timing": "wall"})

    def child_ended(self, c):
        """The watch saw `c` end: unless that was asked for, the world hears of it
        (its restart policy may start it again)."""
        if c.name in self.expected or c is self.world or self.stopping:
            self.expected.discard(c.name)
            return
        rc = c.poll()
        # `swarm kill` (cli.py) signals the process itself and notes it in kills.jsonl:
        # the world records it as a fault like a scheduled kill.
        by = "swarm kill" if self.swarm.killed_by_cli(c) else c.stopped_by
        self.send({"type": "exited", "target": c.name, "pid": c.pid, "by": by,
                   "exit_code": rc if rc is not None and rc >= 0 else None,
                   "signal": signal.Signals(-rc).name if rc is not None and rc < 0 else None,
                   "failure": rc != 0})


def wall_utc():
    """faults.jsonl's wall time, the world's format (fault_link.cpp utcNow):
    2025-03-14T09:15:02.123Z."""
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%S.%f")[:-3] + "Z"


def record(run_dir, obj):
    """One line of faults.jsonl from the launcher (only once the world has ended:
    the world is its writer while it runs)."""
    with open(os.path.join(run_dir, "faults.jsonl"), "a") as f:
        f.write(json.dumps(dict(obj, wall_utc=wall_utc())) + "\n")
        f.flush()


def trim_partial_line(path):
    """A file its killed writer left mid-line ends at its last whole line."""
    try:
        with open(path, "rb+") as f:
            data = f.read()
            end = data.rfind(b"\n") + 1
            if end < len(data):
                f.truncate(end)
                return True
    except OSError:
        pass
    return False


def send_control(state, obj):
    """`swarm stop|start|...|chaos`: one request to the running launcher."""
    path = state.get("control")
    if not path or not os.path.exists(path) or not stat.S_ISFIFO(os.stat(path).st_mode):
        return False
    fd = os.open(path, os.O_WRONLY | os.O_NONBLOCK)
    try:
        os.write(fd, (json.dumps(obj) + "\n").encode())
    finally:
        os.close(fd)
    return True


def wait_pid_change(state_path, name, old_pid, timeout=10.0):
    from . import state as statefile
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        s = statefile.read(state_path) or {}
        for p in s.get("processes", []):
            if p["name"] == name and p.get("pid") != old_pid and statefile.pid_alive(p.get("pid")):
                return p["pid"]
        time.sleep(0.1)
    return None
