"""Network-fault runs on the namespace testbed: a swarm run with link faults
applied at simulated times, and what a run folder says about each robot's link.

Shared by scripts/net_bench (`faults`) and tests/integration/swarm_netfaults_test.py.

    sched = SimTimeSchedule(run_dir)           # watches <run>/status.json
    sched.at(8.0, lambda: netlab.partition(lab, "h3"), lambda: netlab.heal(lab, "h3"), hold=4.0)
    sched.start(); ... swarm up ...; sched.stop()
    link_report(run_dir, lab, {2: "h3", 3: "h4"}, drops_before, stats_before)

In realtime simulated time runs at wall speed, so a fault of `hold` seconds
is held that long on the wall clock from the simulated time `at` on.
"""
import json
import os
import threading
import time

from . import netlab

BAND = 0.05   # summary.hpp kSettleEll / kSettleAlpha
HOLD = 1.0    # band.hpp kFirstSettleHold


def _read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


class SimTimeSchedule:
    """Runs start() of each fault when the world's status.json passes `at` (sim s), end() `hold`
    wall seconds later; records wall and sim times of both in .log. stop() ends every fault still on."""

    def __init__(self, run_dir, poll=0.01):
        self.status = os.path.join(run_dir, "status.json")
        self.poll = poll
        self.items = []
        self.log = []
        self._stop = threading.Event()
        self._thread = None

    def at(self, t, start, end=None, hold=0.0, label=""):
        self.items.append({"t": float(t), "start": start, "end": end, "hold": float(hold), "label": label,
                           "state": "due"})

    def _sim_t(self):
        return _read_json(self.status).get("t")

    def _run(self):
        while not self._stop.is_set():
            now = time.monotonic()
            t = self._sim_t()
            for it in self.items:
                if it["state"] == "due" and t is not None and t >= it["t"]:
                    it["start"]()
                    it["state"], it["since"] = "on", now
                    self.log.append({"label": it["label"], "what": "start", "sim_t": t, "wall": time.time()})
                elif it["state"] == "on" and now - it["since"] >= it["hold"]:
                    if it["end"]:
                        it["end"]()
                    it["state"] = "done"
                    self.log.append({"label": it["label"], "what": "end", "sim_t": self._sim_t(),
                                     "wall": time.time()})
            if all(it["state"] == "done" for it in self.items):
                return
            self._stop.wait(self.poll)

    def start(self):
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def stop(self):
        self._stop.set()
        if self._thread:
            self._thread.join(timeout=5)
        for it in self.items:
            if it["state"] == "on" and it["end"]:
                it["end"]()
                it["state"] = "done"


def snapshot(lab, hosts):
    """Drop counters and link counters of these hosts now (to subtract later)."""
    return {h: {"drops": netlab.counters(lab, h), "link": netlab.link_stats(lab, h)} for h in hosts}


def percentile(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(q * len(xs)))] if xs else None


def robot_latencies_ms(run_dir):
    """Frame published -> the first command computed from it applied, per robot [ms]
    (the world's timing.csv joined with each controller's --trace, one steady clock)."""
    frames, applied = {}, {}
    path = os.path.join(run_dir, "timing.csv")
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        next(f, None)
        for line in f:
            robot, event, stamp, mono = line.strip().split(",")
            (frames if event == "frame" else applied).setdefault((int(robot), int(stamp)), int(mono))
    out = {}
    logs = os.path.join(run_dir, "logs")
    for name in os.listdir(logs) if os.path.isdir(logs) else []:
        if not name.endswith("-commands.csv"):
            continue
        robot = int(name[len("robot"):name.index("-")])
        first = {}
        with open(os.path.join(logs, name)) as f:
            next(f, None)
            for line in f:
                try:
                    cmd, frame = (int(x) for x in line.strip().split(","))
                except ValueError:
                    continue  # a line cut by a kill
                first[frame] = min(cmd, first.get(frame, cmd))
        for frame, cmd in first.items():
            if (robot, frame) in frames and (robot, cmd) in applied:
                out.setdefault(robot, []).append((applied[(robot, cmd)] - frames[(robot, frame)]) * 1e-6)
    return out


def frames_drawn(run_dir):
    """Frames the world published per robot (timing.csv, realtime)."""
    out = {}
    path = os.path.join(run_dir, "timing.csv")
    if os.path.exists(path):
        with open(path) as f:
            next(f, None)
            for line in f:
                parts = line.split(",")
                if len(parts) == 4 and parts[1] == "frame":
                    out[int(parts[0])] = out.get(int(parts[0]), 0) + 1
    return out


def frames_handled(run_dir, robot):
    """Frames robot's vision service answered (distinct frame times in its observations log)."""
    path = os.path.join(run_dir, "logs", f"robot{robot}-observations.csv")
    if not os.path.exists(path):
        return None
    seen = set()
    with open(path) as f:
        next(f, None)
        for line in f:
            seen.add(line.split(",", 1)[0])
    return len(seen)


def errors(run_dir):
    """errors.csv as {robot: [(t, e1, e2), ...]}."""
    path = os.path.join(run_dir, "errors.csv")
    out = {}
    if not os.path.exists(path):
        return out
    with open(path) as f:
        head = f.readline().strip().split(",")
        cols = [(i, int(h.split("_")[1]), h.split("_")[0]) for i, h in enumerate(head) if "_" in h]
        for line in f:
            v = line.strip().split(",")
            if len(v) != len(head):
                continue
            t = float(v[0])
            row = {}
            for i, k, which in cols:
                row.setdefault(k, [0.0, 0.0])[0 if which == "e1" else 1] = float(v[i])
            for k, (e1, e2) in row.items():
                out.setdefault(k, []).append((t, e1, e2))
    return out


def settled_from(series, after, band=BAND, hold=HOLD):
    """First t >= after from which |e1|, |e2| stay inside the band for `hold` s (or to the end
    of the run, if that is at least hold/2 later), or None."""
    start = None
    for t, e1, e2 in series:
        if t < after:
            continue
        if abs(e1) < band and abs(e2) < band:
            if start is None:
                start = t
            if t - start >= hold:
                return start
        else:
            start = None
    if start is not None and series and series[-1][0] - start >= hold / 2:
        return start
    return None


def in_band_at_end(series, seconds=1.0, band=BAND):
    if not series:
        return False
    end = series[-1][0]
    return all(abs(e1) < band and abs(e2) < band for t, e1, e2 in series if t >= end - seconds)


def world_events(run_dir):
    """events.json's dead and revived events: [(t, kind, robots)]."""
    ev = _read_json(os.path.join(run_dir, "events.json"))
    items = ev.get("events", ev) if isinstance(ev, dict) else ev
    out = []
    for e in items if isinstance(items, list) else []:
        if e.get("kind") in ("dead", "revived"):
            out.append((e.get("t"), e["kind"], e.get("robots", [])))
    return out


def link_report(run_dir, lab, robot_hosts, before):
    """Per robot (robot_hosts: {robot: host}): packets through its link and dropped by the loss and
    partition rules since `before` (snapshot()), frames drawn and answered, latency p50/p99."""
    lat = robot_latencies_ms(run_dir)
    drawn = frames_drawn(run_dir)
    rows = {}
    for k, h in sorted(robot_hosts.items()):
        d, l0 = netlab.counters(lab, h), netlab.link_stats(lab, h)
        b = before[h]
        # rx: what the host sent into the switch (counted before the drop rules); tx: what the
        # switch passed on to the host (after them). Offered = rx + tx + dropped on the way in.
        rx = l0["rx_packets"] - b["link"]["rx_packets"]
        tx = l0["tx_packets"] - b["link"]["tx_packets"]
        lost = d["loss"] - b["drops"]["loss"]
        parted = d["part"] - b["drops"]["part"]
        handled = frames_handled(run_dir, k)
        n = drawn.get(k)
        xs = lat.get(k, [])
        rows[k] = {"host": h, "packets": rx + tx, "dropped_loss": lost, "dropped_partition": parted,
                   "packet_loss": lost / (rx + tx) if rx + tx else None,
                   "frames_drawn": n, "frames_answered": handled,
                   "frame_loss": 1 - handled / n if n and handled is not None else None,
                   "lat_p50_ms": percentile(xs, 0.5), "lat_p99_ms": percentile(xs, 0.99), "lat_samples": len(xs)}
    return rows
