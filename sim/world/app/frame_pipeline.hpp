#pragma once
// Draws and publishes the robots' camera frames on threads of their own, so
// the world's loop keeps taking commands and stepping physics while frames
// are drawn: with 7 robots a camera tick costs ~15 ms of rendering, longer
// than a 10 ms control tick, and a realtime command must not wait for it.
// Several workers share a batch (camera k to worker k mod n) so that the
// world's rendering, its longest serial stretch in lockstep, uses both cores.
// Each worker creates and uses its own renderer (EGL context).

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

  // Throws what CameraStage throws (no renderer, EGL failure). `publish` may
  // be called from several workers at once. nice > 0: the drawing threads run
  // at that lower priority (realtime: the robots' services preempt drawing;
  // lockstep keeps 0, drawing is on its critical path).
  // cameras: the robots whose frames are drawn (not empty).
  FramePipeline(const scenario::Scenario& sc, std::vector<int> cameras, Publish publish,
                int workers = 2, int nice = 0);
  ~FramePipeline();  // finishes the batch being drawn, then stops
  FramePipeline(const FramePipeline&) = delete;
  FramePipeline& operator=(const FramePipeline&) = delete;

  // One camera's frame of a batch: its robot and readout window.
  struct Shot {
    int id = 0;
    Window window;  // all zeros: the whole image
    FrameFate fate = FrameFate::Normal;  // a camera fault (blind, drop) of this frame
  };
  // Starts drawing the frames `shots` (cameras of the constructor's
  // `cameras`) of the scene `truth` at `stamp_ns`.
  // wait: block until the previous batch is done (lockstep: every frame);
  // otherwise return false, drawing nothing, while it is still busy (realtime:
  // the frame is dropped, as a camera whose reader is behind drops frames).
  bool submit(std::int64_t stamp_ns, std::vector<RobotTruth> truth, std::vector<Shot> shots,
              bool wait);
  void waitIdle();
  sensor_msgs::msg::dds_::CameraInfo_ info(int id) const { return stages_.front()->info(id); }

 private:
  struct Batch {
    std::int64_t stamp_ns = 0;
    std::vector<RobotTruth> truth;
    std::vector<Shot> shots;
    std::uint64_t seq = 0;
  };
  void loop(const scenario::Scenario& sc, int worker);

  std::vector<int> cameras_;
  Publish publish_;
  int workers_ = 1;
  int nice_ = 0;                                      // of the drawing threads
  std::vector<std::unique_ptr<CameraStage>> stages_;  // one per worker
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<Batch> batch_;  // set: waiting for or being drawn
  std::uint64_t seq_ = 0;       // batches submitted
  int pending_ = 0;             // workers still drawing batch_
  int ready_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;  // from a worker (construction or drawing)
  std::vector<std::thread> threads_;
};

}  // namespace visform::world
