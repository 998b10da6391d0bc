# visform-world integration tests: a leader on a circle, two followers with
# the output-feedback law (OFB + sampled-data HGO) fed every 30 ms, 3 s.
name: world-three
seed: 11
time: {dt: 0.01, duration: 3, measurement_period: 0.03}
defaults:
  d: 0.1
  law: {type: ofb, hgo: {eps: 0.01}}
robots:
  - {id: 1, pose: [0, 0, 0], speed: 0.3, trajectory: {type: circle, v: 0.5, w: 0.2}}
  - {id: 2, pose: [-1.4, -1.1, 0], speed: 0.3, follow: {leader: 1, ell: 1.5, alpha_deg: 45}}
  - {id: 3, pose: [-1.4, 1.1, 0], speed: 0.3, follow: {leader: 1, ell: 1.5, alpha_deg: -45}}
world: {mode: lockstep, command_timeout: 2.0}
