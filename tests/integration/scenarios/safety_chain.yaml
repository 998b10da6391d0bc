# A chain 1 <- 2 <- 3, each 1 m behind its leader at 0.8 m/s: the safety
# layer's integration test stops robot 1 (its controller killed) or robot 2
# (paused) in the way of the robots behind it (swarm_safety_test.py).
name: safety-chain
seed: 5
time: {dt: 0.01, duration: 12, substeps: 10, measurement_period: 0.03}
defaults: {d: 0.1, vmax: 1.6, wmax: 11.5, law: {type: ofb, hgo: {eps: 0.1}}}
robots:
  - {id: 1, pose: [0, 0, 0], speed: 0.8, trajectory: {type: line, v: 0.8}}
  - {id: 2, pose: [-1.1, 0, 0], speed: 0.8, follow: {leader: 1, ell: 1.0, alpha: 0}}
  - {id: 3, pose: [-2.2, 0, 0], speed: 0.8, follow: {leader: 2, ell: 1.0, alpha: 0}}
world: {mode: lockstep, command_timeout: 2.0}
