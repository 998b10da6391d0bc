// Errors of the DDS layer: they name the participant and topic involved.
#pragma once

#include <string>

#include "visform/core/error.hpp"

namespace visform::dds {

class DdsError : public core::Error {
 public:
  explicit DdsError(const std::string& what) : core::Error("dds: " + what) {}
};

}  // namespace visform::dds
