# The default scenario of scripts/demo: three robots, the leader drives a
# circle, two followers hold 2 m at +-45 deg behind it with the output-feedback
# law (OFB, eq 5.52) fed only by what their cameras see, every 30 ms (the
# camera rate). Run it as a swarm (deploy/swarm up, vision in the loop) or
# with ideal sensing (build/bin/visform-sim).
name: demo
seed: 1
time: {dt: 0.01, duration: 20, substeps: 10, measurement_period: 0.03}
defaults:
  d: 0.1
  vmax: 1.6
  wmax: 11.5
  # eps = 0.1: vision noise through eps = 0.01 makes the followers weave
  # (measured: settle 19 s vs 4.4 s; visform-eps-sweep shows the trade-off).
  law: {type: ofb, hgo: {eps: 0.1}}
robots:
  - {id: 1, pose: [0, 0, 0], speed: 0.01, trajectory: {type: circle, v: 1.0, w: 0.3}}
  - {id: 2, pose: [-2, -1, 0], speed: 0.01, follow: {leader: 1, ell: 2.0, alpha_deg: 45}}
  - {id: 3, pose: [-2, 1, 0], speed: 0.01, follow: {leader: 1, ell: 2.0, alpha_deg: -45}}
