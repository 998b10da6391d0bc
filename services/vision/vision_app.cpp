#include "vision_app.hpp"

#include <cstdio>
#include <iostream>
#include <opencv2/core.hpp>
#include <stdexcept>

#include "frame_check.hpp"
#include "visform/messages/observation.hpp"

namespace visform::vision_service {

using Clock = std::chrono::steady_clock;

const char* toString(VisionMode mode) {
  switch (mode) {
    case VisionMode::Waiting: return "waiting";
    case VisionMode::Searching: return "searching";
    case VisionMode::Tracking: return "tracking";
  }
  return "?";
}

VisionApp::VisionApp(const scenario::Scenario& sc, VisionOptions options,
                     dds::ShutdownSignal& shutdown)
    : opt_(options),
      shutdown_(shutdown),
      core_(sc, options.robot, PanConfig{}, RoiConfig{options.roi}),
      participant_(dds::Participant::forRobot(options.robot, "vision")),
      image_(participant_.makeReader<sensor_msgs::msg::dds_::Image_PubSubType>(
          dds::topics::image(options.robot), dds::qos::image(options.lockstep, dds::lossyLinksFromEnv()))),
      info_(participant_.makeReader<sensor_msgs::msg::dds_::CameraInfo_PubSubType>(
          dds::topics::cameraInfo(options.robot), dds::qos::cameraInfo())),
      pan_state_(participant_.makeReader<visform::msg::PanPubSubType>(
          dds::topics::pan(options.robot), dds::qos::pan(dds::lossyLinksFromEnv()))),
      observations_(participant_.makeWriter<visform::msg::ObservationsPubSubType>(
          dds::topics::observations(options.robot), dds::qos::observations())),
      pan_cmd_(participant_.makeWriter<visform::msg::PanPubSubType>(
          dds::topics::panCommand(options.robot), dds::qos::pan(dds::lossyLinksFromEnv()))),
      status_(participant_, options.robot, "vision"),
      lockstep_wait_s_(options.lockstep_wait.value_or(
          dds::qos::lockstepAnswerBound(sc.world.command_timeout))) {
  if (!opt_.log_path.empty()) {
    log_.open(opt_.log_path);
    if (!log_) throw std::runtime_error("cannot write " + opt_.log_path);
    // One row per robot seen per frame; a frame with nothing seen gets one row
    // with an empty robot column, so gaps in sight are visible too.
    log_ << "t,pan,pan_cmd,robot,ell,alpha,theta,theta_t,faces,reproj_px,mono_ns\n";
  }
}

void VisionApp::logFrame(double t, double pan, double pan_cmd,
                         const std::vector<vision::RobotObservation>& seen) {
  if (!log_.is_open()) return;
  // mono_ns: steady clock when the observations were published (latency breakdown).
  const long long mono =
      std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
  char head[96];
  std::snprintf(head, sizeof head, "%.6f,%.6f,%.6f,", t, pan, pan_cmd);
  if (seen.empty()) log_ << head << ",,,,,,," << mono << "\n";
  for (const auto& o : seen) {
    std::string faces;
    for (int f : o.faces) {
      if (!faces.empty()) faces.push_back(' ');
      faces.append(std::to_string(f));
    }
    char row[192];
    std::snprintf(row, sizeof row, "%d,%.6f,%.6f,%.6f,%.6f,%s,%.4f,%lld\n", o.robot, o.vars.ell,
                  o.vars.alpha, o.vars.theta, o.vars.theta_t, faces.c_str(), o.reproj_rms, mono);
    log_ << head << row;
  }
}

void VisionApp::pump() {
  // Runs on Fast DDS's receive threads whenever a frame or a pan state comes
  // (dds::Reader::onData), so no thread of ours wakes per frame (a thread
  // hand-off per message is the swarm's main cost on few cores), and on
  // run()'s thread every 100 ms for the pan timeout. It never waits: the pan
  // state of a frame's tick may come on the other receive thread, or after
  // the frame.
  for (const auto& m : pan_state_.takeAll()) {
    const auto& w = m.window();
    pan_by_stamp_[dds::toNanoseconds(m.stamp())] =
        PanState{m.angle(), {w.x_offset(), w.y_offset(), w.width(), w.height()}};
    last_pan_ = m.angle();
    pan_states_ = true;
  }
  // Lockstep answers every frame in order; realtime only the newest.
  while (auto f = image_.take()) {
    if (frames_waiting_.empty()) waiting_since_ = Clock::now();
    if (!opt_.lockstep) frames_waiting_.clear();
    frames_waiting_.push_back(std::move(*f));
  }
  const auto timeout = std::chrono::milliseconds(std::llround(opt_.pan_timeout * 1e3));
  while (!frames_waiting_.empty() && !shutdown_.requested()) {
    // A frame uses the world's pan state of its own tick (lockstep: once it
    // has come, or after pan_timeout the newest; realtime: the newest, but a
    // readout window waits for its own, which says where the window lies:
    // the world sends it before the frame, yet on another writer, so the
    // frame can come first).
    const auto& front = frames_waiting_.front();
    const std::int64_t stamp_ns = dds::toNanoseconds(front.header().stamp());
    const auto it = pan_by_stamp_.find(stamp_ns);
    const cv::Size full = core_.fullFrame();
    // (A camera that sends no pan state at all, e.g. a fixed one of another
    // resolution, sends no windows either: its frames are whole.)
    const bool window = pan_states_ && (static_cast<int>(front.width()) < full.width ||
                                        static_cast<int>(front.height()) < full.height);
    if (opt_.lockstep ? !readyInLockstep(stamp_ns, it != pan_by_stamp_.end())
                      : it == pan_by_stamp_.end() && window && Clock::now() < waiting_since_ + timeout)
      return;  // its pan state (lockstep: or what a new process needs first) comes later
    std::optional<PanState> state;
    if (it != pan_by_stamp_.end()) state = it->second;
    const double pan = state ? state->angle : last_pan_;
    pan_by_stamp_.erase(pan_by_stamp_.begin(), pan_by_stamp_.upper_bound(stamp_ns));
    last_stamp_ = stamp_ns;
    handleFrame(frames_waiting_.front(), pan, state);
    frames_waiting_.pop_front();
    waiting_since_ = Clock::now();
  }
}

bool VisionApp::readyInLockstep(std::int64_t stamp_ns, bool have_pan) {
  // The world holds the tick for this frame's pan command up to its command
  // timeout (a restarted service's first one longer); nothing here decides
  // on a shorter wall time, so the answer is the same however loaded the
  // machine. A new process also needs its camera_info (transient local:
  // it can come after the first frame) and its answers' readers matched
  // (an answer written before the match is lost to that reader).
  if (!have_info_)
    if (auto info = info_.takeLatest()) takeInfo(*info);
  // A camera that sends no camera_info at all (no writer after the old 2 s)
  // is read with the default intrinsics, as before.
  const bool info_ready = have_info_ || (info_.matchedWriters() == 0 &&
                                         Clock::now() >= waiting_since_ + std::chrono::seconds(2));
  const bool ready = have_pan && info_ready && pan_cmd_.matchedReaders() > 0 &&
                     observations_.matchedReaders() > 0;
  if (ready) return true;
  // The world went on without this frame's answer (it declared the robot
  // dead): a later tick's pan state came, and the pan states come in order.
  if (!have_pan && !pan_by_stamp_.empty() && pan_by_stamp_.rbegin()->first > stamp_ns) return true;
  if (Clock::now() < waiting_since_ + std::chrono::duration<double>(lockstep_wait_s_)) return false;
  if (overdue_++ % 100 == 0)
    std::cerr << "vision robot" << opt_.robot << ": frame of t=" << static_cast<double>(stamp_ns) * 1e-9
              << " s answered after " << lockstep_wait_s_ << " s without "
              << (!have_pan ? "its pan state" : !info_ready ? "camera_info" : "its readers matched")
              << "; " << overdue_ << " so far\n";
  return true;
}

void VisionApp::takeInfo(const sensor_msgs::msg::dds_::CameraInfo_& info) {
  const auto& k = info.k();
  Eigen::Matrix3d K;
  K << k[0], k[1], k[2], k[3], k[4], k[5], k[6], k[7], k[8];
  core_.setIntrinsics(K);
  have_info_ = true;
}

void VisionApp::handleFrame(const sensor_msgs::msg::dds_::Image_& frame, double pan,
                            const std::optional<PanState>& state) {
  // (Lockstep waited for it in readyInLockstep: a frame read without the
  // intrinsics would give other observations than on another run.)
  if (!have_info_)
    if (auto info = info_.takeLatest()) takeInfo(*info);
  const std::int64_t stamp_ns = dds::toNanoseconds(frame.header().stamp());
  std::vector<vision::RobotObservation> seen;
  // A frame whose header does not match its bytes is answered as one with
  // nothing seen (lockstep goes on), and reported (the first, then every 100th).
  std::optional<cv::Rect> window;
  std::string why = frameProblem(frame.width(), frame.height(), frame.step(), frame.encoding(),
                                 frame.data().size());
  if (why.empty()) {
    const FrameWindow w = state ? state->window : FrameWindow{};  // whole without one
    const cv::Size full = core_.fullFrame();
    why = windowProblem(frame.width(), frame.height(), state || !pan_states_ ? &w : nullptr,
                        static_cast<std::uint32_t>(full.width),
                        static_cast<std::uint32_t>(full.height));
    if (why.empty() && !w.whole())
      window = cv::Rect(static_cast<int>(w.x), static_cast<int>(w.y), static_cast<int>(w.width),
                        static_cast<int>(w.height));
  }
  if (!why.empty()) {
    if (bad_frames_++ % 100 == 0)
      std::cerr << "vision robot" << opt_.robot
                << ": frame of t=" << static_cast<double>(stamp_ns) * 1e-9 << " s rejected (" << why
                << "); " << bad_frames_ << " so far\n";
  } else {
    const int type = frame.encoding() == "rgb8" ? CV_8UC3 : CV_8UC1;
    // A view on the message's bytes, no copy.
    const cv::Mat image(static_cast<int>(frame.height()), static_cast<int>(frame.width()), type,
                        const_cast<std::uint8_t*>(frame.data().data()), frame.step());
    const auto t0 = Clock::now();
    seen = core_.process(image, pan, window);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    processing_ms_ = frames_ == 0 ? ms : 0.95 * processing_ms_ + 0.05 * ms;
  }
  ++frames_;
  last_seen_ = seen.size();

  // Pan first: in lockstep the world waits for both per frame.
  visform::msg::Pan cmd;
  cmd.stamp(frame.header().stamp());
  cmd.angle(pan);
  cmd.command(core_.panCommand(pan));
  if (const auto next = core_.window(cmd.command())) {
    cmd.window().x_offset(static_cast<std::uint32_t>(next->x));
    cmd.window().y_offset(static_cast<std::uint32_t>(next->y));
    cmd.window().width(static_cast<std::uint32_t>(next->width));
    cmd.window().height(static_cast<std::uint32_t>(next->height));
  }
  pan_cmd_.write(cmd);

  visform::msg::Observations out;
  out.stamp(frame.header().stamp());
  out.observer(static_cast<std::uint32_t>(opt_.robot));
  out.frame_seq(frames_ - 1);
  out.pan(pan);  // where it looked: the controller's safety filter knows what it did not see
  for (const auto& o : seen) out.robots().push_back(messages::toMessage(o));
  observations_.write(out);
  logFrame(static_cast<double>(stamp_ns) * 1e-9, pan, cmd.command(), seen);
}

int VisionApp::run() {
  std::cout << "vision robot" << opt_.robot << ": " << (opt_.lockstep ? "lockstep" : "realtime")
            << ", domain " << participant_.domain()
            << (dds::lossyLinksFromEnv() ? ", lossy links: frames reliable, prompt repair" : "")
            << std::endl;
  image_.onData([this] { pump_.kick(); });
  pan_state_.onData([this] { pump_.kick(); });
  // The main thread's kicks serve the pan timeouts (pump() says why).
  dds::serve(
      pump_, shutdown_, status_,
      [this] {
        if (log_.is_open()) log_.flush();  // a killed service loses at most a status period
        // The world gone (its camera writer unmatched: it stopped, or its
        // lease ran out after a kill): no frame will come; end by itself.
        // (After dds::kWorldGoneGrace, as the controller's watchWorld says why.)
        if (image_.matchedWriters() > 0) {
          world_seen_ = true;
          world_gone_since_.reset();
        } else if (world_seen_ && !world_gone_since_) {
          world_gone_since_ = Clock::now();
        } else if (world_seen_ && !shutdown_.requested() &&
                   Clock::now() >= *world_gone_since_ + dds::kWorldGoneGrace) {
          std::cout << "vision robot" << opt_.robot
                    << ": world gone (no camera writer; its lease ran out or it stopped): exiting"
                    << std::endl;
          shutdown_.request();
        }
        const VisionMode mode = frames_ == 0      ? VisionMode::Waiting
                                : last_seen_ == 0 ? VisionMode::Searching
                                                  : VisionMode::Tracking;
        return dds::ServiceState{last_stamp_, toString(mode),
                                 std::to_string(frames_) + " frames, " +
                                     std::to_string(processing_ms_) + " ms/frame"};
      },
      [this] {  // each waits for a running call
        image_.onData({});
        pan_state_.onData({});
      });
  std::cout << "vision robot" << opt_.robot << ": " << frames_ << " frames (" << core_.wholeFrames()
            << " searched whole, " << core_.windowFrames()
            << " read out in a window around the leaders), " << processing_ms_ << " ms/frame"
            << std::endl;
  return 0;
}

}  // namespace visform::vision_service
