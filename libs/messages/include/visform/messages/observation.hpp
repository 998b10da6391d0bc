#pragma once
// One robot seen in a camera frame as it goes on the wire
// (visform::msg::RobotObservation, idl/visform/msg/Observations.idl), from
// the vision pipeline's result or from the world's exact one.

#include <visform/msg/Observations.h>

#include "visform/vision/observation.hpp"

namespace visform::messages {

// What the vision service saw of one robot: formation variables,
// covariance, the faces used (at most the message's 8) and the reprojection error.
visform::msg::RobotObservation toMessage(const vision::RobotObservation& seen);

// An exact observation (the world's oracle): no covariance, no faces, no
// reprojection error (all zero).
visform::msg::RobotObservation toMessage(int robot, const vision::FormationVariables& vars);

}  // namespace visform::messages
