#pragma once
// A link delay the world emulates where the kernel cannot (no netem qdisc
// here; README "Multi-host experiments"): each item is held for
// delay + jitter after it arrived, the jitter drawn from a seeded stream,
// N(0, jitter) clipped so that no item is held less than zero. Items leave
// in arrival order (no reordering). Realtime mode only: in lockstep a delay
// changes the wall time a tick takes, never a result.

#include <chrono>
#include <deque>
#include <optional>
#include <utility>

#include "visform/core/rng.hpp"

namespace visform::world {

template <class T, class Clock = std::chrono::steady_clock>
class DelayLine {
 public:
  DelayLine(double delay_s, double jitter_s, core::Rng rng)
      : delay_s_(delay_s), jitter_s_(jitter_s), rng_(std::move(rng)) {}

  bool active() const { return delay_s_ > 0 || jitter_s_ > 0; }

  void push(T item, typename Clock::time_point now) {
    double hold = delay_s_ + (jitter_s_ > 0 ? rng_.normal(0.0, jitter_s_) : 0.0);
    if (hold < 0) hold = 0;
    // FIFO: an item never leaves before the one that came before it.
    auto release = now + std::chrono::duration_cast<typename Clock::duration>(std::chrono::duration<double>(hold));
    if (!held_.empty() && release < held_.back().first) release = held_.back().first;
    held_.emplace_back(release, std::move(item));
  }

  // The newest item whose hold has ended (older ready ones are dropped, as a
  // reader taking the latest sample drops them), or nothing.
  std::optional<T> takeLatest(typename Clock::time_point now) {
    std::optional<T> out;
    while (!held_.empty() && held_.front().first <= now) {
      out = std::move(held_.front().second);
      held_.pop_front();
    }
    return out;
  }

  std::size_t held() const { return held_.size(); }

 private:
  double delay_s_;
  double jitter_s_;
  core::Rng rng_;
  std::deque<std::pair<typename Clock::time_point, T>> held_;
};

}  // namespace visform::world
