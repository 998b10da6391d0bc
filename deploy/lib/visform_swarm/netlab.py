"""The network-namespace testbed: N "hosts" on one bridge, and link faults per host.

Layout of a lab named L with N hosts (every device lives in a namespace the
lab creates; nothing touches the caller's own interfaces):

    namespace L-sw   bridge br0, ports p1..pN          (the "switch")
    namespace L-h<i> eth0 = 10.77.0.<i>/24, lo         (host i, i = 1..N)
                     veth eth0 <-> p<i> in L-sw

A state file (STATE_DIR/L.json) lists what was made and who owns it: a lab
owned by a process (`swarm up --netns`) is removed when that process ends,
by a reaper that survives its SIGKILL (spawn_reaper), and, should the reaper
die too, by the next up()'s cleanup_stale(). A lab made by `deploy/netlab up`
has no owner and lives until `deploy/netlab down`.

Link faults (the Python API the fault schedules call; host = name "h<i>" or
index i; every call replaces that kind of fault on that host, value 0/None
removes it):

    loss(lab, host, percent)             random drop of the host's IPv4 packets, each direction
    partition(lab, host, peers=None)     drop everything between host and peers (default: all)
    heal(lab, host)                      end a partition
    rate(lab, host, bits_per_s)          token bucket (tbf) on both directions of the link
    cut(lab, host) / restore(lab, host)  link down / up
    clear(lab, host)                     no fault at all
    timed(seconds, start, end)           start() now, end() after seconds, on a thread

Loss and partitions are nftables rules of the bridge family on the switch's
port (a dropped packet is lost silently on the wire, as on a real link; a
rule in the host would return EPERM to the sender). This kernel has no
netem qdisc, so there is no kernel delay: the world emulates it (README,
"Multi-host experiments").
"""
import datetime
import json
import os
import signal
import subprocess
import sys
import threading
import time

from .state import pid_alive

SUBNET = "10.77.0"           # private /24; hosts are .1 .. .N
STATE_DIR = os.environ.get("VISFORM_NETLAB_DIR", "/run/visform-netlab")
DEFAULT_LAB = "vfnet"
MAX_HOSTS = 200
HOST_DEV = "eth0"


class NetlabError(Exception):
    """A command of the testbed failed (message says which)."""


def sh(*cmd, check=True):
    out = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=30)
    if check and out.returncode != 0:
        raise NetlabError(f"{' '.join(map(str, cmd))}: {(out.stderr or out.stdout).strip()}")
    return out


def state_path(lab):
    return os.path.join(STATE_DIR, f"{lab}.json")


def read_state(lab):
    try:
        with open(state_path(lab)) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def _write_state(lab, data):
    os.makedirs(STATE_DIR, exist_ok=True)
    tmp = state_path(lab) + ".tmp"
    with open(tmp, "w") as f:
        json.dump(data, f, indent=2)
        f.write("\n")
    os.replace(tmp, state_path(lab))


def switch_ns(lab):
    return f"{lab}-sw"


def host_ns(lab, i):
    return f"{lab}-h{i}"


def address(i, subnet=SUBNET):
    return f"{subnet}.{i}"


def existing_namespaces():
    out = sh("ip", "netns", "list", check=False).stdout
    return [line.split()[0] for line in out.splitlines() if line.strip()]


def check_lab_name(lab):
    # names end up in namespace names, nft table names and file names
    if not lab or len(lab) > 20 or not all(c.isalnum() or c == "_" for c in lab):
        raise NetlabError(f"lab name '{lab}': 1-20 letters, digits or _")


def plan_state(n, lab=DEFAULT_LAB, subnet=SUBNET, owner_pid=None):
    """The state up() would make, without making anything."""
    hosts = [{"name": f"h{i}", "ns": host_ns(lab, i), "address": address(i, subnet), "dev": HOST_DEV,
              "port": f"p{i}"} for i in range(1, n + 1)]
    return {"lab": lab, "subnet": subnet, "owner_pid": owner_pid, "switch": switch_ns(lab), "hosts": hosts,
            "created_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")}


def up(n, lab=DEFAULT_LAB, subnet=SUBNET, owner_pid=None, say=None):
    """Creates the lab; returns its state (dict with 'hosts': name, ns, address).
    Anything half made is removed again if a step fails."""
    check_lab_name(lab)
    if not 1 <= n <= MAX_HOSTS:
        raise NetlabError(f"{n} hosts: want 1..{MAX_HOSTS}")
    cleanup_stale(say)
    if read_state(lab) is not None or any(ns.startswith(lab + "-") for ns in existing_namespaces()):
        raise NetlabError(f"lab '{lab}' exists already ('deploy/netlab down --lab {lab}' first)")
    state = plan_state(n, lab, subnet, owner_pid)
    hosts = state["hosts"]
    _write_state(lab, state)  # first, so that a failure (or a kill) below is cleaned up
    try:
        sw = switch_ns(lab)
        sh("ip", "netns", "add", sw)
        sh("ip", "-n", sw, "link", "set", "lo", "up")
        sh("ip", "-n", sw, "link", "add", "br0", "type", "bridge")
        sh("ip", "-n", sw, "link", "set", "br0", "up")
        for h in hosts:
            sh("ip", "netns", "add", h["ns"])
            sh("ip", "-n", h["ns"], "link", "set", "lo", "up")  # without lo nothing matches (PLATFORM-NOTES)
            sh("ip", "-n", sw, "link", "add", h["port"], "type", "veth", "peer", "name", HOST_DEV, "netns", h["ns"])
            sh("ip", "-n", sw, "link", "set", h["port"], "master", "br0")
            sh("ip", "-n", sw, "link", "set", h["port"], "up")
            sh("ip", "-n", h["ns"], "addr", "add", h["address"] + "/24", "dev", HOST_DEV)
            sh("ip", "-n", h["ns"], "link", "set", HOST_DEV, "up")
    except BaseException:
        down(lab)
        raise
    return state


def _kill_namespace_processes(ns):
    out = sh("ip", "netns", "pids", ns, check=False).stdout.split()
    for pid in out:
        try:
            os.kill(int(pid), signal.SIGKILL)
        except (ProcessLookupError, ValueError):
            pass


def down(lab=DEFAULT_LAB):
    """Removes the lab's namespaces (killing what still runs in them) and its state
    file; True if there was anything to remove. Works from the state file and, for
    a lab whose state file is gone, from the namespace names."""
    state = read_state(lab)
    names = set(ns for ns in existing_namespaces() if ns == switch_ns(lab) or ns.startswith(f"{lab}-h"))
    if state:
        names |= {h["ns"] for h in state.get("hosts", [])} | {state.get("switch", switch_ns(lab))}
    found = bool(state) or bool(names & set(existing_namespaces()))
    for ns in sorted(names):
        _kill_namespace_processes(ns)
        sh("ip", "netns", "del", ns, check=False)
        try:  # a file left by a namespace whose mount went away with its mount namespace
            os.remove(os.path.join("/run/netns", ns))
        except OSError:
            pass
    try:
        os.remove(state_path(lab))
    except FileNotFoundError:
        pass
    return found


def cleanup_stale(say=None):
    """Removes every lab whose owner process is gone. Returns their names."""
    removed = []
    try:
        files = [f for f in os.listdir(STATE_DIR) if f.endswith(".json")]
    except OSError:
        return removed
    for f in files:
        lab = f[:-5]
        s = read_state(lab)
        if s is None or (s.get("owner_pid") and not pid_alive(s["owner_pid"])):
            down(lab)
            removed.append(lab)
            if say:
                say(f"removed the network lab '{lab}' of a launcher that is gone")
    return removed


def spawn_reaper(lab):
    """A process of its own session that removes the lab when the caller ends, however
    it ends (it waits for EOF on a pipe only the caller holds). Returns its pid."""
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # the reaper
        try:
            os.close(w)
            os.setsid()
            signal.signal(signal.SIGINT, signal.SIG_IGN)
            signal.signal(signal.SIGTERM, signal.SIG_IGN)
            devnull = os.open(os.devnull, os.O_RDWR)
            for fd in (0, 1, 2):
                os.dup2(devnull, fd)
            while os.read(r, 1):
                pass
            down(lab)
        finally:
            os._exit(0)
    os.close(r)
    os.set_inheritable(w, False)
    _reaper_pipes.append(w)  # kept open for the caller's life
    return pid


_reaper_pipes = []


# --- the hosts ----------------------------------------------------------------------------------

def _host(state, host):
    hosts = state["hosts"]
    if isinstance(host, int) or (isinstance(host, str) and host.isdigit()):
        i = int(host)
        if not 1 <= i <= len(hosts):
            raise NetlabError(f"host {i}: the lab has hosts 1..{len(hosts)}")
        return hosts[i - 1]
    for h in hosts:
        if h["name"] == host or h["ns"] == host or h["address"] == host:
            return h
    raise NetlabError(f"no host '{host}' in lab '{state['lab']}' (has {', '.join(h['name'] for h in hosts)})")


def _state(lab):
    s = read_state(lab)
    if s is None:
        raise NetlabError(f"no network lab '{lab}' (deploy/netlab up N first)")
    return s


def exec_prefix(state, host):
    return ["ip", "netns", "exec", _host(state, host)["ns"]]


def hosts_yaml(state):
    """A hosts file for `swarm up --hosts` with every host of the lab (placement to fill in)."""
    lines = [f"# network lab '{state['lab']}' (deploy/netlab up {len(state['hosts'])})", "hosts:"]
    for h in state["hosts"]:
        lines.append(f"  - {{name: {h['name']}, address: {h['address']}, exec: \"ip netns exec {h['ns']}\"}}")
    return "\n".join(lines) + "\n"


# --- link faults --------------------------------------------------------------------------------

def _nft(state, script):
    out = subprocess.run(["ip", "netns", "exec", state["switch"], "nft", "-f", "-"], input=script,
                         capture_output=True, text=True, timeout=30)
    if out.returncode != 0:
        raise NetlabError(f"nft in {state['switch']}: {out.stderr.strip()}\n{script}")


def _table(kind, h):
    return f"{kind}_{h['name']}"


def _replace_table(state, kind, h, rules):
    """The bridge-family table <kind>_<host> in the switch, holding `rules` (none: removed)."""
    t = _table(kind, h)
    script = f"table bridge {t}\ndelete table bridge {t}\n"  # create-then-delete: no error if absent
    if rules:
        script += (f"table bridge {t} {{\n  chain link {{\n    type filter hook forward priority 0; policy accept;\n"
                   + "".join(f"    {r}\n" for r in rules) + "    counter\n  }\n}\n")
    _nft(state, script)


def loss(lab, host, percent):
    """Drops each IPv4 packet to and from `host` with probability percent/100 (0: none)."""
    s = _state(lab)
    h = _host(s, host)
    p = float(percent)
    if not 0 <= p <= 100:
        raise NetlabError(f"loss {percent}: want 0..100 %")
    # numgen on 0..9999: hundredths of a percent
    threshold = int(round(p * 100))
    rules = [] if threshold == 0 else [
        f'iifname "{h["port"]}" ether type ip numgen random mod 10000 < {threshold} counter drop',
        f'oifname "{h["port"]}" ether type ip numgen random mod 10000 < {threshold} counter drop']
    _replace_table(s, "loss", h, rules)


def partition(lab, host, peers=None):
    """Drops everything between `host` and `peers` (host names or indices; None: every other host)."""
    s = _state(lab)
    h = _host(s, host)
    if peers is None:
        rules = [f'iifname "{h["port"]}" counter drop', f'oifname "{h["port"]}" counter drop']
    else:
        addrs = ", ".join(_host(s, p)["address"] for p in peers)
        rules = [f'iifname "{h["port"]}" ip daddr {{ {addrs} }} counter drop',
                 f'oifname "{h["port"]}" ip saddr {{ {addrs} }} counter drop']
    _replace_table(s, "part", h, rules)


def heal(lab, host):
    s = _state(lab)
    _replace_table(s, "part", _host(s, host), [])


def rate(lab, host, bits_per_s):
    """Limits both directions of the host's link to bits_per_s with tbf (0/None: no limit)."""
    s = _state(lab)
    h = _host(s, host)
    for ns, dev in ((h["ns"], h["dev"]), (s["switch"], h["port"])):
        sh("ip", "netns", "exec", ns, "tc", "qdisc", "del", "dev", dev, "root", check=False)
        if bits_per_s:
            r = int(bits_per_s)
            # burst: at least one 64 KB DDS fragment train, else large samples never pass
            burst = max(r // 8 // 50, 96 * 1024)
            sh("ip", "netns", "exec", ns, "tc", "qdisc", "add", "dev", dev, "root", "tbf", "rate", f"{r}bit",
               "burst", str(burst), "latency", "100ms")


def cut(lab, host):
    """The host's link goes down (both ends lose carrier)."""
    s = _state(lab)
    h = _host(s, host)
    sh("ip", "-n", s["switch"], "link", "set", h["port"], "down")


def restore(lab, host):
    s = _state(lab)
    h = _host(s, host)
    sh("ip", "-n", s["switch"], "link", "set", h["port"], "up")


def clear(lab, host):
    loss(lab, host, 0)
    heal(lab, host)
    rate(lab, host, 0)
    restore(lab, host)


def timed(seconds, start, end):
    """start() now and end() after `seconds` on a daemon thread (e.g. a 4 s partition:
    timed(4, lambda: partition(lab, 'h2'), lambda: heal(lab, 'h2'))). Returns the timer."""
    start()
    t = threading.Timer(float(seconds), end)
    t.daemon = True
    t.start()
    return t


def counters(lab, host):
    """Packets dropped so far by the host's loss and partition rules: {'loss': n, 'part': n}."""
    s = _state(lab)
    h = _host(s, host)
    out = {}
    for kind in ("loss", "part"):
        r = subprocess.run(["ip", "netns", "exec", s["switch"], "nft", "-j", "list", "table", "bridge",
                            _table(kind, h)], capture_output=True, text=True, timeout=30)
        n = 0
        if r.returncode == 0:
            for item in json.loads(r.stdout).get("nftables", []):
                rule = item.get("rule")
                if rule and any("drop" in e for e in rule.get("expr", [])):
                    n += sum(e["counter"]["packets"] for e in rule["expr"] if "counter" in e)
        out[kind] = n
    return out


def link_stats(lab, host):
    """Bytes and packets through the host's switch port: {'rx_packets', 'tx_packets', ...}."""
    s = _state(lab)
    h = _host(s, host)
    r = sh("ip", "-n", s["switch"], "-j", "-s", "link", "show", h["port"])
    st = json.loads(r.stdout)[0]["stats64"]
    return {"rx_packets": st["rx"]["packets"], "tx_packets": st["tx"]["packets"],
            "rx_bytes": st["rx"]["bytes"], "tx_bytes": st["tx"]["bytes"]}


def wait_gone(pid, timeout):
    deadline = time.monotonic() + timeout
    while pid_alive(pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    return not pid_alive(pid)


if __name__ == "__main__":
    sys.exit("use deploy/netlab")
