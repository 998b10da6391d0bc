# A chain 1 <- 2 <- 3 at 1.4 m/s, 0.7 m from each camera to its leader (a
# 0.2 s time headway): robot 1's controller is killed at t > 4 s and it stops
# dead in front of robot 2 (safety_faults_test.py). Without the safety filter
# the two followers run into it.
name: safety-kill-fast
seed: 5
time: {dt: 0.01, duration: 10, substeps: 10, measurement_period: 0.03}
defaults: {d: 0.1, vmax: 1.6, wmax: 11.5, law: {type: ofb, hgo: {eps: 0.1}}}
robots:
  - {id: 1, pose: [0, 0, 0], speed: 1.4, trajectory: {type: line, v: 1.4}}
  - {id: 2, pose: [-0.8, 0, 0], speed: 1.4, follow: {leader: 1, ell: 0.7, alpha: 0}}
  - {id: 3, pose: [-1.6, 0, 0], speed: 1.4, follow: {leader: 2, ell: 0.7, alpha: 0}}
world: {mode: lockstep, command_timeout: 2.0}
