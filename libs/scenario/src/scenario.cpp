#include "visform/scenario/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "visform/core/angles.hpp"
#include "visform/core/error.hpp"
#include "faults_reader.hpp"
#include "yaml_reader.hpp"

namespace visform::scenario {

using detail::MapReader;

namespace {

// Fields a robot may set itself or inherit from `defaults:`.
struct RobotDefaults {
  control::RobotLimits limits;
  BodyConfig body;
  control::LawConfig law;
  double speed = 0.0;
};

// law.string: `true` / `false`, or a map of the reference's constants
// (control::StringConfig, libs/control/string_reference.hpp).
// Like every law key, it overrides the inherited settings key by key.
control::StringConfig readString(MapReader& m, control::StringConfig c) {
  const YAML::Node n = m.raw("string");
  if (n.IsScalar()) {
    c.on = m.boolean("string", c.on);
    return c;
  }
  if (!n.IsMap()) m.fail("string", "expected true, false or a map {heading_lag, turn_lag, v_floor, min_lag, headway, speed_memory}");
  MapReader r = m.map("string");
  c.on = r.boolean("on", true);
  c.heading_lag = r.positive("heading_lag", c.heading_lag);
  c.turn_lag = r.positive("turn_lag", c.turn_lag);
  c.v_floor = r.positive("v_floor", c.v_floor);
  c.min_lag = r.positive("min_lag", c.min_lag);
  c.headway = r.nonNegative("headway", c.headway);
  c.speed_memory = r.positive("speed_memory", c.speed_memory);
  r.finish();
  return c;
}

// safety: every follower's filter (control::SafetyConfig); on without the section.
control::SafetyConfig readSafety(MapReader m, control::SafetyConfig s) {
  s.enabled = m.boolean("enabled", s.enabled);
  s.distance = m.positive("distance", s.distance);
  s.gamma = m.positive("gamma", s.gamma);
  s.memory = m.nonNegative("memory", s.memory);
  if (s.memory > 60.0) m.fail("memory", "must be at most 60 s");
  s.leaders = m.boolean("leaders", s.leaders);
  s.window = m.nonNegative("window", s.window);
  s.blind_speed = m.nonNegative("blind_speed", s.blind_speed);
  const std::string blind = m.choice("blind", s.blind == control::SafetyConfig::Blind::All ? "all"
                                             : s.blind == control::SafetyConfig::Blind::Reverse
                                                 ? "reverse"
                                                 : "off",
                                     {"off", "reverse", "all"});
  s.blind = blind == "all"       ? control::SafetyConfig::Blind::All
            : blind == "reverse" ? control::SafetyConfig::Blind::Reverse
                                 : control::SafetyConfig::Blind::Off;
  m.finish();
  return s;
}

control::LawConfig readLaw(MapReader m, control::LawConfig law) {
  const std::string type = m.choice("type", law.kind == control::LawKind::Psfb   ? "psfb"
                                            : law.kind == control::LawKind::Rsfb ? "rsfb"
                                                                                 : "ofb",
                                    {"psfb", "rsfb", "ofb"});
  law.kind = type == "psfb" ? control::LawKind::Psfb
             : type == "rsfb" ? control::LawKind::Rsfb
                              : control::LawKind::Ofb;
  if (m.has("k")) {
    auto k = m.numbers("k", 2, 2);
    if (k[0] <= 0 || k[1] <= 0) m.fail("k", "gains must be > 0");
    law.k1 = k[0], law.k2 = k[1];
  }
  if (m.has("beta")) {
    auto b = m.numbers("beta", 2, 2);
    if (b[0] < 0 || b[1] < 0) m.fail("beta", "gains must be >= 0");
    law.beta1 = b[0], law.beta2 = b[1];
  }
  law.robust_switch = m.choice("switch", law.robust_switch == control::RobustSwitch::Tanh ? "tanh" : "sign",
                               {"tanh", "sign"}) == "tanh"
                          ? control::RobustSwitch::Tanh
                          : control::RobustSwitch::Sign;
  law.eps0 = m.positive("eps0", law.eps0);
  law.kz = m.positive("kz", law.kz);
  law.vmin = m.positive("vmin", law.vmin);
  law.ell_min = m.positive("ell_min", law.ell_min);
  law.omega_max = m.positive("omega_max", law.omega_max);
  law.safe_decel = m.positive("safe_decel", law.safe_decel);
  law.backstep_eps = m.positive("backstep_eps", law.backstep_eps);
  if (m.has("hgo")) {
    MapReader h = m.map("hgo");
    law.hgo_eps = h.positive("eps", law.hgo_eps);
    if (h.has("alpha")) {
      law.hgo_alpha = h.numbers("alpha", 1, 6);
      for (double a : law.hgo_alpha)
        if (!(a > 0)) h.fail("alpha", "Hurwitz coefficients must all be > 0");
    }
    law.hgo_saturation = h.positive("saturation", law.hgo_saturation);
    law.hgo_model = h.boolean("model", law.hgo_model);
    h.finish();
  }
  if (m.has("string")) law.string = readString(m, law.string);
  m.finish();
  return law;
}

void readRobotFields(MapReader& m, RobotDefaults& d) {
  d.limits.d = m.nonNegative("d", d.limits.d);
  d.limits.vmax = m.positive("vmax", d.limits.vmax);
  d.limits.wmax = m.positive("wmax", d.limits.wmax);
  d.limits.Fmax = m.positive("Fmax", d.limits.Fmax);
  d.limits.Tmax = m.positive("Tmax", d.limits.Tmax);
  d.speed = m.number("speed", d.speed);
  if (m.has("body")) {
    MapReader b = m.map("body");
    d.body.length = b.positive("length", d.body.length);
    d.body.width = b.positive("width", d.body.width);
    d.body.height = b.positive("height", d.body.height);
    b.finish();
  }
  if (m.has("law")) d.law = readLaw(m.map("law"), d.law);
}

// A non-empty list of fixed-length number rows, e.g. points: [[0, 1], [2, 3]].
std::vector<std::vector<double>> readRows(MapReader& m, const std::string& key, std::size_t n,
                                          const std::string& shape) {
  const YAML::Node pts = m.raw(key);
  if (!pts || !pts.IsSequence() || pts.size() == 0) m.fail(key, "expected a list of " + shape);
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const std::string f = m.fieldOf(key) + "[" + std::to_string(i) + "]";
    if (!pts[i].IsSequence() || pts[i].size() != n)
      detail::failAt(m.file(), pts[i].Mark().line + 1, f, "expected " + shape);
    std::vector<double> row;
    for (std::size_t k = 0; k < n; ++k) row.push_back(detail::toNumber(pts[i][k], m.file(), f));
    rows.push_back(std::move(row));
  }
  return rows;
}

control::TrajectoryConfig readTrajectory(MapReader m) {
  control::TrajectoryConfig t;
  const std::string type = m.choice("type", "", {"line", "circle", "waypoints", "profile"});
  t.accel_gain = m.positive("accel_gain", t.accel_gain);
  if (type == "line") {
    t.kind = control::TrajectoryKind::Line;
    t.v = m.number("v");
  } else if (type == "circle") {
    t.kind = control::TrajectoryKind::Circle;
    t.v = m.number("v");
    t.w = m.number("w");
  } else if (type == "waypoints") {
    t.kind = control::TrajectoryKind::Waypoints;
    t.v = m.positive("v", t.v);
    t.waypoint_radius = m.positive("radius", t.waypoint_radius);
    t.heading_gain = m.positive("heading_gain", t.heading_gain);
    for (const auto& row : readRows(m, "points", 2, "[x, y]")) t.waypoints.push_back({row[0], row[1]});
  } else if (type == "profile") {
    t.kind = control::TrajectoryKind::Profile;
    for (const auto& row : readRows(m, "points", 3, "[t, v, w]")) {
      if (!t.profile.empty() && row[0] <= t.profile.back()[0]) m.fail("points", "times must increase");
      t.profile.push_back({row[0], row[1], row[2]});
    }
  } else {
    m.fail("type", "missing (required): line, circle, waypoints or profile");
  }
  m.finish();
  return t;
}

formation::Spec readFollow(MapReader m) {
  formation::Spec s;
  if (m.has("leader") == m.has("leaders"))
    m.failHere("give either 'leader: <id>' (leader-follower) or 'leaders: [i, j]' (two-leader)");
  if (m.has("leader")) {
    s.leaders = {m.integer("leader")};
    s.ell = m.number("ell");
    if (m.has("alpha") == m.has("alpha_deg"))
      m.failHere("give the bearing spec as exactly one of 'alpha' [rad] or 'alpha_deg'");
    s.second = m.has("alpha") ? m.number("alpha") : core::deg2rad(m.number("alpha_deg"));
  } else {
    for (double v : m.numbers("leaders", 1, 64)) {
      if (v != std::floor(v)) m.fail("leaders", "robot ids are integers");
      s.leaders.push_back(static_cast<int>(v));
    }
    if (s.leaders.size() != 2)
      m.fail("leaders", "a two-leader follower has exactly 2 leaders, got " +
                            std::to_string(s.leaders.size()));
    auto ell = m.numbers("ell", 2, 2);
    s.ell = ell[0];
    s.second = ell[1];
  }
  if (m.has("fallback")) s.fallback = m.integer("fallback");
  m.finish();
  return s;
}

}  // namespace

const RobotConfig& Scenario::robot(int id) const {
  for (const auto& r : robots)
    if (r.id == id) return r;
  throw core::InputError("scenario '" + name + "' has no robot " + std::to_string(id));
}

std::vector<int> Scenario::followers() const {
  std::vector<int> out;
  for (int id : graph.topologicalOrder())
    if (!robot(id).isLeader()) out.push_back(id);
  return out;
}

Scenario parseScenario(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    detail::failAt(origin, e.mark.line + 1, "<yaml>", e.msg);
  }
  if (!root || root.IsNull()) detail::failAt(origin, 1, "<top>", "the file is empty");
  Scenario sc;
  sc.path = origin;
  MapReader top(root, "", &origin);
  sc.name = top.text("name", std::filesystem::path(origin).stem().string());
  const double seed = top.number("seed", 1);
  if (seed < 0 || seed != std::floor(seed)) top.fail("seed", "must be a non-negative integer");
  sc.seed = static_cast<std::uint64_t>(seed);

  {
    MapReader t = top.map("time");
    sc.time.dt = t.positive("dt", sc.time.dt);
    sc.time.duration = t.positive("duration", sc.time.duration);
    // Every program counts ticks as duration / dt in 64-bit integers of
    // nanoseconds; beyond kMaxTicks a run would not end in any sensible time.
    if (sc.time.duration < sc.time.dt)
      t.fail("duration", "must be at least one time.dt (" + std::to_string(sc.time.dt) + " s)");
    if (sc.time.duration / sc.time.dt > kMaxTicks) {
      std::ostringstream why;
      why << "must be at most " << kMaxTicks * sc.time.dt << " s (10^9 ticks of time.dt = "
          << sc.time.dt << " s), got " << sc.time.duration;
      t.fail("duration", why.str());
    }
    sc.time.substeps = t.integer("substeps", sc.time.substeps);
    if (sc.time.substeps < 1 || sc.time.substeps > 1000) t.fail("substeps", "must be in 1..1000");
    if (t.has("measurement_period") && t.raw("measurement_period").IsScalar() &&
        t.raw("measurement_period").Scalar() == "continuous") {
      sc.time.measurement_period = 0.0;
    } else {
      sc.time.measurement_period = t.positive("measurement_period", sc.time.dt);
      const double ratio = sc.time.measurement_period / sc.time.dt;
      if (std::abs(ratio - std::round(ratio)) > 1e-6 || ratio < 1 - 1e-9)
        t.fail("measurement_period", "must be 'continuous' or a whole multiple of time.dt");
    }
    t.finish();
  }
  if (top.has("measurement")) {
    MapReader m = top.map("measurement");
    sc.measurement.noise = m.boolean("noise", false);
    if (m.has("bias")) {
      auto b = m.numbers("bias", 3, 3);
      sc.measurement.bias = {b[0], b[1], b[2]};
    }
    if (m.has("covariance")) {
      auto c = m.numbers("covariance", 3, 3);
      for (double v : c)
        if (v < 0) m.fail("covariance", "variances must be >= 0");
      sc.measurement.covariance = {c[0], c[1], c[2]};
    }
    m.finish();
  }
  if (top.has("camera")) {
    MapReader c = top.map("camera");
    auto& cam = sc.camera;
    cam.width = c.integer("width", cam.width);
    cam.height = c.integer("height", cam.height);
    if (cam.width < 16 || cam.width > 8192) c.fail("width", "must be in 16..8192");
    if (cam.height < 16 || cam.height > 8192) c.fail("height", "must be in 16..8192");
    cam.hfov_deg = c.positive("hfov_deg", cam.hfov_deg);
    if (cam.hfov_deg >= 170) c.fail("hfov_deg", "must be < 170");
    cam.mount_height = c.positive("mount_height", cam.mount_height);
    cam.period = c.positive("period", cam.period);
    cam.latency = c.nonNegative("latency", cam.latency);
    if (cam.latency > 0) {
      const double ticks = cam.latency / sc.time.dt;
      if (std::abs(ticks - std::round(ticks)) > 1e-6)
        c.fail("latency", "must be a whole multiple of time.dt");
      if (cam.latency > cam.period + 1e-9) c.fail("latency", "must be at most camera.period");
    }
    cam.pan = c.boolean("pan", cam.pan);
    cam.pan_rate = c.positive("pan_rate", cam.pan_rate);
    cam.rgb = c.boolean("rgb", cam.rgb);
    cam.noise_sigma = c.nonNegative("noise_sigma", cam.noise_sigma);
    cam.blur_sigma = c.nonNegative("blur_sigma", cam.blur_sigma);
    cam.gain = c.positive("gain", cam.gain);
    cam.offset = c.number("offset", cam.offset);
    cam.fog = c.nonNegative("fog", cam.fog);
    c.finish();
  }
  if (top.has("markers")) {
    MapReader k = top.map("markers");
    auto& mk = sc.markers;
    mk.face_width = k.positive("face_width", mk.face_width);
    mk.face_height = k.positive("face_height", mk.face_height);
    mk.radius = k.positive("radius", mk.radius);
    mk.mount_height = k.nonNegative("mount_height", mk.mount_height);
    mk.family = k.choice("family", mk.family, {"visform", "tag36h11", "aruco4x4_50"});
    if (k.has("faces")) {
      mk.faces.clear();
      for (double f : k.numbers("faces", 1, 8)) {
        if (f != std::floor(f) || f < 0 || f > 7) k.fail("faces", "sides are whole numbers 0..7");
        mk.faces.push_back(static_cast<int>(f));
      }
    }
    k.finish();
  }
  if (top.has("world")) {
    MapReader w = top.map("world");
    sc.world.mode = w.choice("mode", sc.world.mode, {"lockstep", "realtime"});
    sc.world.command_timeout = w.positive("command_timeout", sc.world.command_timeout);
    sc.world.physics_rate = w.positive("physics_rate", sc.world.physics_rate);
    if (w.has("odom_noise")) {
      auto n = w.numbers("odom_noise", 2, 2);
      if (n[0] < 0 || n[1] < 0) w.fail("odom_noise", "standard deviations must be >= 0");
      sc.world.odom_noise = {n[0], n[1]};
    }
    w.finish();
  }
  if (top.has("safety")) sc.safety = readSafety(top.map("safety"), sc.safety);

  RobotDefaults defaults;
  if (top.has("defaults")) {
    MapReader d = top.map("defaults");
    readRobotFields(d, defaults);
    d.finish();
  }

  if (!top.has("robots")) top.fail("robots", "missing (required): a list of robots");
  const YAML::Node list = top.raw("robots");
  if (!list.IsSequence() || list.size() == 0) top.fail("robots", "expected a non-empty list");
  std::map<int, int> line_of_id;
  for (std::size_t i = 0; i < list.size(); ++i) {
    MapReader m(list[i], "robots[" + std::to_string(i) + "]", &origin);
    RobotDefaults f = defaults;
    RobotConfig r;
    r.id = m.integer("id");
    r.line = m.line();
    if (r.id < 0 || r.id > 9999) m.fail("id", "must be in 0..9999");
    if (line_of_id.count(r.id))
      m.fail("id", "robot " + std::to_string(r.id) + " is already defined at line " +
                       std::to_string(line_of_id[r.id]));
    line_of_id[r.id] = r.line;
    auto p = m.numbers("pose", 3, 3);
    r.pose = {p[0], p[1], core::wrapAngle(p[2])};
    readRobotFields(m, f);
    r.limits = f.limits;
    r.body = f.body;
    r.law = f.law;
    r.speed = f.speed;
    if (std::abs(r.speed) > r.limits.vmax) m.fail("speed", "exceeds vmax");
    if (m.has("trajectory") == m.has("follow"))
      m.failHere("robot " + std::to_string(r.id) +
                 " needs exactly one of 'trajectory' (formation leader) or 'follow' (follower)");
    if (m.has("trajectory")) r.trajectory = readTrajectory(m.map("trajectory"));
    if (m.has("follow")) r.follow = readFollow(m.map("follow"));
    m.finish();
    sc.robots.push_back(std::move(r));
  }
  sc.faults = detail::readFaultSchedule(top, sc);
  top.finish();

  for (const auto& r : sc.robots) sc.graph.addRobot(r.id);
  for (const auto& r : sc.robots)
    if (r.follow) sc.graph.setSpec(r.id, *r.follow);
  formation::SpecBounds bounds;
  for (const auto& r : sc.robots) bounds.ell_min = std::min(bounds.ell_min, r.law.ell_min);
  const auto issues = sc.graph.validate(bounds);
  if (!issues.empty()) {
    // Point at the follower named by the first issue when there is one.
    int line = 1;
    for (const auto& r : sc.robots) {
      const std::string tag = " -> " + std::to_string(r.id);
      const std::string& w = issues.front().where;
      if (w == "robot " + std::to_string(r.id) ||
          (w.size() >= tag.size() && w.compare(w.size() - tag.size(), tag.size(), tag) == 0))
        line = r.line;
    }
    std::string msg = issues.front().str();
    for (std::size_t i = 1; i < issues.size(); ++i) msg += "; " + issues[i].str();
    detail::failAt(origin, line, "formation", msg);
  }
  return sc;
}

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw core::InputError(path + ":0: <file>: cannot open (does it exist?)");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseScenario(ss.str(), path);
}

control::FollowerSpec followerSpec(const formation::Spec& s) {
  control::FollowerSpec f;
  f.mode_leaders = static_cast<int>(s.leaders.size());
  f.ell_d = s.ell;
  f.second_d = s.second;
  return f;
}

int ticksPerFrame(const Scenario& sc) {
  return std::max(1, static_cast<int>(std::lround(sc.camera.period / sc.time.dt)));
}

int latencyTicks(const Scenario& sc) {
  return static_cast<int>(std::lround(sc.camera.latency / sc.time.dt));
}

}  // namespace visform::scenario
