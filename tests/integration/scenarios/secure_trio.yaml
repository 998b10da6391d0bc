# Security tests (tests/integration/security): robot 3 leads, robots 1 and 2
# follow it, so robot 1 has a vision identity a rogue can hold. Realtime, so
# the swarm runs for its duration in wall time while rogues try.
name: secure-trio
seed: 5
time: {dt: 0.01, duration: 16, substeps: 10, measurement_period: 0.03}
defaults:
  d: 0.1
  vmax: 1.6
  wmax: 11.5
  law: {type: ofb, hgo: {eps: 0.1}}
robots:
  - {id: 3, pose: [0, 0, 0], speed: 0.01, trajectory: {type: circle, v: 1.0, w: 0.3}}
  - {id: 1, pose: [-2, -1, 0], speed: 0.01, follow: {leader: 3, ell: 2.0, alpha_deg: 45}}
  - {id: 2, pose: [-2, 1, 0], speed: 0.01, follow: {leader: 3, ell: 2.0, alpha_deg: -45}}
world: {mode: realtime, command_timeout: 2.0}
