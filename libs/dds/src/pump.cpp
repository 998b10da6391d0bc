#include "visform/dds/pump.hpp"

namespace visform::dds {

void Pump::kick() {
  pending_.store(true);
  for (;;) {
    {
      std::unique_lock lock(mutex_, std::try_to_lock);
      if (!lock.owns_lock()) return;  // the holder (a run, or locked()) checks pending_ after unlocking
      if (pending_.exchange(false)) {
        if (failure_) return;
        try {
          work_();
        } catch (...) {
          failure_ = std::current_exception();
          return;
        }
        continue;
      }
    }
    // A kick that came while we held the lock, and returned: ours to run.
    if (!pending_.load()) return;
  }
}

void Pump::rethrowFailure() {
  std::exception_ptr failure;
  locked([&] { failure = failure_; });
  if (failure) std::rethrow_exception(failure);
}

}  // namespace visform::dds
