#!/usr/bin/env python3
"""The safety layer against faults and crossing formations, vision in the
loop, lockstep swarm runs (issue "No collisions", must-show; docs/safety.md).
Each fault case runs twice, the filter on and off: on, 0 collisions and the
closest approach >= safety.distance; off, the same fault collides (the case is
one the filter is needed for).

1. safety_kill_fast.yaml: a chain at 1.4 m/s, 0.7 m apart; robot 1's
   controller killed at t > 4 s (it stops dead before two followers).
2. safety_pause_beside.yaml: robot 2 paused (SIGSTOP) at t > 4 s 0.34 m
   beside robot 3's path; 3 sees it only as a neighbour.
3. Two three-robot formations whose leaders' paths cross at 90, 135 and 165
   degrees (near head-on), with the settings docs/safety.md gives for
   crossing paths: 0 collisions each.

Skipped (exit 77; under CI=true a failure) when a program is not built.
"""
import math
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import domain_spread  # noqa: E402
import swarm_safety_test as base  # noqa: E402  (run, kill_leader, the pause)
from swarm_helpers import load_json as load, skip_unless_built  # noqa: E402

check = base.check
# What a crossing needs (docs/safety.md "Crossing paths"): leaders that see
# and filter, and markers on every side, so that an oncoming robot is seen.
CROSSING_SAFETY = "safety: {leaders: true}\nmarkers: {faces: [0, 1, 2, 3, 4, 5, 6, 7]}\n"


def crossing(angle_deg):
    """Leader 1 along +x through the origin at 10 s; leader 4 at `angle_deg`
    to it through the origin 0.5 m later; each with two followers at 1.2 m,
    +-30 degrees."""
    lines = [f"name: safety-crossing-{angle_deg}", "seed: 1",
             "time: {dt: 0.01, duration: 18, substeps: 10, measurement_period: 0.03}",
             "defaults: {d: 0.1, vmax: 1.6, wmax: 11.5, law: {type: ofb, hgo: {eps: 0.1}, string: true}}",
             CROSSING_SAFETY.rstrip("\n"), "world: {mode: lockstep, command_timeout: 2.0}", "robots:"]
    for first, (start, heading) in ((1, (6.0, 0.0)), (4, (6.5, math.radians(angle_deg)))):
        c, s = math.cos(heading), math.sin(heading)
        lx, ly = -start * c, -start * s
        lines.append(f"  - {{id: {first}, pose: [{lx:.4f}, {ly:.4f}, {heading:.6f}], speed: 0.6, "
                     f"trajectory: {{type: line, v: 0.6}}}}")
        for k, a in ((first + 1, math.pi / 6), (first + 2, -math.pi / 6)):
            bx, by = 1.2 * math.cos(a) + 0.1, 1.2 * math.sin(a)
            x, y = lx - (c * bx - s * by), ly - (s * bx + c * by)
            lines.append(f"  - {{id: {k}, pose: [{x:.4f}, {y:.4f}, {heading:.6f}], speed: 0.6, "
                         f"follow: {{leader: {first}, ell: 1.2, alpha: {a:.6f}}}}}")
    return "\n".join(lines) + "\n"


def off(tmp, scenario):
    """A copy of `scenario` with the filter off."""
    path = os.path.join(tmp, "off-" + os.path.basename(scenario))
    with open(scenario) as f, open(path, "w") as g:
        g.write(f.read() + "safety: {enabled: false}\n")
    return path


def fault_case(tmp, name, scenario, fault):
    _, s = base.run(tmp, name, scenario, fault)
    base.clear(name, s, 0.55)
    _, s = base.run(tmp, name + "-off", off(tmp, scenario), fault)
    check((s.get("collisions") or 0) > 0,
          f"{name}, filter off: the same fault collides (collisions {s.get('collisions')}, "
          f"closest {s.get('min_pair_distance_m')} m)")


def main():
    rc = skip_unless_built(os.path.join(base.BIN, "bin"), "visform-world", "visform-vision", "visform-controller",
                           "visform-audit", "visform-scenario-info")
    if rc is not None:
        return rc
    domain_spread.apply()
    with tempfile.TemporaryDirectory(prefix="visform-safety-faults-") as tmp:
        fault_case(tmp, "kill-fast", os.path.join(base.SCEN, "safety_kill_fast.yaml"), base.kill_leader)
        fault_case(tmp, "pause-beside", os.path.join(base.SCEN, "safety_pause_beside.yaml"), base.pause_robot2)
        for angle in (90, 135, 165):
            path = os.path.join(tmp, f"crossing-{angle}.yaml")
            with open(path, "w") as f:
                f.write(crossing(angle))
            _, s = base.run(tmp, f"crossing-{angle}", path)
            base.clear(f"crossing at {angle} deg", s, 0.55)
    return check.result()


if __name__ == "__main__":
    sys.exit(main())
