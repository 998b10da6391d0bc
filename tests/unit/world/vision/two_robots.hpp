#pragma once
// The scenario of the vision core's tests: robot 2 follows robot 1, whose
// markers its camera looks for.

namespace visform::vision_service::testing {

inline constexpr const char* kTwoRobots = R"(name: two
seed: 1
time: {dt: 0.01, duration: 3, measurement_period: 0.03}
robots:
  - {id: 1, pose: [0, 0, 0], trajectory: {type: line, v: 0.5}}
  - {id: 2, pose: [-1.5, 0, 0], follow: {leader: 1, ell: 1.5, alpha_deg: 0}}
)";

}  // namespace visform::vision_service::testing
