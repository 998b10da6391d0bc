# The demo (demo.yaml) under a fault campaign in simulation time: robot 3's
# vision is killed and started again, robot 2's controller is paused (shorter
# than world.command_timeout: no death), robot 3's camera goes blind for a
# second, and near the end the leader's controller is killed (its restart
# policy starts it again). In lockstep two runs give the same
# ground_truth.csv and the same faults.jsonl sim times (README, "Fault
# experiments"; deploy/swarm.md).
name: faults-demo
seed: 1
time: {dt: 0.01, duration: 20, substeps: 10, measurement_period: 0.03}
world: {command_timeout: 2.0}  # a pause of 0.3 s is far below it, under load too
defaults:
  d: 0.1
  vmax: 1.6
  wmax: 11.5
  law: {type: ofb, hgo: {eps: 0.1}}
robots:
  - {id: 1, pose: [0, 0, 0], speed: 0.01, trajectory: {type: circle, v: 1.0, w: 0.3}}
  - {id: 2, pose: [-2, -1, 0], speed: 0.01, follow: {leader: 1, ell: 2.0, alpha_deg: 45}}
  - {id: 3, pose: [-2, 1, 0], speed: 0.01, follow: {leader: 1, ell: 2.0, alpha_deg: -45}}
faults:
  - {at: 6.0, target: robot3/vision, action: kill}
  - {at: 6.5, target: robot3/vision, action: start}
  - {at: 9.0, target: robot2/controller, action: pause, duration: 0.3}
  - {at: 11.0, target: robot3/camera, action: blind, duration: 1.0}
  - {at: 16.0, target: robot1/controller, action: kill}
restart:
  "robot*/controller": {policy: on-failure, delay: 0.5, max: 3}
