"""Hosts and placement of a multi-host run (`swarm up --hosts FILE`, `--netns`).

A hosts file of its own rather than a section of the scenario: the scenario
says what the experiment is, the hosts file where it runs, so one scenario
runs unchanged on one machine, on the namespace testbed and on a lab's
machines (and libs/scenario stays free of machine names):

    hosts:
      - {name: sim, address: 10.77.0.1, exec: "ssh -tt sim.lab"}   # real machine
      - {name: h1,  address: 10.77.0.2, exec: "ip netns exec vfnet-h2"}
    placement:                 # first matching pattern wins, in file order
      world: sim
      audit: sim
      discovery: sim           # the discovery server (--discovery server); default: the world's host
      "robot[1-4]/*": h1       # robot ids: N, [a-b], [a-b,c]; services: vision, controller, *
      "*": h1                  # everything not placed above

Every process must be placed (an unplaced one is an error, before anything
starts). Errors are `file:line: field: reason` (exit 2).
"""
import ipaddress
import os
import re
import shlex

from .errors import UsageError

NAME_RE = re.compile(r"^[A-Za-z][A-Za-z0-9_-]{0,31}$")
ROBOT_PATTERN = re.compile(r"^robot(\*|\d+|\[[0-9,\- ]+\])/(\*|vision|controller)$")
ROLES = ("world", "audit", "discovery")


class Host:
    def __init__(self, name, address, exec_prefix, line=0):
        self.name = name
        self.address = address
        self.exec = exec_prefix  # list of words; [] = this machine, as the launcher runs
        self.line = line

    @property
    def ssh(self):
        return bool(self.exec) and os.path.basename(self.exec[0]) == "ssh"

    def to_json(self):
        return {"name": self.name, "address": self.address, "exec": self.exec}


class Layout:
    """Hosts in file order and the placement rules [(pattern, host name, line)]."""

    def __init__(self, hosts, rules, source="--netns", line=1):
        self.hosts = hosts
        self.rules = rules
        self.source = source
        self.line = line  # of the placement section (or the file's first line)

    def host(self, name):
        return next(h for h in self.hosts if h.name == name)

    def place(self, process):
        """The Host of a process name ('world', 'audit', 'discovery', 'robot3/vision'), or None."""
        for pattern, host, _ in self.rules:
            if matches(pattern, process):
                return self.host(host)
        if process == "discovery":
            return self.place("world")
        return None


def _robot_ids(spec):
    """'*' -> None (any), '3' -> {3}, '[1-4,7]' -> {1,2,3,4,7}."""
    if spec == "*":
        return None
    if spec.isdigit():
        return {int(spec)}
    ids = set()
    for part in spec.strip("[]").split(","):
        part = part.strip()
        if "-" in part:
            a, b = (int(x) for x in part.split("-", 1))
            if a > b:
                raise ValueError(f"range {a}-{b} is empty")
            ids |= set(range(a, b + 1))
        elif part:
            ids.add(int(part))
    if not ids:
        raise ValueError("no robot ids")
    return ids


def check_pattern(pattern):
    """Raises ValueError when the pattern is not one placement understands."""
    if pattern in ROLES or pattern == "*":
        return
    m = ROBOT_PATTERN.match(pattern)
    if not m:
        raise ValueError("want world, audit, discovery, *, or robot<id|*|[a-b,..]>/<vision|controller|*>")
    _robot_ids(m.group(1))


def matches(pattern, process):
    if pattern == "*":
        return True
    if pattern in ROLES:
        return process == pattern
    m = ROBOT_PATTERN.match(pattern)
    p = re.match(r"^robot(\d+)/(\w+)$", process)
    if not m or not p:
        return False
    ids = _robot_ids(m.group(1))
    return (ids is None or int(p.group(1)) in ids) and m.group(2) in ("*", p.group(2))


# --- the file -----------------------------------------------------------------------------------

def _yaml():
    try:
        import yaml
    except ImportError:
        raise UsageError("reading a hosts file needs python3-yaml (scripts/setup installs it)")
    return yaml


def _err(path, node, field, reason):
    line = node.start_mark.line + 1 if node is not None else 1
    return UsageError(f"{path}:{line}: {field}: {reason}")


def _scalar(path, node, field):
    yaml = _yaml()
    if not isinstance(node, yaml.ScalarNode):
        raise _err(path, node, field, "want a single value")
    return node.value


def _mapping(path, node, field):
    yaml = _yaml()
    if not isinstance(node, yaml.MappingNode):
        raise _err(path, node, field, "want a mapping")
    seen = {}
    for k, v in node.value:
        key = _scalar(path, k, field)
        if key in seen:
            raise _err(path, k, f"{field}.{key}", f"given twice (first on line {seen[key]})")
        seen[key] = k.start_mark.line + 1
    return [(_scalar(path, k, field), k, v) for k, v in node.value]


def load(path):
    """The Layout of a hosts file; UsageError `file:line: field: reason` on anything wrong."""
    yaml = _yaml()
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        raise UsageError(f"hosts file '{path}': {e.strerror}")
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        raise UsageError(f"{path}:{mark.line + 1 if mark else 1}: (yaml): {getattr(e, 'problem', e)}")
    if root is None:
        raise UsageError(f"{path}:1: hosts: the file is empty")
    top = {k: (kn, v) for k, kn, v in _mapping(path, root, "(top)")}
    for k, (kn, _) in top.items():
        if k not in ("hosts", "placement"):
            raise _err(path, kn, k, "unknown key (want hosts, placement)")
    if "hosts" not in top:
        raise _err(path, root, "hosts", "missing")
    hnode = top["hosts"][1]
    if not isinstance(hnode, yaml.SequenceNode) or not hnode.value:
        raise _err(path, hnode, "hosts", "want a list of {name, address, exec}")
    hosts, addresses = [], {}
    for i, item in enumerate(hnode.value):
        field = f"hosts[{i}]"
        entry = {k: (kn, v) for k, kn, v in _mapping(path, item, field)}
        for k, (kn, _) in entry.items():
            if k not in ("name", "address", "exec"):
                raise _err(path, kn, f"{field}.{k}", "unknown key (want name, address, exec)")
        for k in ("name", "address"):
            if k not in entry:
                raise _err(path, item, f"{field}.{k}", "missing")
        name = _scalar(path, entry["name"][1], f"{field}.name")
        if not NAME_RE.match(name):
            raise _err(path, entry["name"][1], f"{field}.name", f"'{name}': letters, digits, _ or -, "
                                                                 "starting with a letter")
        if any(h.name == name for h in hosts):
            raise _err(path, entry["name"][1], f"{field}.name", f"'{name}' names two hosts")
        addr = _scalar(path, entry["address"][1], f"{field}.address")
        try:
            ip = ipaddress.IPv4Address(addr)
        except ValueError:
            raise _err(path, entry["address"][1], f"{field}.address", f"'{addr}' is not an IPv4 address")
        if ip.is_unspecified or ip.is_multicast or ip.is_loopback:
            raise _err(path, entry["address"][1], f"{field}.address",
                       f"{addr}: want the host's own unicast address (not loopback, 0.0.0.0 or multicast)")
        if addr in addresses:
            raise _err(path, entry["address"][1], f"{field}.address", f"{addr} is also {addresses[addr]}'s")
        addresses[addr] = name
        prefix = []
        if "exec" in entry:
            try:
                prefix = shlex.split(_scalar(path, entry["exec"][1], f"{field}.exec"))
            except ValueError as e:
                raise _err(path, entry["exec"][1], f"{field}.exec", str(e))
        hosts.append(Host(name, addr, prefix, item.start_mark.line + 1))
    rules = []
    line = 1
    if "placement" in top:
        line = top["placement"][0].start_mark.line + 1
        for pattern, kn, v in _mapping(path, top["placement"][1], "placement"):
            try:
                check_pattern(pattern)
            except ValueError as e:
                raise _err(path, kn, f"placement.{pattern}", str(e))
            host = _scalar(path, v, f"placement.{pattern}")
            if not any(h.name == host for h in hosts):
                raise _err(path, v, f"placement.{pattern}",
                           f"no host '{host}' (hosts: {', '.join(h.name for h in hosts)})")
            rules.append((pattern, host, kn.start_mark.line + 1))
    return Layout(hosts, rules, os.path.abspath(path), line)


def placement(layout, names):
    """{process name: Host} for every name; UsageError naming the first unplaced ones."""
    out, missing = {}, []
    for n in names:
        h = layout.place(n)
        if h is None:
            missing.append(n)
        else:
            out[n] = h
    if missing:
        raise UsageError(f"{layout.source}:{layout.line}: placement: no host for {', '.join(missing[:6])}"
                         + (" ..." if len(missing) > 6 else "") + ' (add a pattern, or "*": <host>)')
    return out


def netns_layout(lab_state, robots, per_host):
    """--netns: the world and audit on the lab's first host, then `per_host` robots per host."""
    hs = lab_state["hosts"]
    hosts = [Host(h["name"], h["address"], ["ip", "netns", "exec", h["ns"]]) for h in hs]
    rules = [("world", hs[0]["name"], 0), ("audit", hs[0]["name"], 0), ("discovery", hs[0]["name"], 0)]
    for i, k in enumerate(robots):
        rules.append((f"robot{k}/*", hs[1 + i // per_host]["name"], 0))
    return Layout(hosts, rules)


def netns_host_count(robots, per_host):
    return 1 + (len(robots) + per_host - 1) // per_host
