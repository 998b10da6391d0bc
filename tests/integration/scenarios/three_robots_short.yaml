# Integration tests of the real processes: the demo formation for 3 s.
name: three-robots-short
seed: 7
time: {dt: 0.01, duration: 3, substeps: 10, measurement_period: 0.03}
defaults:
  d: 0.1
  vmax: 1.6
  wmax: 11.5
  law: {type: ofb, hgo: {eps: 0.01}}
robots:
  - {id: 1, pose: [0, 0, 0], speed: 0.01, trajectory: {type: circle, v: 1.0, w: 0.3}}
  - {id: 2, pose: [-2, -1, 0], speed: 0.01, follow: {leader: 1, ell: 2.0, alpha_deg: 45}}
  - {id: 3, pose: [-2, 1, 0], speed: 0.01, follow: {leader: 1, ell: 2.0, alpha_deg: -45}}
world: {mode: lockstep, command_timeout: 2.0}
