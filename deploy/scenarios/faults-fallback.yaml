# seven.yaml (vision in the loop) with robot 3's controller killed at 12 s,
# once the formation has settled: robot 3 brakes and stands where it was, in
# view of its followers. Robot 6, a two-leader follower of robots 1 and 3,
# tells from its own odometry and its observations that robot 3 stood still
# while robot 1 moved on, and falls back to robot 1 alone (Remark 5.1.5, mode
# lf-fallback in faults.jsonl) at its designed place there, which it already
# holds: its circle passes 0.9 m outside robot 3's standing place. Robot 7,
# robot 3's only follower, stops behind it (README "Fault experiments").
name: faults-fallback
seed: 1
time: {dt: 0.01, duration: 24, substeps: 10, measurement_period: 0.03}
world: {command_timeout: 2.0}
defaults:
  d: 0.1
  vmax: 1.6
  wmax: 11.5
  law: {type: ofb, hgo: {eps: 0.1}}
robots:
  - {id: 1, pose: [0, -5, 0], speed: 0.01, trajectory: {type: circle, v: 0.8, w: 0.2}}
  - {id: 2, pose: [-3, -8, 0], speed: 0.01, follow: {leader: 1, ell: 1.3454, alpha: 0.838}}
  - {id: 3, pose: [-3, -2, 0], speed: 0.01, follow: {leader: 1, ell: 1.3454, alpha: -0.838}}
  - {id: 4, pose: [-3, -10, 0], speed: 0.01, follow: {leader: 2, ell: 1.3454, alpha: 0.838}}
  - {id: 5, pose: [-3, -6, 0], speed: 0.01, follow: {leaders: [1, 2], ell: [2.4042, 1.3342], fallback: 2}}
  - {id: 6, pose: [-3, -4, 0], speed: 0.01, follow: {leaders: [1, 3], ell: [2.4042, 1.3342], fallback: 3}}
  - {id: 7, pose: [-3, 0, 0], speed: 0.01, follow: {leader: 3, ell: 1.5811, alpha: -0.9653}}
faults:
  - {at: 12.0, target: robot3/controller, action: kill}
