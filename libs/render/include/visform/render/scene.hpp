#pragma once
// What the renderer draws: a tiled floor and robots, each a box body with the
// truncated-octagon marker structure of markers::OctagonGeometry on top.

#include <Eigen/Core>
#include <vector>

#include "visform/core/se2.hpp"
#include "visform/markers/family.hpp"
#include "visform/markers/octagon_geometry.hpp"

namespace visform::render {

// The robot's body: a box on the floor in the robot frame (x forward, y left,
// z up, origin under the axle centre).
struct RobotBody {
  double length = 0.40;                      // m along x
  double width = 0.34;                       // m along y
  double height = 0.15;                      // m, top of the box (the octagon stands on it)
  double centre_x = -0.03;                    // m, box centre along x
  Eigen::Vector3d colour{0.22, 0.26, 0.32};  // linear RGB in [0, 1]
};

struct SceneRobot {
  int id = 0;
  core::Pose2 pose;
  RobotBody body;
  markers::OctagonGeometry markers;
  markers::Family family = markers::Family::Visform;
};

// The floor is a plane z = 0 of square tiles, `tile_size` m, each of a fixed
// random brightness, with dark joints (drawn procedurally, shaders.hpp).
struct Floor {
  bool visible = true;
  double tile_size = 0.5;  // m
  double extent = 60.0;   // m, half side of the drawn square around the camera
  Eigen::Vector3d colour{0.62, 0.55, 0.45};
};

struct Scene {
  std::vector<SceneRobot> robots;
  Floor floor;
  Eigen::Vector3d background{0.75, 0.78, 0.80};  // walls/sky beyond the floor
};

}  // namespace visform::render
