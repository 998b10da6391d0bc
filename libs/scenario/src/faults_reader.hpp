#pragma once
// The `faults:` and `restart:` sections of a scenario (visform/scenario/faults.hpp).

#include "visform/scenario/faults.hpp"
#include "yaml_reader.hpp"

namespace visform::scenario::detail {

// Reads both sections of `top` (either may be absent); targets are checked
// against the scenario's robots, so this runs after they are read.
FaultSchedule readFaultSchedule(MapReader& top, const Scenario& sc);

}  // namespace visform::scenario::detail
