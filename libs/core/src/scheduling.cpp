#include "visform/core/scheduling.hpp"

#include <sched.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "visform/core/error.hpp"

namespace visform::core {

std::string useLockstepScheduling() {
  const char* env = std::getenv("VISFORM_SCHED");
  const std::string want = env == nullptr || *env == '\0' ? "batch" : env;
  if (want == "fifo")
    throw InputError("VISFORM_SCHED=fifo is not offered: it livelocked a 15-robot swarm "
                     "(core/scheduling.hpp); want batch or normal");
  if (want != "batch" && want != "normal")
    throw InputError("VISFORM_SCHED='" + want + "': want batch or normal");
  if (want == "normal") return "normal (VISFORM_SCHED=normal)";
  sched_param p{};
  p.sched_priority = 0;
  if (sched_setscheduler(0, SCHED_BATCH, &p) != 0)
    return std::string("normal (sched_setscheduler: ") + std::strerror(errno) + ")";
  return "batch";
}

}  // namespace visform::core
