#include "visform/core/scheduling.hpp"

#include <sched.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace visform::core {

std::string useBatchScheduling() {
  const char* env = std::getenv("VISFORM_SCHED_BATCH");
  if (env != nullptr && std::string(env) == "0") return "VISFORM_SCHED_BATCH=0";
  sched_param p{};
  p.sched_priority = 0;
  if (sched_setscheduler(0, SCHED_BATCH, &p) != 0) return std::string("sched_setscheduler: ") + std::strerror(errno);
  return {};
}

}  // namespace visform::core
