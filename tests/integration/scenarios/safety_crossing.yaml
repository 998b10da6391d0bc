# Two three-robot formations whose leaders' paths cross at 135 degrees near the
# origin (leader 4 half a metre behind leader 1): every robot, leaders
# included (safety.leaders), keeps clear of what its camera shows, and every
# robot wears markers on all eight sides, so that oncoming robots are seen
# (swarm_safety_test.py; docs/safety.md).
name: safety-crossing
seed: 1
time: {dt: 0.01, duration: 18, substeps: 10, measurement_period: 0.03}
defaults: {d: 0.1, vmax: 1.6, wmax: 11.5, law: {type: ofb, hgo: {eps: 0.1}, string: true}}
safety: {leaders: true, distance: 0.75}
markers: {faces: [0, 1, 2, 3, 4, 5, 6, 7]}
robots:
  - {id: 1, pose: [-6.0000, 0.0000, 0.000000], speed: 0.6, trajectory: {type: line, v: 0.6}}
  - {id: 2, pose: [-7.1392, -0.6000, 0.000000], speed: 0.6, follow: {leader: 1, ell: 1.2, alpha: 0.523599}}
  - {id: 3, pose: [-7.1392, 0.6000, 0.000000], speed: 0.6, follow: {leader: 1, ell: 1.2, alpha: -0.523599}}
  - {id: 4, pose: [4.5962, -4.5962, 2.356194], speed: 0.6, trajectory: {type: line, v: 0.6}}
  - {id: 5, pose: [5.8260, -4.9775, 2.356194], speed: 0.6, follow: {leader: 4, ell: 1.2, alpha: 0.523599}}
  - {id: 6, pose: [4.9775, -5.8260, 2.356194], speed: 0.6, follow: {leader: 4, ell: 1.2, alpha: -0.523599}}
world: {mode: lockstep, command_timeout: 2.0}
