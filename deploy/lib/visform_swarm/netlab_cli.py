"""Command line of deploy/netlab (the module netlab does the work)."""
import argparse
import json
import os
import sys
import time

from . import netlab
from .errors import EXIT_FAILED, EXIT_OK, EXIT_USAGE
from .argtypes import positive


def rate_value(text):
    """8000000, 8mbit, 500kbit, 1gbit -> bits per second."""
    t = text.strip().lower()
    for suffix, mul in (("gbit", 1e9), ("mbit", 1e6), ("kbit", 1e3), ("bit", 1)):
        if t.endswith(suffix):
            t, m = t[: -len(suffix)], mul
            break
    else:
        m = 1
    try:
        v = float(t) * m
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a rate (e.g. 8mbit, 500kbit, 2000000)")
    if v < 0:
        raise argparse.ArgumentTypeError(f"'{text}' must be >= 0")
    return int(v)


def percent(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number")
    if not 0 <= v <= 100:
        raise argparse.ArgumentTypeError(f"{v:g} % is outside [0, 100]")
    return v


def hosts_count(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not an integer")
    if not 1 <= v <= netlab.MAX_HOSTS:
        raise argparse.ArgumentTypeError(f"{v} hosts: want 1..{netlab.MAX_HOSTS}")
    return v


def parser():
    p = argparse.ArgumentParser(prog="netlab", description="Network-namespace hosts on one bridge, with link "
                                "faults (README: Multi-host experiments). Needs root.",
                                epilog="exit codes: 0 done, 1 a command failed, 2 bad usage")
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--lab", default=netlab.DEFAULT_LAB, help="lab name (default %(default)s)")
    sub = p.add_subparsers(dest="command", metavar="{up,down,status,fault}")
    sub.required = True
    u = sub.add_parser("up", parents=[common], help="create N hosts",
                       description="Create namespaces <lab>-h1..hN (10.77.0.1..N/24) on a bridge in <lab>-sw; "
                                   "print a hosts file for `swarm up --hosts`.")
    u.add_argument("n", type=hosts_count, help="number of hosts")
    u.add_argument("--hosts-out", help="write the hosts file there instead of printing it")
    sub.add_parser("down", parents=[common], help="remove the lab",
                   description="Remove the lab's namespaces and everything still running in them.")
    s = sub.add_parser("status", parents=[common], help="hosts, faults and link counters")
    s.add_argument("--json", action="store_true")
    f = sub.add_parser("fault", parents=[common], help="a link fault on one host",
                       description="loss PERCENT, rate BITS (8mbit, 0 = none), cut, restore, "
                                   "partition [--peers h1,h3] [--duration S], heal, clear")
    f.add_argument("host", help="h<i>, i or the host's address")
    f.add_argument("action", choices=["loss", "rate", "cut", "restore", "partition", "heal", "clear"])
    f.add_argument("value", nargs="?", help="loss: percent; rate: bits per second")
    f.add_argument("--peers", help="partition: only from these hosts (comma separated)")
    f.add_argument("--duration", type=positive, help="undo the fault after this many seconds (waits)")
    return p


def cmd_up(args):
    state = netlab.up(args.n, args.lab, say=lambda m: print(f"netlab: {m}", file=sys.stderr))
    text = netlab.hosts_yaml(state)
    if args.hosts_out:
        with open(args.hosts_out, "w") as f:
            f.write(text)
        print(f"netlab: {args.n} hosts up in lab '{args.lab}'; hosts file {args.hosts_out}")
    else:
        sys.stdout.write(text)
    return EXIT_OK


def cmd_down(args):
    found = netlab.down(args.lab)
    print(f"netlab: lab '{args.lab}' " + ("removed" if found else "was not there"))
    return EXIT_OK


def cmd_status(args):
    s = netlab.read_state(args.lab)
    if s is None:
        print(f"netlab: no lab '{args.lab}'", file=sys.stderr)
        return EXIT_FAILED
    rows = []
    for h in s["hosts"]:
        row = dict(h, drops=netlab.counters(args.lab, h["name"]), link=netlab.link_stats(args.lab, h["name"]))
        rows.append(row)
    if args.json:
        print(json.dumps(dict(s, hosts=rows), indent=2))
        return EXIT_OK
    print(f"lab {s['lab']}  switch {s['switch']}  owner {s.get('owner_pid') or '-'}  created {s['created_utc']}")
    for r in rows:
        print(f"  {r['name']:<5} {r['address']:<12} ns {r['ns']:<14} rx {r['link']['rx_packets']:>8} "
              f"tx {r['link']['tx_packets']:>8} dropped loss {r['drops']['loss']} partition {r['drops']['part']}")
    return EXIT_OK


def cmd_fault(args):
    lab, h, a = args.lab, args.host, args.action
    if a in ("loss", "rate") and args.value is None:
        raise argparse.ArgumentTypeError(f"{a} needs a value")
    if a == "loss":
        start, end = (lambda: netlab.loss(lab, h, percent(args.value))), (lambda: netlab.loss(lab, h, 0))
    elif a == "rate":
        start, end = (lambda: netlab.rate(lab, h, rate_value(args.value))), (lambda: netlab.rate(lab, h, 0))
    elif a == "partition":
        peers = args.peers.split(",") if args.peers else None
        start, end = (lambda: netlab.partition(lab, h, peers)), (lambda: netlab.heal(lab, h))
    elif a == "cut":
        start, end = (lambda: netlab.cut(lab, h)), (lambda: netlab.restore(lab, h))
    else:
        start, end = {"restore": lambda: netlab.restore(lab, h), "heal": lambda: netlab.heal(lab, h),
                      "clear": lambda: netlab.clear(lab, h)}[a], None
    start()
    print(f"netlab: {a} {args.value or ''} on {h}".rstrip())
    if args.duration and end:
        time.sleep(args.duration)
        end()
        print(f"netlab: {a} on {h} undone after {args.duration:g} s")
    return EXIT_OK


def main(argv):
    p = parser()
    args = p.parse_args(argv)
    try:
        return {"up": cmd_up, "down": cmd_down, "status": cmd_status, "fault": cmd_fault}[args.command](args)
    except argparse.ArgumentTypeError as e:
        print(f"netlab: {e}", file=sys.stderr)
        return EXIT_USAGE
    except netlab.NetlabError as e:
        print(f"netlab: {e}", file=sys.stderr)
        # a host or lab that does not exist is bad usage; a failing ip/nft/tc is a failure
        return EXIT_USAGE if str(e).startswith(("no host", "no network lab", "host ", "lab name", "lab '")) \
            else EXIT_FAILED
    except PermissionError as e:
        print(f"netlab: {e} (needs root)", file=sys.stderr)
        return EXIT_FAILED

