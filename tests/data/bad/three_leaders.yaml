time: {dt: 0.01, duration: 5}
robots:
  - {id: 1, pose: [0, 0, 0], trajectory: {type: line, v: 1.0}}
  - {id: 2, pose: [-2, -1, 0], follow: {leader: 1, ell: 2.0, alpha: 0.7}}
  - {id: 3, pose: [-2, 1, 0], follow: {leader: 1, ell: 2.0, alpha: -0.7}}
  - {id: 4, pose: [-4, 0, 0], follow: {leaders: [1, 2, 3], ell: [2.0, 1.5]}}
