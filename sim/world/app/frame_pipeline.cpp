#include "frame_pipeline.hpp"

namespace visform::world {

FramePipeline::FramePipeline(const scenario::Scenario& sc, Publish publish)
    : publish_(std::move(publish)) {
  thread_ = std::thread([this, &sc] { loop(sc); });
  std::unique_lock lock(mutex_);
  cv_.wait(lock, [&] { return ready_ || error_; });
  if (error_) {
    lock.unlock();
    thread_.join();
    std::rethrow_exception(error_);
  }
}

FramePipeline::~FramePipeline() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void FramePipeline::loop(const scenario::Scenario& sc) {
  try {
    stage_ = std::make_unique<CameraStage>(sc);
  } catch (...) {
    std::lock_guard lock(mutex_);
    error_ = std::current_exception();
    cv_.notify_all();
    return;
  }
  std::unique_lock lock(mutex_);
  ready_ = true;
  cv_.notify_all();
  for (;;) {
    cv_.wait(lock, [&] { return stop_ || batch_.has_value(); });
    if (!batch_) return;  // stop_ and nothing left to draw
    const Batch& b = *batch_;
    lock.unlock();
    try {
      for (const auto& r : b.truth) publish_(r.id, stage_->render(r.id, b.truth, b.stamp_ns));
    } catch (...) {
      lock.lock();
      error_ = std::current_exception();
      batch_.reset();
      cv_.notify_all();
      return;
    }
    lock.lock();
    batch_.reset();
    cv_.notify_all();
    if (stop_) return;
  }
}

bool FramePipeline::submit(std::int64_t stamp_ns, std::vector<RobotTruth> truth, bool wait) {
  std::unique_lock lock(mutex_);
  if (wait) cv_.wait(lock, [&] { return !batch_ || error_; });
  if (error_) std::rethrow_exception(error_);
  if (batch_) return false;
  batch_ = Batch{stamp_ns, std::move(truth)};
  cv_.notify_all();
  return true;
}

void FramePipeline::waitIdle() {
  std::unique_lock lock(mutex_);
  cv_.wait(lock, [&] { return !batch_ || error_; });
  if (error_) std::rethrow_exception(error_);
}

}  // namespace visform::world
