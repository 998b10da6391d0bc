#include "visform/dds/pump.hpp"

namespace visform::dds {

void Pump::kick() {
  pending_.store(true);
  for (;;) {
    {
      std::unique_lock lock(mutex_, std::try_to_lock);
      if (!lock.owns_lock()) return;  // the holder checks pending_ after unlocking
      if (pending_.exchange(false)) {
        work_();
        continue;
      }
    }
    // A kick that came while we held the lock, and returned: ours to run.
    if (!pending_.load()) return;
  }
}

}  // namespace visform::dds
