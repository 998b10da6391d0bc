"""The state file through which `swarm status|down|kill` find a running swarm.

Default /tmp/visform-swarm-<uid>.json (one swarm per user); VISFORM_SWARM_STATE
or --state FILE choose another (tests use their own).
"""
import json
import os
import threading


def default_path():
    return os.environ.get("VISFORM_SWARM_STATE") or f"/tmp/visform-swarm-{os.getuid()}.json"


def pid_alive(pid):
    if not pid:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:  # a zombie is not alive
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def write(path, data):
    tmp = f"{path}.{os.getpid()}.{threading.get_ident()}.tmp"  # the launcher writes from two threads
    with open(tmp, "w") as f:
        json.dump(data, f, indent=2)
        f.write("\n")
    os.replace(tmp, path)


def read(path):
    """The state, or None when no swarm was started with this state file."""
    try:
        with open(path) as f:
            return json.load(f)
    except FileNotFoundError:
        return None
    except ValueError:
        return None


def remove(path, launcher_pid):
    """Removes the state file if it still belongs to `launcher_pid`."""
    s = read(path)
    if s is not None and s.get("launcher_pid") == launcher_pid:
        try:
            os.remove(path)
        except FileNotFoundError:
            pass
