"""`swarm stop|start|restart|pause|resume <process>` and `swarm chaos`: faults
on a running swarm from the command line, carried out by its launcher
(faults.py; `swarm kill` stays the direct SIGKILL of cli.py)."""
import argparse

from . import faults
from .errors import EXIT_FAILED, EXIT_OK, UsageError

NAMES = ("stop", "start", "restart", "pause", "resume", "chaos")


def _positive(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number")
    if not 0 < v < 1e6:
        raise argparse.ArgumentTypeError(f"'{text}' must be > 0 (and < 1e6)")
    return v


def _seed(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not an integer")
    if not 0 <= v < 2 ** 63:
        raise argparse.ArgumentTypeError(f"seed {v} is outside [0, 2^63)")
    return v


def add_parsers(sub, common):
    helps = {"stop": "SIGTERM one process (SIGKILL after the launcher's --grace)",
             "start": "start a process that ended, as a new process (fresh DDS identity)",
             "restart": "SIGKILL one process and start it again",
             "pause": "SIGSTOP one process (SIGCONT after --duration, or on resume)",
             "resume": "SIGCONT a paused process"}
    for name, text in helps.items():
        p = sub.add_parser(name, help=text, parents=[common], description=text + "; recorded in faults.jsonl.")
        p.add_argument("process", help="<robot>/<service>, e.g. robot2/vision, or audit")
        if name == "pause":
            p.add_argument("--duration", type=_positive, help="wall seconds until SIGCONT (default: until resume)")
    ch = sub.add_parser("chaos", help="a bounded random campaign of kills on the running swarm", parents=[common],
                        description="Kill a random process matching --targets about --rate times a simulated "
                                    "second for --duration simulated seconds, from the world's seeded generator "
                                    "(--seed); each is started again --restart-delay s later. Recorded in "
                                    "faults.jsonl.")
    ch.add_argument("--rate", type=_positive, required=True, help="kills per simulated second")
    ch.add_argument("--seed", type=_seed, required=True, help="seed of the campaign's draws")
    ch.add_argument("--duration", type=_positive, required=True, help="simulated seconds from now")
    ch.add_argument("--targets", default="robot*/*",
                    help="process pattern with * and ? (default %(default)s: every vision and controller)")
    ch.add_argument("--restart-delay", type=float, default=0.5,
                    help="simulated seconds from a kill to the start (default %(default)s)")


def run(args, state):
    if args.command == "chaos":
        if not 0 <= args.restart_delay <= 3600:
            raise UsageError(f"--restart-delay {args.restart_delay:g}: want 0..3600 s")
        req = {"type": "chaos", "rate": args.rate, "seed": args.seed, "duration": args.duration,
               "targets": args.targets, "restart_delay": args.restart_delay}
    else:
        names = [p["name"] for p in state.get("processes", [])]
        if args.process not in names:
            raise UsageError(f"no process '{args.process}' in the running swarm (has: {', '.join(names)})")
        if args.process == "world" and args.command != "stop":
            raise UsageError("the world owns the clock: it is only stopped (swarm stop world) or killed")
        req = {"type": "act", "action": args.command, "target": args.process,
               "duration": getattr(args, "duration", None) or 0}
    if not faults.send_control(state, req):
        print("swarm: the running launcher has no control FIFO (an older launcher?)")
        return EXIT_FAILED
    if args.command in ("start", "restart"):
        old = next(p.get("pid") for p in state["processes"] if p["name"] == args.process)
        pid = faults.wait_pid_change(args.state, args.process, old)
        if pid is None:
            print(f"swarm: {args.process} did not start within 10 s (see the launcher's output)")
            return EXIT_FAILED
        print(f"swarm: {args.process} started again, pid {pid}")
    else:
        print(f"swarm: {args.command} {getattr(args, 'process', None) or args.targets}: sent to the launcher")
    return EXIT_OK
