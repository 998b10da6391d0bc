# Seven robots, vision in the loop: an arrow-head formation on a circle, from
# the §5.5 start poses (a column at x = -3). Fig. 5.23's specs are not in the
# text; this formation is designed for the camera: every two-leader follower
# (5, 6) sits behind both of its leaders, which are 30° apart in its view (a
# 60° camera holds both), every pair of robots is >= 1.3 m apart, and the
# widest robot (4) needs 1.26 m/s of the 1.6 allowed on the R = 4 m circle.
# Formation, in the leader's frame (x ahead, y left), axle positions [m]:
#   1 (0, 0); 2 (-1, -1), 3 (-1, 1); 4 (-2, -2) behind 2, 7 (-2, 2.3) behind 3;
#   5 (-2.4, -0.7) behind 1 and 2, 6 (-2.4, 0.7) behind 1 and 3.
# Law: OFB, HGO eps = 0.1 (vision noise), camera frames every 30 ms.
name: seven
seed: 1
time: {dt: 0.01, duration: 30, substeps: 10, measurement_period: 0.03}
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
