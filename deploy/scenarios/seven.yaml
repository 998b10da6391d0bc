# Seven robots from the §5.5 start poses; 5 and 6 are two-leader followers. Fig. 5.23's specs are not in the text: this formation is feasible within |v| <= 1.6.
# Law: OFB, HGO eps = 0.1 (vision noise), camera frames every 30 ms.
# The seven-robot formation for the swarm (vision in the loop); from the thesis set.
name: seven
seed: 1
time: {dt: 0.01, duration: 25, substeps: 10, measurement_period: 0.03}
defaults:
  d: 0.1
  vmax: 1.6
  wmax: 11.5
  law: {type: ofb, hgo: {eps: 0.1}}
robots:
  - {id: 1, pose: [0, -5, 0], speed: 0.01, trajectory: {type: circle, v: 1.0, w: 0.3}}
  - {id: 2, pose: [-3, -8, 0], speed: 0.01, follow: {leader: 1, ell: 1.2, alpha: 0.5235987756}}
  - {id: 3, pose: [-3, -2, 0], speed: 0.01, follow: {leader: 1, ell: 1.5, alpha: -1.0471975512}}
  - {id: 4, pose: [-3, -10, 0], speed: 0.01, follow: {leader: 2, ell: 1.2, alpha: 0.0}}
  - {id: 5, pose: [-3, -6, 0], speed: 0.01, follow: {leaders: [1, 2], ell: [2.7514, 2.0938], fallback: 2}}
  - {id: 6, pose: [-3, -4, 0], speed: 0.01, follow: {leaders: [1, 3], ell: [1.6125, 1.3306], fallback: 3}}
  - {id: 7, pose: [-3, 0, 0], speed: 0.01, follow: {leader: 3, ell: 1.5, alpha: -1.0471975512}}
