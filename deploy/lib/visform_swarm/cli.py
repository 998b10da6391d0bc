"""Command line of deploy/swarm: up, status, down, kill."""
import argparse
import json
import os
import signal
import sys
import time

from . import faultcmd, run, scenario, security
from . import state as statefile
from .errors import EXIT_FAILED, EXIT_OK, EXIT_USAGE, UsageError
from .procs import utc_now
from .argtypes import positive


def domain(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not an integer")
    if not 0 <= v <= 232:
        raise argparse.ArgumentTypeError(f"domain {v} is outside [0, 232]")
    return v


def delay(text):
    parts = text.split(":")
    try:
        v = [float(x) for x in parts]
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}': want MS or MS:JITTER_MS")
    if len(v) > 2 or any(not 0 <= x <= 10000 for x in v):
        raise argparse.ArgumentTypeError(f"'{text}': want MS or MS:JITTER_MS, each in [0, 10000]")
    return (v[0], v[1] if len(v) == 2 else 0.0)


def per_host(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not an integer")
    if v < 1:
        raise argparse.ArgumentTypeError(f"{v} robots per host: want >= 1")
    return v


def default_domain():
    env = os.environ.get("VISFORM_DOMAIN", "")
    try:
        return domain(env) if env else 42
    except argparse.ArgumentTypeError as e:
        raise UsageError(f"VISFORM_DOMAIN: {e}")


def parser():
    state_help = "state file of the running swarm (default: $VISFORM_SWARM_STATE or %s)" % statefile.default_path()
    p = argparse.ArgumentParser(prog="swarm", description="Start, watch and stop a visform experiment.",
                                epilog="exit codes: 0 done, 1 failed, 2 bad usage, 124 cut short by up --timeout, "
                                       "130 interrupted (Ctrl-C, swarm down); deploy/swarm.md")
    p.add_argument("--state", default=statefile.default_path(), help=state_help)
    # --state is accepted after the command too (`swarm up --state F ...`); SUPPRESS keeps a
    # subcommand without it from overwriting the value given before the command.
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--state", default=argparse.SUPPRESS, help=state_help)
    sub = p.add_subparsers(dest="command",
                           metavar="{up,keys,status,down,kill,stop,start,restart,pause,resume,chaos}")
    sub.required = True

    up = sub.add_parser("up", help="run a scenario", parents=[common],
                        description="Start the audit, every robot's services and the world; show progress; "
                                    "stop everything when the world ends (or on Ctrl-C); write the run folder "
                                    "(logs/, processes.json, audit.json, the world's outputs and plots).")
    up.add_argument("scenario", help="scenario YAML file")
    up.add_argument("--out", help="run folder (default runs/<scenario>-<UTC time>/)")
    up.add_argument("--mode", choices=["lockstep", "realtime"], help="default: the scenario's world.mode")
    up.add_argument("--measure", choices=["vision", "oracle"], default="vision",
                    help="vision: vision services measure from frames; oracle: the world publishes exact "
                         "observations and no vision process runs (default %(default)s)")
    up.add_argument("--build", default=os.environ.get("VISFORM_BUILD_DIR", os.path.join(run.repo_root(), "build")),
                    help="build folder with bin/ (default: $VISFORM_BUILD_DIR or %(default)s)")
    up.add_argument("--domain", type=domain, help="DDS domain id (default: $VISFORM_DOMAIN or 42)")
    up.add_argument("--sched", choices=["batch", "fifo", "normal"], default=os.environ.get("VISFORM_SCHED") or "batch",
                    help="lockstep scheduling of the world and services: batch (SCHED_BATCH), fifo (SCHED_FIFO "
                         "priority 1 behind a spin watchdog, needs root or RLIMIT_RTPRIO: faster, but other "
                         "processes then share ~5%% of the CPU until the run ends; for benchmarks and unattended "
                         "runs) or normal (default: $VISFORM_SCHED or %(default)s; realtime mode always runs normal)")
    up.add_argument("--grace", type=positive, default=5.0,
                    help="seconds between SIGTERM and SIGKILL when stopping (default %(default)s)")
    up.add_argument("--timeout", type=positive,
                    help="stop the run after this many wall seconds; a run stopped so is cut short: exit 124")
    up.add_argument("--no-audit", action="store_true", help="do not run the isolation audit")
    up.add_argument("--no-plots", action="store_true",
                    help="no post-processing: neither scripts/plot_run (the PNG plots) nor, for vision runs, "
                         "scripts/vision_errors (vision_errors.{csv,json,png}); run them later by hand")
    up.add_argument("--secure", metavar="DIR",
                    help="DDS Security with the files of `swarm keys` in DIR (checked before anything starts; "
                         "docs/security.md)")
    up.add_argument("--hosts", help="hosts file: run the processes on several hosts (README: Multi-host "
                                    "experiments; deploy/lib/visform_swarm/hosts.py)")
    up.add_argument("--netns", type=per_host, nargs="?", const=1, metavar="K",
                    help="run on a network-namespace testbed made for this run: the world and audit on one "
                         "host, K robots' services per further host (default K=1); needs root")
    up.add_argument("--discovery", choices=["simple", "server"], default="simple",
                    help="multi-host discovery: simple (initial peers, N^2) or server (a Fast DDS discovery "
                         "server on the world's host, N) (default %(default)s)")
    up.add_argument("--delay", type=delay, metavar="MS[:JITTER]",
                    help="realtime: the world applies every robot's commands MS ms after they arrive, "
                         "with a seeded normal jitter of std dev JITTER ms (a link delay where the kernel "
                         "has no netem; README: Multi-host experiments)")
    up.add_argument("--dry-run", action="store_true", help="print the commands and exit")
    up.add_argument("-q", "--quiet", action="store_true", help="no progress lines")

    ky = sub.add_parser("keys", help="make the DDS Security files of a scenario (openssl)", parents=[common],
                        description="An identity CA and a permissions CA, a certificate, key and signed "
                                    "permissions document per process of the scenario, and the signed governance "
                                    "document, in DIR; for `swarm up --secure DIR` (docs/security.md).")
    ky.add_argument("scenario", help="scenario YAML file")
    ky.add_argument("--out", required=True, metavar="DIR", help="folder to write (created; must be empty or absent)")
    ky.add_argument("--protection", choices=security.PROTECTIONS, default="sign",
                    help="sign: discovery, liveliness and every RTPS message signed; encrypt: discovery and "
                         "sample data encrypted as well (default %(default)s)")
    ky.add_argument("--days", type=positive, default=365, help="validity of the certificates (default %(default)s)")
    ky.add_argument("--build", default=os.environ.get("VISFORM_BUILD_DIR", os.path.join(run.repo_root(), "build")),
                    help="build folder with bin/ (default: $VISFORM_BUILD_DIR or %(default)s)")

    st = sub.add_parser("status", help="processes and sim time of the running swarm", parents=[common],
                        description="Show the running swarm's processes (alive or not) and the world's sim time.")
    st.add_argument("--json", action="store_true", help="print JSON")

    dn = sub.add_parser("down", help="stop the running swarm", parents=[common],
                        description="Ask the running launcher to stop everything cleanly (as Ctrl-C does); if "
                                    "the launcher is gone, stop its processes directly.")
    dn.add_argument("--wait", type=positive, default=60.0,
                    help="seconds to wait for the launcher to finish (default %(default)s)")

    kl = sub.add_parser("kill", help="kill -9 one process of the running swarm", parents=[common],
                        description="Send SIGKILL to one process (e.g. robot2/vision, robot1/controller, world, "
                                    "audit); the launcher records it in processes.json.")
    kl.add_argument("process", help="<robot>/<service>, e.g. robot2/vision, or world, audit")
    faultcmd.add_parsers(sub, common)
    return p


def load_running(path):
    s = statefile.read(path)
    if s is None:
        raise UsageError(f"no swarm is running (no state file {path})")
    return s


def cmd_status(args):
    s = load_running(args.state)
    launcher = statefile.pid_alive(s.get("launcher_pid"))
    procs = [dict(p, alive=statefile.pid_alive(p.get("pid"))) for p in s.get("processes", [])]
    world = run.read_json(os.path.join(s["run_dir"], "status.json"))
    if args.json:
        print(json.dumps({"launcher_pid": s.get("launcher_pid"), "launcher_alive": launcher,
                          "run_dir": s["run_dir"], "scenario": s.get("scenario"), "processes": procs,
                          "world_status": world,
                          "hosts": run.read_json(os.path.join(s["run_dir"], "hosts.json"))}, indent=2))
        return EXIT_OK
    print(f"swarm {s.get('scenario')}  run {s['run_dir']}  launcher {s.get('launcher_pid')} "
          f"{'alive' if launcher else 'GONE'}  domain {s.get('domain')}")
    if world:
        print(f"world: {world.get('state')}  t={float(world.get('t', 0)):.2f}/{float(world.get('duration', 0)):.1f} s"
              f"  x{float(world.get('rtf', 0)):.2f} real time  alive robots {world.get('alive')}"
              f"  dead {world.get('dead')}")
    placed = (run.read_json(os.path.join(s["run_dir"], "hosts.json")) or {}).get("placement", {})
    for p in procs:
        host = f"  on {placed[p['name']]}" if p["name"] in placed else ""
        print(f"  {p['name']:<22} pid {p.get('pid')!s:>7}  {'alive' if p['alive'] else 'dead'}{host}")
    return EXIT_OK


def cmd_down(args):
    s = load_running(args.state)
    pid = s.get("launcher_pid")
    if statefile.pid_alive(pid):
        os.kill(pid, signal.SIGTERM)
        deadline = time.monotonic() + args.wait
        while statefile.pid_alive(pid) and time.monotonic() < deadline:
            time.sleep(0.1)
        if statefile.pid_alive(pid):
            print(f"swarm: launcher {pid} still running after {args.wait:g} s", file=sys.stderr)
            return EXIT_FAILED
        print(f"swarm: stopped (run folder {s['run_dir']})")
        return EXIT_OK
    # The launcher died: stop what it left behind, group by group.
    for p in s.get("processes", []):
        if statefile.pid_alive(p.get("pid")):
            for sig in (signal.SIGTERM, signal.SIGKILL):
                try:
                    os.killpg(p["pid"], sig)
                except (ProcessLookupError, PermissionError):
                    break
                time.sleep(1.0 if sig == signal.SIGTERM else 0)
                if not statefile.pid_alive(p["pid"]):
                    break
    try:
        os.remove(args.state)
    except FileNotFoundError:
        pass
    print(f"swarm: launcher was gone; stopped its leftover processes (run folder {s['run_dir']})")
    return EXIT_OK


def cmd_kill(args):
    s = load_running(args.state)
    match = [p for p in s.get("processes", []) if p["name"] == args.process]
    if not match:
        names = ", ".join(p["name"] for p in s.get("processes", []))
        raise UsageError(f"no process '{args.process}' in the running swarm (has: {names})")
    p = match[0]
    if not statefile.pid_alive(p.get("pid")):
        print(f"swarm: {p['name']} (pid {p.get('pid')}) is not running", file=sys.stderr)
        return EXIT_FAILED
    with open(os.path.join(s["run_dir"], "kills.jsonl"), "a") as f:
        f.write(json.dumps({"name": p["name"], "pid": p["pid"], "time_utc": utc_now(), "by": "swarm kill"}) + "\n")
    try:
        os.killpg(p["pid"], signal.SIGKILL)
    except ProcessLookupError:
        pass
    print(f"swarm: killed {p['name']} (pid {p['pid']}) with SIGKILL")
    return EXIT_OK


def cmd_up(args):
    if args.sched not in ("batch", "fifo", "normal"):  # a default from $VISFORM_SCHED skips argparse's check
        raise UsageError(f"VISFORM_SCHED='{args.sched}': want batch, fifo or normal")
    if args.out and os.path.exists(args.out) and not os.path.isdir(args.out):
        raise UsageError(f"--out {args.out}: exists and is not a folder")
    if not os.path.isdir(os.path.join(args.build, "bin")):
        raise UsageError(f"build folder '{args.build}' has no bin/ (build first, or pass --build DIR)")
    info = scenario.load(args.scenario, args.build)
    for line in scenario.feasibility_warnings(info.path, args.build):
        print(f"swarm: WARNING: {line}", file=sys.stderr)
    opt = run.Options(scenario=args.scenario, out=args.out, mode=args.mode, measure=args.measure,
                      build=os.path.abspath(args.build),
                      domain=args.domain if args.domain is not None else default_domain(),
                      sched=args.sched, grace=args.grace, timeout=args.timeout, audit=not args.no_audit, state_path=args.state,
                      plots=not args.no_plots, dry_run=args.dry_run, quiet=args.quiet, secure=args.secure,
                      hosts=args.hosts, netns=args.netns, discovery=args.discovery,
                      delay=args.delay)
    if args.discovery == "server" and not (args.hosts or args.netns):
        raise UsageError("--discovery server is for multi-host runs (--hosts or --netns)")
    if args.secure and args.discovery == "server":
        # Fast DDS 2.9 cannot combine a discovery server with DDS Security
        raise UsageError("--secure with --discovery server: Fast DDS 2.9 cannot combine them; "
                         "use --discovery simple (initial peers)")
    return run.up(info, opt)


def cmd_keys(args):
    if os.path.exists(args.out) and (not os.path.isdir(args.out) or os.listdir(args.out)):
        raise UsageError(f"--out {args.out}: exists and is not an empty folder")
    info = scenario.load(args.scenario, args.build)
    m = security.make_keys(info, args.out, os.path.abspath(args.build), args.protection, int(args.days))
    print(f"swarm: keys for {len(m['participants'])} processes of {info.name} in {args.out} "
          f"(protection {m['protection']}, valid until {m['not_after_utc']})")
    return EXIT_OK


def main(argv):
    args = parser().parse_args(argv)  # bad usage: argparse prints it and exits 2
    try:
        commands = {"up": cmd_up, "keys": cmd_keys, "status": cmd_status, "down": cmd_down, "kill": cmd_kill}
        commands.update({name: lambda a: faultcmd.run(a, load_running(a.state)) for name in faultcmd.NAMES})
        return commands[args.command](args)
    except UsageError as e:
        print(f"swarm: {e}", file=sys.stderr)
        return EXIT_USAGE
