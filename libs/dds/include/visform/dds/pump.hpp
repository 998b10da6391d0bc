// Runs a service's work from Fast DDS callbacks without lock-order trouble.
#pragma once

#include <atomic>
#include <exception>
#include <functional>
#include <mutex>

namespace visform::dds {

// kick() runs `work` on the calling thread unless it is running already;
// then the running call runs it once more when it ends, so nothing that came
// is left untaken. kick() never waits for the lock. Why: Fast DDS calls
// Reader::onData callbacks holding that reader's lock, and `work` takes from
// readers; a callback that waited for a lock held by a thread that is taking
// from the same reader would deadlock (lock-order inversion).
class Pump {
 public:
  explicit Pump(std::function<void()> work) : work_(std::move(work)) {}
  void kick();
  // An exception `work` threw (on whichever thread kicked) is kept, and
  // `work` not run again; rethrowFailure() throws it on the caller's thread
  // (the service's main loop calls it: a Fast DDS thread must not end in an
  // exception, and the service must fail with its message as before).
  void rethrowFailure();
  // Runs `f` under the lock that `work` runs under (to read or write what
  // `work` uses), from a thread that holds no reader's lock, i.e. not from
  // an onData callback. A kick that came meanwhile found the lock taken and
  // returned; it is served here, on this thread, once `f` is done (else it
  // waited for the next sample: in lockstep the world's resend, 50 ms).
  template <class F>
  void locked(F&& f) {
    {
      std::lock_guard lock(mutex_);
      f();
    }
    if (pending_.load()) kick();
  }

 private:
  std::function<void()> work_;
  std::mutex mutex_;
  std::atomic<bool> pending_{false};
  std::exception_ptr failure_;  // guarded by mutex_
};

}  // namespace visform::dds
