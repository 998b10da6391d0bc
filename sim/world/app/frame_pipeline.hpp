#pragma once
// Draws and publishes the robots' camera frames on a thread of its own, so
// the world's loop keeps taking commands and stepping physics while frames
// are drawn: with 7 robots a camera tick costs ~14 ms of rendering, longer
// than a 10 ms control tick, and a realtime command must not wait for it.
// The renderer (its EGL context) is created and used on that thread only.

#include <sensor_msgs/msg/CameraInfoPubSubTypes.h>
#include <sensor_msgs/msg/ImagePubSubTypes.h>

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "camera_stage.hpp"

namespace visform::world {

class FramePipeline {
 public:
  // Called on the pipeline's thread for each frame drawn, in robot order.
  using Publish = std::function<void(int id, const sensor_msgs::msg::dds_::Image_& frame)>;

  // Throws what CameraStage throws (no renderer, EGL failure).
  FramePipeline(const scenario::Scenario& sc, Publish publish);
  ~FramePipeline();  // finishes the batch being drawn, then stops
  FramePipeline(const FramePipeline&) = delete;
  FramePipeline& operator=(const FramePipeline&) = delete;

  // Starts drawing each robot's frame of the scene `truth` at `stamp_ns`.
  // wait: block until the previous batch is done (lockstep: every frame);
  // otherwise return false, drawing nothing, while it is still busy (realtime:
  // the frame is dropped, as a camera whose reader is behind drops frames).
  bool submit(std::int64_t stamp_ns, std::vector<RobotTruth> truth, bool wait);
  void waitIdle();
  sensor_msgs::msg::dds_::CameraInfo_ info(int id) const { return stage_->info(id); }

 private:
  struct Batch {
    std::int64_t stamp_ns = 0;
    std::vector<RobotTruth> truth;
  };
  void loop(const scenario::Scenario& sc);

  Publish publish_;
  std::unique_ptr<CameraStage> stage_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<Batch> batch_;  // set: waiting for or being drawn
  bool ready_ = false, stop_ = false;
  std::exception_ptr error_;  // from the thread (construction or drawing)
  std::thread thread_;
};

}  // namespace visform::world
