"""The safety filter's record of a swarm run: every follower's controller logs
its interventions (logs/robot<k>-safety.csv: t, start|end, closest robot, its
distance); after the run they go into events.json (kinds safety_start,
safety_end, as visform-sim writes them) and summary.json's "safety" (the
schema of libs/metrics safetySummary, docs/run-folder.md)."""
import csv
import json
import os


def log_path(run_dir, k):
    return os.path.join(run_dir, "logs", f"robot{k}-safety.csv")


def read_log(path, k):
    events = []
    try:
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                try:
                    t = float(row["t"])
                except (KeyError, TypeError, ValueError):
                    continue  # a line cut short by a kill
                kind = {"start": "safety_start", "end": "safety_end"}.get(row.get("event"))
                if kind is None:
                    continue
                robots = [k] + ([int(row["closest"])] if (row.get("closest") or "").strip() else [])
                dist = row.get("distance") or ""
                detail = (f"closest robot{robots[1]} at {float(dist):.3f} m"
                          if len(robots) > 1 and dist else "")
                events.append({"t": t, "kind": kind, "robots": robots, "detail": detail})
    except OSError:
        pass
    return events


def summarize(events, followers, cfg, end_t):
    counts = {k: {"n": 0, "total": 0.0, "since": None} for k in followers}
    for e in events:
        if e["kind"] not in ("safety_start", "safety_end") or not e["robots"]:
            continue
        c = counts.setdefault(e["robots"][0], {"n": 0, "total": 0.0, "since": None})
        if e["kind"] == "safety_start" and c["since"] is None:
            c["since"] = e["t"]
            c["n"] += 1
        elif e["kind"] == "safety_end" and c["since"] is not None:
            c["total"] += e["t"] - c["since"]
            c["since"] = None
    robots = []
    for k in sorted(counts):
        c = counts[k]
        if c["since"] is not None:
            c["total"] += max(0.0, end_t - c["since"])
        robots.append({"id": k, "interventions": c["n"], "duration_s": c["total"]})
    return {"enabled": bool(cfg.get("enabled", True)), "distance": cfg.get("distance"),
            "interventions": sum(r["interventions"] for r in robots), "robots": robots}


def merge(run_dir, info):
    """Adds the controllers' interventions to the world's events.json and summary.json."""
    s_path = os.path.join(run_dir, "summary.json")
    e_path = os.path.join(run_dir, "events.json")
    try:
        with open(s_path) as f:
            summary = json.load(f)
        with open(e_path) as f:
            events = json.load(f)
    except (OSError, ValueError):
        return None
    followers = list(info.watchers)
    new = []
    for k in followers:
        new += read_log(log_path(run_dir, k), k)
    listed = [e for e in events.get("events", []) if e.get("kind") not in ("safety_start", "safety_end")]
    merged = sorted(listed + new, key=lambda e: e.get("t", 0.0))
    end_t = summary.get("interrupted_at_s") or summary.get("duration_s") or 0.0
    summary["safety"] = summarize(new, followers, info.raw.get("safety") or {}, end_t)
    summary["events"] = len(merged)
    for path, data in ((e_path, {"events": merged}), (s_path, summary)):
        with open(path + ".tmp", "w") as f:
            json.dump(data, f, indent=2)
            f.write("\n")
        os.replace(path + ".tmp", path)
    return summary["safety"]


def line(safety):
    """The launcher's line, as visform-sim prints it (metrics::formatSafety)."""
    if not safety:
        return None
    if not safety.get("enabled"):
        return "safety off"
    parts = [f"robot{r['id']} {r['interventions']} ({r['duration_s']:.2f} s)"
             for r in safety.get("robots", []) if r.get("interventions")]
    return f"safety interventions {safety.get('interventions', 0)}" + (": " + ", ".join(parts) if parts else "")
