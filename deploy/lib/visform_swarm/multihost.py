"""`swarm up --hosts FILE` / `--netns [K]`: the launcher's multi-host part.

setup() places every planned process on a host, writes one Fast DDS profile
per host (profiles.py) into <run>/hosts/, prefixes each command with its
host's `exec` (ip netns exec ..., ssh ...) and the VISFORM_* variables, adds
the discovery server when asked, and records the layout in <run>/hosts.json.
With --netns it first builds a namespace lab owned by the launcher
(netlab.py): removed at the end, and by a reaper if the launcher is killed.

Logs: every process's stdout/stderr comes back through its exec prefix into
<run>/logs/ on the launcher's machine. Files a process writes itself (the
world's outputs, the vision logs) land in the same paths on its host:
namespaces share the file system; for ssh hosts, finish() copies <run>/
back with scp (the run folder's path must be writable on every ssh host).
"""
import json
import os
import shlex
import shutil
import subprocess

from . import hosts as hostsmod
from . import netlab, profiles
from .errors import UsageError
from .procs import Child

# VISFORM_DDS_SECURITY: a secure run's key folder must be at the same path on an ssh host.
ENV_KEYS = ("VISFORM_DOMAIN", "VISFORM_SCHED", "VISFORM_DDS_LOG", "VISFORM_NET_DELAY", "VISFORM_DDS_LOSSY",
            "VISFORM_DDS_SECURITY", "VISFORM_INITIAL_PEERS_RANGE")


class MultiHost:
    def __init__(self, layout, where, lab=None):
        self.layout = layout
        self.where = where  # {process name: Host}
        self.lab = lab      # netlab state when the launcher made the lab

    def finish(self, run_dir, say):
        """Copies ssh hosts' files back and removes the launcher's own lab."""
        for h in {h.name: h for h in self.where.values() if h.ssh}.values():
            target = h.exec[-1]
            r = subprocess.run(["scp", "-r", "-q", f"{target}:{os.path.abspath(run_dir)}/.", run_dir],
                               capture_output=True, text=True, timeout=600)
            if r.returncode != 0:
                say(f"copying {h.name}'s files back failed: {r.stderr.strip()}")
        if self.lab:
            netlab.down(self.lab["lab"])
            say(f"network lab '{self.lab['lab']}' removed")


def _wrap(child, host, env, profile):
    assign = [f"{k}={env[k]}" for k in ENV_KEYS if env.get(k)]
    if profile:
        assign.append(f"VISFORM_DDS_PROFILE={profile}")
    cmd = ["env"] + assign + child.command
    if host.ssh:  # ssh joins its words with spaces for the remote shell
        cmd = [shlex.quote(c) for c in cmd]
    child.command = host.exec + cmd
    child.env = dict(env, **({"VISFORM_DDS_PROFILE": profile} if profile else {}))
    child.host = host.name
    child.ssh = host.ssh


def _push_to_ssh_hosts(run_dir, info, where, say):
    for h in {h.name: h for h in where.values() if h.ssh}.values():
        target = h.exec[-1]
        d = os.path.abspath(run_dir)
        for cmd in (["ssh", target, "mkdir", "-p", shlex.quote(d + "/logs"), shlex.quote(d + "/hosts")],
                    ["scp", "-q", "-r", d + "/hosts", f"{target}:{d}/"]):
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
            if r.returncode != 0:
                raise UsageError(f"host {h.name}: {' '.join(cmd)}: {r.stderr.strip()}")
        say(f"host {h.name}: profiles copied to {target}:{d}/hosts (the scenario and build must be there "
            f"at the same paths: {info.path})")


def lab_name(domain):
    return f"vfs{os.getpid() % 100000}d{domain}"


def setup(info, opt, run_dir, children, say):
    """None without --hosts/--netns; else a MultiHost (children wrapped in place)."""
    if not getattr(opt, "hosts", None) and not getattr(opt, "netns", None):
        return None
    if opt.hosts and opt.netns:
        raise UsageError("--hosts and --netns: choose one")
    discovery = getattr(opt, "discovery", "simple") or "simple"
    lab = None
    if opt.netns:
        if os.geteuid() != 0:
            raise UsageError("--netns needs root (ip netns)")
        n = hostsmod.netns_host_count(info.robots, opt.netns)
        if opt.dry_run:
            lab_view = netlab.plan_state(n, lab_name(opt.domain))
        else:
            lab = lab_view = netlab.up(n, lab_name(opt.domain), owner_pid=os.getpid(), say=say)
            netlab.spawn_reaper(lab["lab"])
        layout = hostsmod.netns_layout(lab_view, info.robots, opt.netns)
        hs = lab_view["hosts"]
        say(f"network lab '{lab_view['lab']}': {n} namespace hosts on a bridge ({hs[0]['address']}.."
            f"{hs[-1]['address']}), world and audit on {hs[0]['name']}, {opt.netns} robot(s) per host")
    else:
        layout = hostsmod.load(opt.hosts)
    names = [c.name for c in children] + (["discovery"] if discovery == "server" else [])
    try:
        where = hostsmod.placement(layout, names)
        hosts_dir = os.path.join(run_dir, "hosts")
        paths = profiles.write_profiles(hosts_dir, layout, where, discovery, secure=bool(getattr(opt, "secure", None)))
        base_env = dict(children[0].env) if children else dict(os.environ)
        if discovery == "server":
            srv = where["discovery"]
            tool = shutil.which("fastdds")
            if not tool:
                raise UsageError("--discovery server needs `fastdds` (Debian's fastdds-tools; scripts/setup)")
            children.insert(0, Child("discovery", "discovery",
                                     [tool, "discovery", "-i", "0", "-l", srv.address, "-p",
                                      str(profiles.SERVER_PORT), "-x", paths["discovery"]],
                                     os.path.join(run_dir, "logs", "discovery.log"), base_env))
        for c in children:
            # Links between hosts may lose packets (and netlab's faults do): frames and pan go
            # reliable with prompt repair (libs/dds qos::image; VISFORM_DDS_LOSSY=0 turns it off).
            c.env = dict(c.env)
            c.env.setdefault("VISFORM_DDS_LOSSY", "1")
            _wrap(c, where[c.name], c.env, paths.get(c.name) if c.name != "discovery" else None)
        record = {"source": layout.source, "discovery": discovery, "lab": lab["lab"] if lab else None,
                  "hosts": [h.to_json() for h in layout.hosts],
                  "placement": {c.name: where[c.name].name for c in children},
                  "participants_per_host": {h.name: sum(1 for n, w in where.items() if w is h and n != "discovery")
                                            for h in layout.hosts},
                  "max_initial_peers_range": profiles.peer_range(
                      {h.name: sum(1 for n, w in where.items() if w is h and n != "discovery") for h in layout.hosts}),
                  "rtps_ports": profiles.rtps_ports(opt.domain, 0)}
        with open(os.path.join(run_dir, "hosts.json"), "w") as f:
            json.dump(record, f, indent=2)
            f.write("\n")
        if not opt.dry_run:
            _push_to_ssh_hosts(run_dir, info, where, say)
    except BaseException:
        if lab:
            netlab.down(lab["lab"])
        raise
    return MultiHost(layout, where, lab)
