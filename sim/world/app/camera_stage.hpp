#pragma once
// Every robot's camera (docs/architecture.md §5, "World"): the pinhole model of
// §4.3.1–4.3.2 at the scenario's resolution and field of view, mounted d ahead
// of the axle at camera.mount_height on the pan joint; frames drawn by
// libs/render.

#include <sensor_msgs/msg/CameraInfoPubSubTypes.h>
#include <sensor_msgs/msg/ImagePubSubTypes.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "visform/scenario/scenario.hpp"
#include "visform/world/fault_plan.hpp"
#include "visform/world/window.hpp"
#include "visform/world/world.hpp"

namespace visform::world {

class CameraStage {
 public:
  // Throws what render::Renderer throws (no EGL display, say).
  explicit CameraStage(const scenario::Scenario& sc);
  ~CameraStage();

  // Robot `id`'s frame of the scene `truth` (all robots, dead ones included),
  // in a message of this stage's own: valid until its next render(). Only
  // the window `window` (clipped) is drawn, and the frame is its size.
  const sensor_msgs::msg::dds_::Image_& render(int id, const std::vector<RobotTruth>& truth,
                                               std::int64_t stamp_ns, const Window& window = {},
                                               FrameFate fate = FrameFate::Normal);
  // Draws every camera's whole view of the scenario's start once and throws
  // the frames away, touching no camera's noise stream: the renderer's first
  // draws (llvmpipe compiles its shaders, textures are uploaded) took 0.4-0.8 s
  // on this VM, and in realtime the leaders drive off while the first frame
  // is drawn. Called before the run starts; results are unchanged.
  void warmUp();
  // K = [fx 0 cx; 0 fy cy; 0 0 1] of §4.3.1 with fx = fy = (width / 2) / tan(hfov / 2).
  sensor_msgs::msg::dds_::CameraInfo_ info(int id) const;

 private:
  struct Impl;
  const scenario::Scenario& sc_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace visform::world
