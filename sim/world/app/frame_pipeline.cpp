#include "frame_pipeline.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace visform::world {

FramePipeline::FramePipeline(const scenario::Scenario& sc, std::vector<int> cameras,
                             Publish publish, int workers, int nice)
    : cameras_(std::move(cameras)), publish_(std::move(publish)), nice_(nice) {
  workers_ = std::clamp(workers, 1, std::max<int>(1, static_cast<int>(cameras_.size())));
  stages_.resize(static_cast<std::size_t>(workers_));
  for (int w = 0; w < workers_; ++w) threads_.emplace_back([this, &sc, w] { loop(sc, w); });
  std::unique_lock lock(mutex_);
  cv_.wait(lock, [&] { return ready_ == workers_ || error_; });
  if (error_) {
    stop_ = true;
    lock.unlock();
    cv_.notify_all();
    for (auto& t : threads_) t.join();
    std::rethrow_exception(error_);
  }
}

FramePipeline::~FramePipeline() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
}

void FramePipeline::loop(const scenario::Scenario& sc, int worker) {
  // Drawing is throughput work; in realtime the robots' services on the same
  // cores are latency work (a frame's command is due within a tick). A lower
  // priority for this thread, and the renderer's threads it starts, lets them
  // preempt it. Best effort: a failure leaves the priority as it was.
  if (nice_ > 0) setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), nice_);
  try {
    stages_[static_cast<std::size_t>(worker)] = std::make_unique<CameraStage>(sc);
    stages_[static_cast<std::size_t>(worker)]->warmUp();
  } catch (...) {
    std::lock_guard lock(mutex_);
    if (!error_) error_ = std::current_exception();
    cv_.notify_all();
    return;
  }
  CameraStage& stage = *stages_[static_cast<std::size_t>(worker)];
  const auto n = static_cast<std::size_t>(workers_);
  std::unique_lock lock(mutex_);
  ++ready_;
  cv_.notify_all();
  std::uint64_t done = 0;  // last batch this worker drew
  for (;;) {
    cv_.wait(lock, [&] { return stop_ || error_ || (batch_ && batch_->seq != done); });
    if (error_ || !batch_ || batch_->seq == done) return;  // stop_, and nothing left to draw
    const Batch& b = *batch_;
    done = b.seq;
    lock.unlock();
    std::exception_ptr failed;
    try {
      for (std::size_t k = static_cast<std::size_t>(worker); k < b.shots.size(); k += n)
        publish_(b.shots[k].id,
                 stage.render(b.shots[k].id, b.truth, b.stamp_ns, b.shots[k].window,
                              b.shots[k].fate));
    } catch (...) {
      failed = std::current_exception();
    }
    lock.lock();
    if (failed && !error_) error_ = failed;
    if (--pending_ == 0) batch_.reset();
    cv_.notify_all();
    if (failed) return;
  }
}

bool FramePipeline::submit(std::int64_t stamp_ns, std::vector<RobotTruth> truth,
                           std::vector<Shot> shots, bool wait) {
  for (const Shot& s : shots)
    if (std::find(cameras_.begin(), cameras_.end(), s.id) == cameras_.end())
      throw std::invalid_argument("FramePipeline::submit: robot" + std::to_string(s.id) +
                                  " has no camera stage");
  std::unique_lock lock(mutex_);
  if (wait) cv_.wait(lock, [&] { return !batch_ || error_; });
  if (error_) std::rethrow_exception(error_);
  if (batch_) return false;
  if (shots.empty()) return true;
  batch_ = Batch{stamp_ns, std::move(truth), std::move(shots), ++seq_};
  pending_ = workers_;
  cv_.notify_all();
  return true;
}

void FramePipeline::waitIdle() {
  std::unique_lock lock(mutex_);
  cv_.wait(lock, [&] { return !batch_ || error_; });
  if (error_) std::rethrow_exception(error_);
}

}  // namespace visform::world
