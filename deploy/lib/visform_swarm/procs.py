"""Child processes, each in its own process group with one log file.

A child's whole group is signalled, so nothing it forks outlives the run.
"""
import ctypes
import datetime
import os
import signal
import subprocess
import time


PR_SET_PDEATHSIG = 1
_libc = ctypes.CDLL(None, use_errno=True)


def _die_with_launcher():
    """In the child before exec: SIGTERM it if the launcher dies (even by kill -9)."""
    _libc.prctl(PR_SET_PDEATHSIG, signal.SIGTERM)


def utc_now():
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="milliseconds")


class Child:
    """One process of the swarm: `name` is e.g. "world", "audit", "robot2/vision"."""

    def __init__(self, name, role, command, log_path, env):
        self.name = name
        self.role = role  # "audit" | "world" | "service"
        self.command = [str(c) for c in command]
        self.log_path = log_path
        self.env = env
        self.proc = None
        self.start_utc = None
        self.end_utc = None
        self.returncode = None
        self.stopped_by = None  # None | "launcher SIGTERM" | "launcher SIGKILL" | "swarm kill" | "fault ..."
        self.pass_fds = ()  # descriptors the child inherits (the world's fault pipes)
        self.previous = []  # to_json() of its earlier runs (a fault restarted it)

    def start(self):
        log = open(self.log_path, "ab" if self.previous else "wb")  # a restart appends
        try:
            # A process group of its own (swarm kill/down signal the group),
            # but the launcher's session: with the kernel's autogroup
            # scheduling (sched_autogroup_enabled, on by default) every
            # session is a scheduling group of equal share, so a session per
            # process gave the world, whose drawing is the critical path, the
            # same CPU share as one controller, and starved load balancing
            # (15-robot bench, three interleaved runs: RTF 0.86 -> 0.91,
            # context switches -20 %; autogroup switched off: 0.93 -> 1.03).
            self.proc = subprocess.Popen(self.command, stdin=subprocess.DEVNULL, stdout=log,
                                         stderr=subprocess.STDOUT, env=self.env, process_group=0,
                                         preexec_fn=_die_with_launcher, pass_fds=self.pass_fds)
        finally:
            log.close()  # the child holds its own descriptor
        self.start_utc = utc_now()

    def restart(self):
        """Starts it again after it ended: a new process (a fresh DDS participant, new GUID)."""
        self.poll()
        self.previous.append(self.to_json(previous=False))
        self.proc, self.returncode, self.end_utc, self.stopped_by = None, None, None, None
        # UDP only (libs/dds participant_core.cpp says why).
        self.env = dict(self.env, VISFORM_DDS_SHM="0")
        self.start()

    @property
    def pid(self):
        return self.proc.pid if self.proc else None

    def alive(self):
        return self.proc is not None and self.poll() is None

    def poll(self):
        """The exit code (negative: killed by that signal), None while running."""
        if self.proc is None:
            return None
        if self.returncode is None:
            rc = self.proc.poll()
            if rc is not None:
                self.returncode = rc
                self.end_utc = utc_now()
        return self.returncode

    def signal_group(self, sig):
        if self.proc is None or self.poll() is not None and not _group_alive(self.proc.pid):
            return
        try:
            os.killpg(self.proc.pid, sig)
        except (ProcessLookupError, PermissionError):
            pass

    def wait(self, timeout):
        """True when the child ended within `timeout` seconds."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.poll() is not None:
                return True
            time.sleep(0.05)
        return self.poll() is not None

    def to_json(self, previous=True):
        rc = self.returncode
        j = {
            "name": self.name,
            "role": self.role,
            "command": self.command,
            "pid": self.pid,
            "log": self.log_path,
            "start_utc": self.start_utc,
            "end_utc": self.end_utc,
            "running": self.proc is not None and rc is None,
            "exit_code": rc if rc is not None and rc >= 0 else None,
            "signal": signal.Signals(-rc).name if rc is not None and rc < 0 else None,
            "stopped_by": self.stopped_by,
        }
        if previous:
            j["previous_runs"] = list(self.previous)
        return j


def _group_alive(pgid):
    try:
        os.killpg(pgid, 0)
        return True
    except (ProcessLookupError, PermissionError):
        return False


def stop_all(children, grace, log=print):
    """SIGTERM every live child's group, SIGKILL what is left after `grace` s.

    Returns the names of the children that needed SIGKILL.
    """
    live = [c for c in children if c.proc is not None and (c.poll() is None or _group_alive(c.pid))]
    for c in live:
        if c.poll() is None:
            c.stopped_by = c.stopped_by or "launcher SIGTERM"
        c.signal_group(signal.SIGTERM)
    deadline = time.monotonic() + grace
    while time.monotonic() < deadline and any(c.poll() is None or _group_alive(c.pid) for c in live):
        time.sleep(0.05)
    killed = []
    for c in live:
        if c.poll() is None or _group_alive(c.pid):
            log(f"{c.name} did not stop within {grace:g} s: SIGKILL")
            if c.poll() is None:
                c.stopped_by = "launcher SIGKILL"
            c.signal_group(signal.SIGKILL)
            killed.append(c.name)
    for c in live:
        c.wait(5.0)
    return killed
