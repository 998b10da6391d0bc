#include "controller_core.hpp"

#include <algorithm>
#include <cmath>

#include "visform/core/angles.hpp"
#include "visform/core/error.hpp"

namespace visform::controller_service {

const char* toString(Mode mode) {
  switch (mode) {
    case Mode::Leader: return "leader";
    case Mode::Lf: return "lf";
    case Mode::TwoLf: return "2lf";
    case Mode::LfFallback: return "lf-fallback";
    case Mode::Acquiring: return "acquiring";
    case Mode::Stopped: return "stopped";
    case Mode::Turning: return "turning";
  }
  return "?";
}

std::string toString(Mode mode, const TickStatus& status) {
  if (status.replaced) return "non-finite command replaced by a stop";
  std::string out;
  if (mode == Mode::Acquiring) {
    out = "looking for both leaders";
  } else if (mode == Mode::Turning) {
    out = "turning toward the leader lost behind";
  } else if (mode == Mode::LfFallback && status.fallback_leader) {
    out = "fallback to robot" + std::to_string(*status.fallback_leader);
    if (status.law != control::CommandStatus::Ok) out += ": " + control::toString(status.law);
  } else {
    out = control::toString(status.law);
  }
  if (status.clamped) out += " (clamped)";
  if (status.safety) out += " (safety)";
  return out;
}

ControllerCore::ControllerCore(const scenario::Scenario& sc, int robot)
    : robot_(sc.robot(robot)), dt_(sc.time.dt), pose_(robot_.pose) {
  // Every follower filters its law's command; a formation leader only with
  // safety.leaders (then it has a camera too).
  if (sc.safety.enabled && (!robot_.isLeader() || sc.safety.leaders)) {
    const auto half = [](const scenario::BodyConfig& b) {
      return Eigen::Vector2d(0.5 * b.length, 0.5 * b.width);
    };
    // Rear::Seen: it may reverse as its law asks (Rear::Unseen, no blind
    // reversing, let a revived blind leader hit followers in swarm_faults_seven;
    // docs/safety.md).
    safety_.emplace(sc.safety, robot_.limits, half(robot_.body), control::Rear::Seen);
    neighbours_ = control::NeighbourMemory(sc.safety.memory);
    for (const auto& r : sc.robots) half_bodies_[r.id] = half(r.body);
    blind_pan_ = 0.5 * sc.camera.hfov_deg * M_PI / 180.0 + kBlindBeyond;
    blind_ahead_ = sc.safety.blind == control::SafetyConfig::Blind::All;
  }
  if (robot_.isLeader()) {
    leader_ = std::make_unique<control::LeaderController>(*robot_.trajectory, robot_.limits);
    mode_ = Mode::Leader;
    return;
  }
  if (!robot_.follow)
    throw core::InputError(sc.path + ": robot" + std::to_string(robot) +
                           ": no trajectory and no follow spec");
  const formation::Spec& spec = *robot_.follow;
  leaders_ = spec.leaders;
  declared_fallback_ = spec.fallback;
  followed_ = !sc.graph.followersOf(robot).empty() ||
              std::any_of(sc.robots.begin(), sc.robots.end(), [&](const auto& r) {
                return r.follow && r.follow->fallback == robot;  // a declared fallback is followed too
              });
  law_ = control::makeFollowerController(robot_.law, robot_.limits, scenario::followerSpec(spec));
  needs_leader_velocity_ = robot_.law.kind == control::LawKind::Psfb;
  for (int id : leaders_) tracks_[id] = {};
  if (declared_fallback_) tracks_[*declared_fallback_] = {};
  if (needs_leader_velocity_) {
    for (auto& [id, tr] : tracks_) {
      estimation::LeaderVelocityDukfConfig cfg;
      cfg.d = robot_.limits.d;
      cfg.forgetting = 0.995;  // follow a leader whose velocity changes (§3.4)
      tr.dukf = std::make_unique<estimation::LeaderVelocityDukf>(cfg);
    }
  }
  mode_ = leaders_.size() == 2 ? Mode::TwoLf : Mode::Lf;
  std::map<int, double> offsets;
  for (const auto& r : sc.robots) offsets[r.id] = r.limits.d;
  shape_ = formation::designedShape(sc.graph, offsets);
  for (int id : leaders_) {  // the bearings its formation has it look at
    std::optional<double> bearing;
    if (leaders_.size() == 1) bearing = spec.second;
    else if (const auto p = formation::designedLfSpec(shape_, id, robot, robot_.limits.d))
      bearing = p->alpha;
    if (bearing) blind_pan_ = std::max(blind_pan_, std::abs(*bearing) + kBlindMargin);
  }
}

bool ControllerCore::visible(int id, double t) const {
  const Track& tr = tracks_.at(id);
  return tr.last_seen && t - *tr.last_seen <= kLeaderLostAfter + 1e-9;
}

void ControllerCore::resume(const core::Pose2& odom_pose) {
  pose_ = robot_.pose.compose(odom_pose);
  if (leader_) leader_->resumeAt(robot_.pose, pose_);
}

control::Command ControllerCore::step(double t, double v, double w,
                                      const std::optional<std::vector<Seen>>& frame, double pan) {
  // Dead reckoning of the own pose from odometry (exact for constant v, w over dt).
  const double th = pose_.theta;
  if (std::abs(w) > 1e-9) {
    pose_.x += v / w * (std::sin(th + w * dt_) - std::sin(th));
    pose_.y -= v / w * (std::cos(th + w * dt_) - std::cos(th));
  } else {
    pose_.x += v * dt_ * std::cos(th);
    pose_.y += v * dt_ * std::sin(th);
  }
  pose_.theta = core::wrapAngle(th + w * dt_);
  status_ = {};
  const bool from_sent = delayed_actuation_ && !leader_;
  const control::Command c = leader_ ? leader_->step(t, pose_, v, w, dt_)
                                     : followerStep(t, from_sent ? sent_v_ : v,
                                                    from_sent ? sent_w_ : w, frame);
  status_.law = c.status;
  status_.fallback_leader = fallback_leader_;
  const control::Command law = sanitize(c);
  safety_outcome_ = {law, false, std::nullopt, 0.0};
  if (!safety_) {
    sent_v_ = law.v;
    sent_w_ = law.w;
    return law;
  }
  // Every robot in the frame, not only the leaders: the filter keeps clear of all.
  if (frame) {
    for (const Seen& s : *frame)
      neighbours_.see(t, pose_, robot_.limits.d, s.id, s.ell, s.alpha, s.theta);
    blind_.reset();
    if (std::isfinite(pan)) {
      blind_ = control::BlindSpots{blind_ahead_ && placed_ && std::abs(core::wrapAngle(pan)) > blind_pan_};
    }
  }
  std::vector<control::Neighbour> around = neighbours_.at(t, pose_.position());
  for (auto& n : around)
    if (auto it = half_bodies_.find(n.id); it != half_bodies_.end()) n.half_body = it->second;
  safety_outcome_ = safety_->filter(law, pose_, v, w, around, dt_, blind_);
  status_.safety = safety_outcome_.active;
  sent_v_ = safety_outcome_.command.v;
  sent_w_ = safety_outcome_.command.w;
  return safety_outcome_.command;
}

control::Command ControllerCore::followerStep(double t, double v, double w,
                                              const std::optional<std::vector<Seen>>& frame) {
  if (frame) {
    last_frame_ = t;
    for (auto& [id, tr] : tracks_) {
      auto it =
          std::find_if(frame->begin(), frame->end(), [&](const Seen& s) { return s.id == id; });
      tr.view = {};
      if (it != frame->end() && std::isfinite(it->ell) && std::isfinite(it->alpha) &&
          std::isfinite(it->theta)) {
        tr.view.valid = true;
        tr.view.ell = it->ell;
        tr.view.alpha = it->alpha;
        tr.view.theta = it->theta;
        tr.last_seen = t;
        tr.last_beta = core::wrapAngle(it->alpha + it->theta);
        tr.heading_seen = pose_.theta;
        turned_ = 0.0;
        // The leader's axle in the dead-reckoned frame: the camera point d
        // ahead plus ell along the bearing beta (eq 5.1, 5.4).
        const double bearing = pose_.theta + tr.last_beta;
        tr.path.emplace_back(t, Eigen::Vector2d(pose_.x + robot_.limits.d * std::cos(pose_.theta) +
                                                    it->ell * std::cos(bearing),
                                                pose_.y + robot_.limits.d * std::sin(pose_.theta) +
                                                    it->ell * std::sin(bearing)));
        if (tr.dukf) {
          const auto est = tr.dukf->update(t, it->ell, it->alpha, it->theta, v, w);
          if (est.valid && std::isfinite(est.v_leader) && std::isfinite(est.w_leader))
            tr.view.leader_u = Eigen::Vector2d(est.v_leader, est.w_leader);
        }
      }
    }
  }
  for (auto& [id, tr] : tracks_)  // keep one sample older than the window: the speed's base
    while (tr.path.size() > 1 && tr.path[1].first <= t - kMotionWindow) tr.path.pop_front();
  updateDeparted();
  control::FollowerSample sample;
  sample.t = t;
  sample.fresh = frame.has_value();
  sample.v = v;
  sample.w = w;
  for (std::size_t i = 0; i < leaders_.size() && i < 2; ++i)
    sample.leaders[i] = tracks_[leaders_[i]].view;
  // The spec's law runs every tick so its observer stays in step with time.
  const control::Command primary = law_->step(sample, dt_);

  const bool all_visible =
      std::all_of(leaders_.begin(), leaders_.end(), [&](int id) { return usable(id, t); });
  if (blind_ahead_ && all_visible && frame && !placed_) {  // only safety.blind: all asks
    // Near its place: lf (ell, alpha), 2lf (ell_ik, ell_jk) of the spec.
    const formation::Spec& spec = *robot_.follow;
    const auto& a = tracks_.at(leaders_[0]).view;
    const double second = leaders_.size() == 1 ? a.alpha : tracks_.at(leaders_[1]).view.ell;
    const double off = a.valid ? std::max(std::abs(a.ell - spec.ell), std::abs(second - spec.second))
                               : std::numeric_limits<double>::infinity();
    if (off >= kPlacedWithin) near_since_.reset();
    else if (!near_since_) near_since_ = t;
    // In its place at the first sight of its leaders: the scenario started
    // the formation formed (the bench's wedge).
    placed_ = (!leaders_seen_ && off < kStartedWithin) ||
              (near_since_ && t - *near_since_ >= kPlacedFor - 1e-9);
  }
  leaders_seen_ = leaders_seen_ || all_visible;
  const bool never_seen_one = std::any_of(
      leaders_.begin(), leaders_.end(), [&](int id) { return !tracks_.at(id).last_seen; });
  if (leaders_.size() == 2 && !all_visible && never_seen_one && t < kAcquireTimeout) {
    fallback_.reset();
    fallback_leader_.reset();
    mode_ = Mode::Acquiring;
    // A never-seen leader's view is invalid, so the spec's law is already
    // slowing down safely ("leader lost"): keep its command.
    return primary;
  }
  // Both leaders in one line of sight (|sin delta| < sin_delta_min, Remark
  // 5.1.5): the spec's law only slows down there, and a follower behind the
  // line through its leaders falls further behind along it, for good (seven.yaml's
  // robot 6, caught up after a restart on the line through robots 1 and 3:
  // never settled in 65 s). It follows one leader at its designed place
  // instead, from where the two are apart again, until they are seen
  // kSingularClear apart.
  if (leaders_.size() != 2 || !all_visible) {
    singular_ = false;
  } else if (primary.status == control::CommandStatus::TwoLeaderSingular) {
    singular_ = true;
  } else if (singular_ && frame) {
    const double delta = tracks_[leaders_[1]].last_beta - tracks_[leaders_[0]].last_beta;
    if (std::abs(std::sin(delta)) >= std::max(kSingularClear, 2.0 * robot_.law.sin_delta_min))
      singular_ = false;
  }
  std::optional<int> alternative;
  if (!all_visible || singular_) {
    if (declared_fallback_ && usable(*declared_fallback_, t)) {
      alternative = *declared_fallback_;
    } else if (singular_) {
      // The nearer one: in one line of sight it hides the other.
      alternative = tracks_[leaders_[0]].view.ell <= tracks_[leaders_[1]].view.ell ? leaders_[0]
                                                                                  : leaders_[1];
    } else if (leaders_.size() == 2) {
      for (int id : leaders_)
        if (usable(id, t)) alternative = id;  // Remark 5.1.5: keep the leader still in view
    }
  }
  if (!alternative) {
    fallback_.reset();
    fallback_leader_.reset();
    mode_ = all_visible ? (leaders_.size() == 2 ? Mode::TwoLf : Mode::Lf) : Mode::Stopped;
    if (!all_visible)
      if (auto turn = turnToLook(t, v, primary)) return *turn;
    return primary;  // the law itself slows down safely while a leader is not seen
  }
  if (!fallback_ || fallback_leader_ != *alternative) {
    // Take the follower's designed place relative to the leader it still sees
    // (the formation's shape, from the scenario every robot reads): from there
    // the lost leader is where the spec put it, in view. Holding the relative
    // position it happens to have instead can hold the lost leader hidden
    // behind the other one for good. Without a designed place: hold that.
    const auto& view = tracks_[*alternative].view;
    control::FollowerSpec spec;
    spec.mode_leaders = 1;
    spec.ell_d = view.ell;
    spec.second_d = view.alpha;
    if (const auto place =
            formation::designedLfSpec(shape_, *alternative, robot_.id, robot_.limits.d)) {
      spec.ell_d = place->ell;
      spec.second_d = place->alpha;
    }
    spec.ell_d = std::max(spec.ell_d, robot_.law.ell_min + 0.1);
    fallback_ = control::makeFollowerController(robot_.law, robot_.limits, spec);
    fallback_leader_ = alternative;
    fallback_place_ = spec;
  }
  control::FollowerSample fs = sample;
  fs.leaders = {tracks_[*alternative].view, control::LeaderView{}};
  mode_ = Mode::LfFallback;
  return fallback_->step(fs, dt_);
}

std::optional<double> ControllerCore::speedOf(const Track& tr) const {
  if (tr.path.size() < 2) return std::nullopt;
  const auto& [t0, p0] = tr.path.front();
  const auto& [t1, p1] = tr.path.back();
  if (t1 - t0 < 0.9 * kMotionWindow) return std::nullopt;
  return (p1 - p0).norm() / (t1 - t0);
}

void ControllerCore::updateDeparted() {
  if (leaders_.size() != 2) return;
  for (int k = 0; k < 2; ++k) {
    Track& a = tracks_.at(leaders_[k]);
    const auto va = speedOf(a);
    const auto vb = speedOf(tracks_.at(leaders_[1 - k]));
    if (!a.departed && va && vb && *va < kStoppedBelow && *vb > kMovingAbove)
      a.departed = true;
    else if (a.departed && va && *va > kMovingAbove)
      a.departed = false;
  }
}

std::optional<control::Command> ControllerCore::turnToLook(double t, double v,
                                                           const control::Command& law) {
  // The leader seen last (the two-leader follower's either), if it left behind.
  const Track* last = nullptr;
  for (int id : leaders_) {
    const Track& tr = tracks_.at(id);
    if (tr.last_seen && (!last || *tr.last_seen > *last->last_seen)) last = &tr;
  }
  if (!last || t - *last->last_seen < kTurnToLookAfter || std::abs(v) >= kTurnToLookBelow ||
      turned_ >= 2.0 * M_PI)
    return std::nullopt;
  // Its bearing now, had it stood still: the own turn since moves it the other way.
  const double beta =
      core::wrapAngle(last->last_beta - core::wrapAngle(pose_.theta - last->heading_seen));
  // Lost in front: the pan looks for it first. Lost for long while frames
  // keep coming (the camera works): it may have driven off anywhere (a
  // restarted leader catching up passes its stopped followers), so look round.
  // Only a robot nobody follows: turning in place swings its followers'
  // places round it, and they race round it after them.
  const bool long_lost = !followed_ && t - *last->last_seen >= kLookAroundAfter && last_frame_ &&
                         t - *last_frame_ <= kLookAroundFrames;
  if (turned_ == 0.0) {
    if (std::abs(beta) <= kTurnToLookBeyond && !long_lost) return std::nullopt;
    // Lost behind: toward where it stood. Lost in front for long: a sweep
    // (one way round), since it is not where it was.
    sweep_ = std::abs(beta) <= kTurnToLookBeyond ? std::copysign(1.0, beta) : 0.0;
  }
  control::Command c = law;  // its v: the safe stop
  c.w = std::copysign(std::min(kTurnToLookRate, robot_.limits.wmax), sweep_ != 0.0 ? sweep_ : beta);
  turned_ += std::abs(c.w) * dt_;
  mode_ = Mode::Turning;
  return c;
}

control::Command ControllerCore::sanitize(control::Command c) {
  const auto& lim = robot_.limits;
  if (!std::isfinite(c.v) || !std::isfinite(c.w)) {
    ++corrections_;
    c.v = 0.0;
    c.w = 0.0;
    status_.replaced = true;
    return c;
  }
  if (std::abs(c.v) > lim.vmax || std::abs(c.w) > lim.wmax) {
    ++corrections_;
    c.v = std::clamp(c.v, -lim.vmax, lim.vmax);
    c.w = std::clamp(c.w, -lim.wmax, lim.wmax);
    status_.clamped = true;
  }
  return c;
}

}  // namespace visform::controller_service
