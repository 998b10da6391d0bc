# Robots 2 and 3 both follow robot 1 at 0.8 m/s: 2 at 1 m and 20 degrees, 3
# straight behind at 2 m, so 2 drives 0.34 m beside 3's path, closer than
# their bodies' half widths. Robot 2's controller is paused (SIGSTOP) at t > 4 s:
# it stands in robot 3's way, which sees it only as a neighbour, not as a
# leader (safety_faults_test.py). Without the safety filter 3 runs into it.
name: safety-pause-beside
seed: 5
time: {dt: 0.01, duration: 12, substeps: 10, measurement_period: 0.03}
defaults: {d: 0.1, vmax: 1.6, wmax: 11.5, law: {type: ofb, hgo: {eps: 0.1}}}
robots:
  - {id: 1, pose: [0, 0, 0], speed: 0.8, trajectory: {type: line, v: 0.8}}
  - {id: 2, pose: [-1.0397, -0.3420, 0], speed: 0.8, follow: {leader: 1, ell: 1.0, alpha: 0.349066}}
  - {id: 3, pose: [-2.1, 0, 0], speed: 0.8, follow: {leader: 1, ell: 2.0, alpha: 0}}
world: {mode: lockstep, command_timeout: 2.0}
