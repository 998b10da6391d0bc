#include "visform/world/physics.hpp"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "visform/core/angles.hpp"
#include "visform/core/error.hpp"

namespace visform::world {
namespace {

// A contact is reported while the hulls are closer than this [m].
constexpr double kTouchTolerance = 1e-3;

double clampAbs(double x, double limit) { return std::clamp(x, -limit, limit); }

btVector3 headingOf(const btRigidBody& body) {
  return body.getWorldTransform().getBasis().getColumn(0);
}

double yawOf(const btRigidBody& body) {
  const btVector3 h = headingOf(body);
  return std::atan2(h.y(), h.x());
}

}  // namespace

struct Physics::Impl {
  struct Robot {
    BodyConfig cfg;
    std::unique_ptr<btBoxShape> box;
    std::unique_ptr<btCompoundShape> shape;
    std::unique_ptr<btDefaultMotionState> motion;
    std::unique_ptr<btRigidBody> body;
    double v_cmd = 0.0, w_cmd = 0.0;
  };

  PhysicsConfig cfg;
  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld dynamics{&dispatcher, &broadphase, &solver, &collision_config};
  btStaticPlaneShape ground_shape{btVector3(0, 0, 1), 0};
  std::unique_ptr<btRigidBody> ground;
  std::vector<Robot> robots;  // never reallocated after bodies are in the world: see addRobot
  std::vector<Contact> contacts;
  long steps = 0;

  explicit Impl(PhysicsConfig c) : cfg(c) {
    dynamics.setGravity(btVector3(0, 0, -cfg.gravity));
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, &ground_shape);
    info.m_friction = 0.0;  // the wheels, not Coulomb friction, carry the robots
    info.m_restitution = 0.0;
    ground = std::make_unique<btRigidBody>(info);
    ground->setUserIndex(-1);
    dynamics.addRigidBody(ground.get());
  }

  ~Impl() {
    for (auto& r : robots) dynamics.removeRigidBody(r.body.get());
    dynamics.removeRigidBody(ground.get());
  }

  Robot& at(int k) {
    if (k < 0 || k >= static_cast<int>(robots.size()))
      throw core::InputError("physics: no robot with index " + std::to_string(k));
    return robots[static_cast<std::size_t>(k)];
  }

  // eq 2.1: m v̇ = F, J ω̇ = T with F, T from the drive's velocity loop.
  void applyDrive(Robot& r) {
    btRigidBody& b = *r.body;
    const btVector3 h = headingOf(b);
    const double v = b.getLinearVelocity().dot(h);
    const double w = b.getAngularVelocity().z();
    const auto& lim = r.cfg.limits;
    const double F = clampAbs(r.cfg.mass * r.cfg.k_v * (r.v_cmd - v), lim.Fmax);
    const double T = clampAbs(r.cfg.inertia * r.cfg.k_w * (r.w_cmd - w), lim.Tmax);
    b.applyCentralForce(h * F);
    b.applyTorque(btVector3(0, 0, T));
  }

  // Ideal wheels: the velocity turns with the body (the wheels' centripetal
  // force), the lateral part left by contacts is cancelled up to the grip, and
  // |v| ≤ vmax, |ω| ≤ ωmax.
  void applyWheels(Robot& r, double yaw_before) {
    btRigidBody& b = *r.body;
    const double turn = core::angleDiff(yawOf(b), yaw_before);
    btVector3 vel = b.getLinearVelocity();
    const double vz = vel.z();
    vel.setZ(0);
    vel = vel.rotate(btVector3(0, 0, 1), turn);
    const btVector3 h = headingOf(b);
    const btVector3 n(-h.y(), h.x(), 0);
    const double fwd = clampAbs(vel.dot(h), r.cfg.limits.vmax);
    double lat = vel.dot(n);
    const double grip = cfg.lateral_grip * cfg.dt;
    lat = lat > 0 ? std::max(0.0, lat - grip) : std::min(0.0, lat + grip);
    b.setLinearVelocity(h * fwd + n * lat + btVector3(0, 0, vz));
    const double w = clampAbs(b.getAngularVelocity().z(), r.cfg.limits.wmax);
    b.setAngularVelocity(btVector3(0, 0, w));
  }

  void collectContacts() {
    contacts.clear();
    const int n = dispatcher.getNumManifolds();
    for (int i = 0; i < n; ++i) {
      const btPersistentManifold* m = dispatcher.getManifoldByIndexInternal(i);
      const int ia = m->getBody0()->getUserIndex();
      const int ib = m->getBody1()->getUserIndex();
      if (ia < 0 || ib < 0) continue;  // the ground
      Contact c{std::min(ia, ib), std::max(ia, ib), 0.0, 0.0, 0.0};
      bool touching = false;
      double closest = kTouchTolerance;
      for (int p = 0; p < m->getNumContacts(); ++p) {
        const btManifoldPoint& pt = m->getContactPoint(p);
        if (pt.getDistance() > kTouchTolerance) continue;
        touching = true;
        c.depth = std::max(c.depth, -static_cast<double>(pt.getDistance()));
        if (pt.getDistance() <= closest) {
          closest = pt.getDistance();
          c.x = pt.getPositionWorldOnA().x();
          c.y = pt.getPositionWorldOnA().y();
        }
      }
      if (touching) contacts.push_back(c);
    }
    std::sort(contacts.begin(), contacts.end(), [](const Contact& p, const Contact& q) {
      return p.a != q.a ? p.a < q.a : p.b < q.b;
    });
  }
};

Physics::Physics(PhysicsConfig cfg) : impl_(std::make_unique<Impl>(cfg)) {
  if (!(cfg.dt > 0.0)) throw core::InputError("physics: dt must be > 0");
}

Physics::~Physics() = default;

int Physics::addRobot(const BodyConfig& body, const core::Pose2& pose, double v0) {
  if (!(body.length > 0 && body.width > 0 && body.height > 0 && body.mass > 0 && body.inertia > 0))
    throw core::InputError("physics: robot body needs positive size, mass and inertia");
  if (!pose.isFinite()) throw core::InputError("physics: robot pose is not finite");
  auto& robots = impl_->robots;
  // Bodies hold pointers into their Robot's shapes; those live on the heap, so
  // moving Robot records on reallocation keeps them valid.
  Impl::Robot r;
  r.cfg = body;
  r.box = std::make_unique<btBoxShape>(btVector3(body.length / 2, body.width / 2, body.height / 2));
  r.shape = std::make_unique<btCompoundShape>();
  btTransform child;
  child.setIdentity();
  child.setOrigin(btVector3(body.hull_offset, 0, 0));
  r.shape->addChildShape(child, r.box.get());
  btTransform start;
  start.setIdentity();
  start.setOrigin(btVector3(pose.x, pose.y, body.height / 2));
  start.setRotation(btQuaternion(btVector3(0, 0, 1), pose.theta));
  r.motion = std::make_unique<btDefaultMotionState>(start);
  // The body frame is the axle midpoint; J about the vertical axis is eq 2.1's.
  const btVector3 inertia(body.inertia, body.inertia, body.inertia);
  btRigidBody::btRigidBodyConstructionInfo info(body.mass, r.motion.get(), r.shape.get(), inertia);
  // Bullet multiplies the two bodies' coefficients: take square roots so that
  // robot–robot contacts get the configured values (the ground has 0).
  info.m_friction = std::sqrt(impl_->cfg.robot_friction);
  info.m_restitution = std::sqrt(impl_->cfg.restitution);
  info.m_linearDamping = 0.0;
  info.m_angularDamping = 0.0;
  r.body = std::make_unique<btRigidBody>(info);
  r.body->setAngularFactor(btVector3(0, 0, 1));  // planar: yaw only, never tips over
  r.body->setActivationState(DISABLE_DEACTIVATION);
  v0 = clampAbs(std::isfinite(v0) ? v0 : 0.0, body.limits.vmax);
  r.body->setLinearVelocity(btVector3(std::cos(pose.theta), std::sin(pose.theta), 0) * v0);
  r.v_cmd = v0;
  const int index = static_cast<int>(robots.size());
  r.body->setUserIndex(index);
  impl_->dynamics.addRigidBody(r.body.get());
  robots.push_back(std::move(r));
  return index;
}

void Physics::setCommand(int robot, double v_cmd, double w_cmd) {
  auto& r = impl_->at(robot);
  if (!std::isfinite(v_cmd) || !std::isfinite(w_cmd)) {
    v_cmd = 0.0;  // a non-finite command brakes
    w_cmd = 0.0;
  }
  r.v_cmd = clampAbs(v_cmd, r.cfg.limits.vmax);
  r.w_cmd = clampAbs(w_cmd, r.cfg.limits.wmax);
}

void Physics::step() {
  auto& im = *impl_;
  std::vector<double> yaw(im.robots.size());
  for (std::size_t k = 0; k < im.robots.size(); ++k) {
    yaw[k] = yawOf(*im.robots[k].body);
    im.applyDrive(im.robots[k]);
  }
  im.dynamics.stepSimulation(im.cfg.dt, 0);  // exactly one step of dt
  for (std::size_t k = 0; k < im.robots.size(); ++k) im.applyWheels(im.robots[k], yaw[k]);
  im.collectContacts();
  ++im.steps;
}

BodyState Physics::state(int robot) const {
  const btRigidBody& b = *impl_->at(robot).body;
  const btVector3 o = b.getWorldTransform().getOrigin();
  const btVector3 h = headingOf(b);
  const btVector3 n(-h.y(), h.x(), 0);
  BodyState s;
  s.pose = {o.x(), o.y(), core::wrapAngle(std::atan2(h.y(), h.x()))};
  s.v = b.getLinearVelocity().dot(h);
  s.w = b.getAngularVelocity().z();
  s.v_lateral = b.getLinearVelocity().dot(n);
  return s;
}

const std::vector<Contact>& Physics::contacts() const { return impl_->contacts; }
int Physics::size() const { return static_cast<int>(impl_->robots.size()); }
double Physics::time() const { return static_cast<double>(impl_->steps) * impl_->cfg.dt; }
const PhysicsConfig& Physics::config() const { return impl_->cfg; }

}  // namespace visform::world
