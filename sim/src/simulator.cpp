#include "wbl/sim/simulator.hpp"

#include <box2d/b2_distance.h>
#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>

#include "wbl/kinematics/panda.hpp"

namespace wbl::sim {
namespace panda = kinematics::panda;

namespace {

/// Counts base-vs-obstacle contacts and the largest normal impulse (Box2D 2.4 manual: the listener, not the
/// contact list, sees transient contacts).
class ContactCounter final : public b2ContactListener {
 public:
  void BeginContact(b2Contact* /*contact*/) override { ++begin; }
  void PostSolve(b2Contact* contact, const b2ContactImpulse* impulse) override {
    const int n = contact->GetManifold()->pointCount;
    for (int i = 0; i < n; ++i) step_max_impulse = std::max(step_max_impulse, double(impulse->normalImpulses[i]));
  }
  std::uint32_t begin = 0;
  double step_max_impulse = 0.0;
};

/// Penetration depth of two convex polygons given in W (separating-axis theorem on the true geometry); > 0 when
/// they overlap, <= 0 (a lower bound of the gap) otherwise.
double sat_penetration(const b2Vec2* a, int na, const b2Vec2* b, int nb) {
  double pen = 1e9;
  const b2Vec2* polys[2] = {a, b};
  const int counts[2] = {na, nb};
  for (int p = 0; p < 2; ++p) {
    for (int i = 0; i < counts[p]; ++i) {
      const b2Vec2 e = polys[p][(i + 1) % counts[p]] - polys[p][i];
      const double nx = -double(e.y), ny = double(e.x);
      const double len = std::sqrt(nx * nx + ny * ny);
      double amin = 1e18, amax = -1e18, bmin = 1e18, bmax = -1e18;
      for (int k = 0; k < na; ++k) {
        const double d = (nx * a[k].x + ny * a[k].y) / len;
        amin = std::min(amin, d);
        amax = std::max(amax, d);
      }
      for (int k = 0; k < nb; ++k) {
        const double d = (nx * b[k].x + ny * b[k].y) / len;
        bmin = std::min(bmin, d);
        bmax = std::max(bmax, d);
      }
      pen = std::min(pen, std::min(amax, bmax) - std::max(amin, bmin));
    }
  }
  return pen;
}

}  // namespace

struct Simulator::Physics {
  b2World world{b2Vec2(0.0f, 0.0f)};
  b2Body* ground = nullptr;
  b2Body* base = nullptr;
  ContactCounter listener;
  // Core polygons (shrunk by the skin) in body coordinates, for b2Distance and the true-geometry SAT.
  b2PolygonShape base_shape;
  std::array<b2PolygonShape, kObstacleCapacity> obstacle_shapes{};
  int obstacle_count = 0;
  double base_hx = 0.0, base_hy = 0.0;  ///< true half sizes
};

Status SimConfig::validate(const char** field) const noexcept {
  auto bad = [field](const char* f) noexcept {
    if (field != nullptr) *field = f;
    return Status::kInvalidConfig;
  };
  if (step_us == 0 || step_us > 100000) return bad("step_us");
  if (velocity_iterations < 1 || position_iterations < 1) return bad("solver iterations");
  const double pos[] = {base_length, base_width, base_mass, base_max_force, base_max_torque};
  for (double v : pos) {
    if (!(std::isfinite(v) && v > 0.0)) return bad("base geometry or force limits");
  }
  if (base_length <= kMinObstacleSide || base_width <= kMinObstacleSide) return bad("footprint");
  if (!(std::isfinite(arm_lag_s) && arm_lag_s >= 0.0)) return bad("arm_lag");
  if (!ok(shaper.validate())) return bad("base command shaper");
  if (!ok(kinematics::validate(mount))) return bad("mount");
  if (!base_start.allFinite()) return bad("base_start");
  if (!object_start.allFinite()) return bad("object_start");
  // Box2D is float32: keep the scene near the origin (Box2D 2.4 manual, quantization).
  if (std::abs(base_start[0]) > 20.0 || std::abs(base_start[1]) > 20.0) return bad("base_start");
  for (int j = 0; j < kArmDof; ++j) {
    if (!(arm_start[j] >= panda::kQMin[j] && arm_start[j] <= panda::kQMax[j])) return bad("arm_start");
  }
  if (world::validate(obstacles) != Status::kOk) return bad("obstacles");
  static_assert(kMinObstacleSide >= 2.0 * double(b2_polygonRadius), "a box must be thicker than its two skins");
  for (int i = 0; i < obstacles.count; ++i) {
    const world::Obstacle& b = obstacles.boxes[static_cast<std::size_t>(i)];
    if (!(b.x_max - b.x_min > kMinObstacleSide && b.y_max - b.y_min > kMinObstacleSide)) return bad("obstacles");
  }
  if (!(std::isfinite(capture_tolerance) && capture_tolerance > 0.0)) return bad("capture_tolerance");
  if (arm_model != ArmModel::kKinematic && arm_model != ArmModel::kDynamic) return bad("arm");
  if (!ok(arm_dynamics.validate())) return bad("arm dynamics (payload)");
  return Status::kOk;
}

SimConfig SimConfig::defaults() noexcept {
  SimConfig c{};
  for (int j = 0; j < kArmDof; ++j) c.arm_start[j] = panda::kQReady[j];
  c.obstacles = world::paper_lab();
  return c;
}

Simulator::Simulator() = default;
Simulator::~Simulator() = default;

Status Simulator::configure(const SimConfig& cfg) {
  if (!ok(cfg.validate())) return Status::kInvalidConfig;  // the caller names the field with cfg.validate(&field)
  if (!ok(arm_dyn_.configure(cfg.arm_dynamics))) return Status::kInvalidConfig;
  cfg_ = cfg;
  configured_ = true;
  return reset();
}

// Box2D allocates a contact (and grows its small-object pool) the first time two fixtures' bounding boxes overlap.
// Without this, the first time the base nears a table that allocation happens in the middle of a run. Here one
// throw-away body overlapping the first obstacle makes Box2D create, and on destruction pool, one contact before
// the run starts. Step(0) does collision only: nothing moves, and the contact listener is detached meanwhile.
void Simulator::prime_contact_pool(Physics& ph) noexcept {
  if (ph.obstacle_count == 0) return;
  b2BodyDef pd;
  pd.type = b2_dynamicBody;
  pd.position = ph.obstacle_shapes[0].m_centroid;
  b2Body* probe = ph.world.CreateBody(&pd);
  b2FixtureDef fd;
  fd.shape = &ph.base_shape;
  fd.density = 1.0f;
  probe->CreateFixture(&fd);
  ph.world.SetContactListener(nullptr);
  ph.world.Step(0.0f, 1, 1);
  ph.world.DestroyBody(probe);
  ph.world.SetContactListener(&ph.listener);
}

Status Simulator::reset() {
  if (!configured_) return Status::kNotInitialized;
  if (!ok(shaper_.configure(cfg_.shaper))) return Status::kInvalidConfig;
  phys_ = std::make_unique<Physics>();
  Physics& ph = *phys_;
  ph.world.SetAllowSleeping(false);
  ph.world.SetContactListener(&ph.listener);
  const float skin = b2_polygonRadius;

  // Static obstacles: boxes shrunk by the polygon skin so that contact happens at the true faces (§3.2: otherwise
  // the body rests ~2 cm off the geometry).
  b2BodyDef gd;
  gd.type = b2_staticBody;
  ph.ground = ph.world.CreateBody(&gd);
  ph.obstacle_count = cfg_.obstacles.count;
  for (int i = 0; i < cfg_.obstacles.count; ++i) {
    const world::Obstacle& b = cfg_.obstacles.boxes[static_cast<std::size_t>(i)];
    const float hx = float(0.5 * (b.x_max - b.x_min)) - skin;
    const float hy = float(0.5 * (b.y_max - b.y_min)) - skin;
    const b2Vec2 c(float(0.5 * (b.x_max + b.x_min)), float(0.5 * (b.y_max + b.y_min)));
    ph.obstacle_shapes[i].SetAsBox(hx, hy, c, 0.0f);
    b2FixtureDef fd;
    fd.shape = &ph.obstacle_shapes[i];
    fd.density = 0.0f;
    fd.friction = 0.3f;
    ph.ground->CreateFixture(&fd);
  }

  // Base: dynamic (kinematic bodies do not collide with static ones, §3.1), never sleeps.
  b2BodyDef bd;
  bd.type = b2_dynamicBody;
  bd.allowSleep = false;
  bd.position.Set(float(cfg_.base_start[0]), float(cfg_.base_start[1]));
  bd.angle = float(cfg_.base_start[2]);
  ph.base = ph.world.CreateBody(&bd);
  ph.base_hx = 0.5 * cfg_.base_length;
  ph.base_hy = 0.5 * cfg_.base_width;
  ph.base_shape.SetAsBox(float(ph.base_hx) - skin, float(ph.base_hy) - skin);
  b2FixtureDef fd;
  fd.shape = &ph.base_shape;
  fd.density = float(cfg_.base_mass / (cfg_.base_length * cfg_.base_width));
  fd.friction = 0.3f;
  ph.base->CreateFixture(&fd);
  b2MassData md;
  ph.base->GetMassData(&md);
  md.mass = float(cfg_.base_mass);
  md.I = float(cfg_.base_mass * (cfg_.base_length * cfg_.base_length + cfg_.base_width * cfg_.base_width) / 12.0);
  md.center.SetZero();
  ph.base->SetMassData(&md);

  prime_contact_pool(ph);

  clock_.reset();
  base_pose_ = cfg_.base_start;
  base_rates_.setZero();
  prev_base_rates_.setZero();
  arm_cmd_ = hal::ArmCommand{};
  have_arm_cmd_ = false;
  arm_cmd_us_ = 0;
  arm_hold_ = true;
  q_ = cfg_.arm_start;
  dq_.setZero();
  if (!ok(arm_dyn_.reset(q_, dq_))) return Status::kInvalidConfig;
  ee_init_ = false;
  obj_ = ObjectState{};
  obj_.position = cfg_.object_start;
  grasp_offset_.setZero();
  gripper_closed_ = false;
  place_sequence_ = 0;
  observations_.clear();
  contacts_ = ContactStats{};
  arm_limits_ = ArmLimitStats{};
  min_ee_table_height_ = 1e9;
  update_contacts();
  contacts_.begin_contacts = 0;
  update_ee(0.0);
  // Perception sees the object from the start.
  move_object(cfg_.object_start);
  return Status::kOk;
}

void Simulator::move_object(const Vec3& p, hal::TargetIntent intent, hal::TimeUs via_time) noexcept {
  obj_.grasped = false;  // the person takes it out of the hand
  obj_.position = p;
  ++obj_.sequence;
  observations_.push(make_observation(hal::TargetRole::kObject, obj_.sequence, clock_.now_us(), p[0], p[1], p[2],
                                      intent, via_time));
}

void Simulator::request_place(const Vec3& p, hal::TimeUs via_time) noexcept {
  observations_.push(make_observation(hal::TargetRole::kPlace, ++place_sequence_, clock_.now_us(), p[0], p[1], p[2],
                                      hal::TargetIntent::kDefault, via_time));
}

void Simulator::step() noexcept {
  if (!configured_) return;
  Physics& ph = *phys_;
  const double dt = double(cfg_.step_us) * 1e-6;

  // 1) Base: command shaping, then a deadbeat velocity law with the impulse clamped to the actuator force limit
  //    (measured in this simulator: unbounded impulses would push a table with 143 kN).
  const BaseTwist& sp = shaper_.update(clock_.now_us(), dt);
  // Body twist -> world velocity at the END-of-step heading, so the odometry (read after the step, in B) equals the
  // set-point while turning (with the start heading the body-frame velocity lags by wz*dt rad).
  const double yaw = double(ph.base->GetAngle()) + sp.wz * dt;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double vx_w = c * sp.vx - s * sp.vy;
  const double vy_w = s * sp.vx + c * sp.vy;
  const b2Vec2 v = ph.base->GetLinearVelocity();
  const double m = ph.base->GetMass();
  double jx = m * (vx_w - v.x), jy = m * (vy_w - v.y);
  const double jn = std::sqrt(jx * jx + jy * jy), jmax = cfg_.base_max_force * dt;
  if (jn > jmax) {
    jx *= jmax / jn;
    jy *= jmax / jn;
  }
  ph.base->ApplyLinearImpulseToCenter(b2Vec2(float(jx), float(jy)), true);
  double ja = ph.base->GetInertia() * (sp.wz - ph.base->GetAngularVelocity());
  ja = std::clamp(ja, -cfg_.base_max_torque * dt, cfg_.base_max_torque * dt);
  ph.base->ApplyAngularImpulse(float(ja), true);

  ph.listener.step_max_impulse = 0.0;
  prev_base_rates_ = base_rates_;
  ph.world.Step(float(dt), cfg_.velocity_iterations, cfg_.position_iterations);

  const b2Vec2 p = ph.base->GetPosition();
  const b2Vec2 vn = ph.base->GetLinearVelocity();
  base_pose_ = BaseVec(p.x, p.y, ph.base->GetAngle());
  base_rates_ = BaseVec(vn.x, vn.y, ph.base->GetAngularVelocity());

  update_contacts();

  // 3) Arm, EE, object.
  if (cfg_.arm_model == ArmModel::kDynamic) {
    step_arm_dynamic(dt);
  } else {
    step_arm(dt);
    count_torque(Eigen::Map<const ArmVec>(arm_cmd_.tau.data()));
  }
  update_ee(dt);
  update_object();
  clock_.advance(cfg_.step_us);
}

void Simulator::update_contacts() noexcept {
  Physics& ph = *phys_;
  // Contacts: listener counts, b2Distance clearance minus the skins; SAT depth on the true geometry if the
  //    cores overlap (penetration deeper than the two skins).
  contacts_.begin_contacts = ph.listener.begin;
  contacts_.max_normal_impulse = std::max(contacts_.max_normal_impulse, ph.listener.step_max_impulse);
  bool touching = false;
  for (b2ContactEdge* ce = ph.base->GetContactList(); ce != nullptr; ce = ce->next) {
    if (ce->contact->IsTouching()) touching = true;
  }
  if (touching) ++contacts_.touching_ticks;
  const b2Transform& xf_base = ph.base->GetTransform();
  const b2Transform xf_ground = ph.ground->GetTransform();
  double clearance = 1e9;
  const double radius = std::hypot(ph.base_hx, ph.base_hy);  // bounding circle of the footprint
  for (int i = 0; i < ph.obstacle_count; ++i) {
    // Far obstacles: the box-to-circle gap is a tight enough lower bound and costs a few instructions; the exact
    // b2Distance only runs within 0.5 m (where clearance matters).
    const world::Obstacle& ob = cfg_.obstacles.boxes[static_cast<std::size_t>(i)];
    const double gx = std::max({ob.x_min - base_pose_[0], 0.0, base_pose_[0] - ob.x_max});
    const double gy = std::max({ob.y_min - base_pose_[1], 0.0, base_pose_[1] - ob.y_max});
    const double coarse = std::sqrt(gx * gx + gy * gy) - radius;
    if (coarse > 0.5) {
      clearance = std::min(clearance, coarse);
      continue;
    }
    b2DistanceInput in;
    in.proxyA.Set(&ph.base_shape, 0);
    in.proxyB.Set(&ph.obstacle_shapes[i], 0);
    in.transformA = xf_base;
    in.transformB = xf_ground;
    in.useRadii = false;
    b2SimplexCache cache;
    cache.count = 0;
    b2DistanceOutput out;
    b2Distance(&out, &cache, &in);
    double d = double(out.distance) - 2.0 * double(b2_polygonRadius);
    if (out.distance <= 0.0f) {
      // True rectangles in W (double precision, from the configured sizes).
      b2Vec2 a[4], b[4];
      const double hx = ph.base_hx, hy = ph.base_hy;
      const double cb = std::cos(base_pose_[2]), sb = std::sin(base_pose_[2]);
      const double sx[4] = {hx, -hx, -hx, hx}, sy[4] = {hy, hy, -hy, -hy};
      for (int k = 0; k < 4; ++k) {
        a[k].Set(float(base_pose_[0] + cb * sx[k] - sb * sy[k]), float(base_pose_[1] + sb * sx[k] + cb * sy[k]));
      }
      const world::Obstacle& bx = cfg_.obstacles.boxes[static_cast<std::size_t>(i)];
      b[0].Set(float(bx.x_max), float(bx.y_max));
      b[1].Set(float(bx.x_min), float(bx.y_max));
      b[2].Set(float(bx.x_min), float(bx.y_min));
      b[3].Set(float(bx.x_max), float(bx.y_min));
      d = -std::max(0.0, sat_penetration(a, 4, b, 4));
    }
    clearance = std::min(clearance, d);
  }
  contacts_.clearance = clearance;
  contacts_.min_clearance = std::min(contacts_.min_clearance, clearance);
  contacts_.max_penetration = std::max(contacts_.max_penetration, -clearance);

}

void Simulator::step_arm(double dt) noexcept {
  const hal::TimeUs now = clock_.now_us();
  arm_hold_ = !have_arm_cmd_ || arm_cmd_.hold != 0 || (now - arm_cmd_us_) > cfg_.arm_watchdog_us;
  bool pos_clamp = false, vel_clamp = false, acc_clamp = false;
  for (int j = 0; j < kArmDof; ++j) {
    // Position servo of the impedance-controlled arm: reach q* (the controller's end-of-tick integrated position)
    // within this step, inside the Panda's acceleration and velocity limits (optional first-order lag).
    double target = arm_hold_ ? 0.0 : (arm_cmd_.q[j] - q_[j]) / dt;
    if (cfg_.arm_lag_s > 0.0) target = dq_[j] + (target - dq_[j]) * std::min(1.0, dt / cfg_.arm_lag_s);
    const double dv_max = panda::kDdqMax[j] * dt;
    // Counted as a clamp only beyond round-off (a controller running exactly at a limit is not a violation).
    if (std::abs(target - dq_[j]) > dv_max) {
      acc_clamp = acc_clamp || std::abs(target - dq_[j]) > dv_max * (1.0 + 1e-6) + 1e-12;
      target = dq_[j] + std::copysign(dv_max, target - dq_[j]);
    }
    if (std::abs(target) > panda::kDqMax[j]) {
      vel_clamp = vel_clamp || std::abs(target) > panda::kDqMax[j] * (1.0 + 1e-6);
      target = std::copysign(panda::kDqMax[j], target);
    }
    double qn = q_[j] + target * dt;
    if (qn > panda::kQMax[j] || qn < panda::kQMin[j]) {
      qn = std::clamp(qn, panda::kQMin[j], panda::kQMax[j]);
      target = (qn - q_[j]) / dt;
      pos_clamp = true;
    }
    q_[j] = qn;
    dq_[j] = target;
    const double mid = 0.5 * (panda::kQMax[j] + panda::kQMin[j]);
    const double half = 0.5 * (panda::kQMax[j] - panda::kQMin[j]);
    arm_limits_.max_position_ratio = std::max(arm_limits_.max_position_ratio, std::abs(qn - mid) / half);
    arm_limits_.max_velocity_ratio = std::max(arm_limits_.max_velocity_ratio, std::abs(target) / panda::kDqMax[j]);
  }
  arm_limits_.position_clamps += pos_clamp ? 1u : 0u;
  arm_limits_.velocity_clamps += vel_clamp ? 1u : 0u;
  arm_limits_.accel_clamps += acc_clamp ? 1u : 0u;
}

BaseMotion Simulator::arm_base_motion(double dt) const noexcept {
  // Over the physics step the base's acceleration is taken constant and its rates as the mean of both ends.
  return sim::arm_base_motion(cfg_.mount, base_pose_, 0.5 * (prev_base_rates_ + base_rates_),
                              (base_rates_ - prev_base_rates_) / dt);
}

void Simulator::count_torque(const ArmVec& tau) noexcept {
  ++arm_limits_.ticks;
  arm_limits_.max_abs_tau = arm_limits_.max_abs_tau.cwiseMax(tau.cwiseAbs());
  arm_limits_.sum_sq_tau += tau.cwiseAbs2();
}

void Simulator::step_arm_dynamic(double dt) noexcept {
  const hal::TimeUs now = clock_.now_us();
  arm_hold_ = !have_arm_cmd_ || arm_cmd_.hold != 0 || (now - arm_cmd_us_) > cfg_.arm_watchdog_us;
  arm_dyn_.set_payload_attached(obj_.grasped);
  const ArmVec dq_before = dq_;
  arm_dyn_.step(Eigen::Map<const ArmVec>(arm_cmd_.tau.data()), arm_hold_, arm_base_motion(dt), dt);
  q_ = arm_dyn_.q();
  dq_ = arm_dyn_.dq();
  const ArmDynamicsEvents& ev = arm_dyn_.events();
  count_torque(arm_dyn_.applied_tau());
  arm_limits_.torque_saturated_ticks += ev.torque_saturated ? 1u : 0u;
  arm_limits_.position_clamps += ev.position_stop ? 1u : 0u;
  bool over_velocity = false, over_accel = false;
  for (int j = 0; j < kArmDof; ++j) {
    const double mid = 0.5 * (panda::kQMax[j] + panda::kQMin[j]);
    const double half = 0.5 * (panda::kQMax[j] - panda::kQMin[j]);
    arm_limits_.max_position_ratio = std::max(arm_limits_.max_position_ratio, std::abs(q_[j] - mid) / half);
    arm_limits_.max_velocity_ratio = std::max(arm_limits_.max_velocity_ratio, std::abs(dq_[j]) / panda::kDqMax[j]);
    over_velocity = over_velocity || std::abs(dq_[j]) > panda::kDqMax[j] * (1.0 + 1e-6);
    over_accel = over_accel || std::abs(dq_[j] - dq_before[j]) > panda::kDdqMax[j] * dt * (1.0 + 1e-6);
  }
  arm_limits_.velocity_clamps += over_velocity ? 1u : 0u;
  arm_limits_.accel_clamps += over_accel ? 1u : 0u;
}

void Simulator::update_ee(double /*dt*/) noexcept {
  JointVec q;
  q.head<kBaseDof>() = base_pose_;
  q.tail<kArmDof>() = q_;
  JointVec dq;
  dq.head<kBaseDof>() = base_rates_;
  dq.tail<kArmDof>() = dq_;
  kinematics::Pose pose;
  WholeBodyJacobian jac;
  kinematics::pose_jacobian(cfg_.mount, q, kinematics::Tip::kHandTcp, pose, jac);
  ee_p_ = pose.position;
  ee_r_ = pose.rotation;
  ee_v_ = jac.topRows<3>() * dq;
  ee_init_ = true;
  for (int i = 0; i < cfg_.obstacles.count; ++i) {
    const world::Obstacle& b = cfg_.obstacles.boxes[static_cast<std::size_t>(i)];
    if (b.kind == world::ObstacleKind::kTable && ee_p_[0] >= b.x_min && ee_p_[0] <= b.x_max && ee_p_[1] >= b.y_min && ee_p_[1] <= b.y_max) {
      min_ee_table_height_ = std::min(min_ee_table_height_, ee_p_[2] - b.top_z);
    }
  }
}

void Simulator::update_object() noexcept {
  // The gripper follows the arm command's gripper bit (the Franka Hand): closing takes the object if it is between
  // the fingers, opening releases it where it is.
  const bool close = have_arm_cmd_ && arm_cmd_.gripper != 0;
  if (close && !gripper_closed_ && !obj_.grasped && (ee_p_ - obj_.position).norm() <= cfg_.capture_tolerance) {
    obj_.grasped = true;
    obj_.grasp_time = time_s();
    obj_.grasp_ee_velocity = ee_v_;
    grasp_offset_ = obj_.position - ee_p_;
  } else if (!close && gripper_closed_ && obj_.grasped) {
    obj_.grasped = false;
    obj_.placed = true;
    obj_.release_time = time_s();
    obj_.release_position = obj_.position;
  }
  gripper_closed_ = close;
  if (obj_.grasped) obj_.position = ee_p_ + grasp_offset_;
}

// ---- HAL adapters ------------------------------------------------------------------------------------------------

Status SimBaseIo::read(hal::BaseState& out) noexcept {
  if (!sim_.configured_) return Status::kNotInitialized;
  const double yaw = sim_.base_pose_[2];
  const double c = std::cos(yaw), s = std::sin(yaw);
  out.timestamp = sim_.clock_.now_us();
  out.x = sim_.base_pose_[0];
  out.y = sim_.base_pose_[1];
  out.yaw = yaw;
  out.vx = c * sim_.base_rates_[0] + s * sim_.base_rates_[1];
  out.vy = -s * sim_.base_rates_[0] + c * sim_.base_rates_[1];
  out.wz = sim_.base_rates_[2];
  out.valid = 1;
  return Status::kOk;
}

Status SimBaseIo::write(const hal::BaseCommand& cmd) noexcept {
  if (!sim_.configured_) return Status::kNotInitialized;
  if (!(std::isfinite(cmd.vx) && std::isfinite(cmd.vy) && std::isfinite(cmd.wz))) return Status::kInvalidArgument;
  sim_.shaper_.command(cmd, sim_.clock_.now_us());
  return Status::kOk;
}

Status SimArmIo::read(hal::ArmState& out) noexcept {
  if (!sim_.configured_) return Status::kNotInitialized;
  out.timestamp = sim_.clock_.now_us();
  for (int j = 0; j < kArmDof; ++j) {
    out.q[j] = sim_.q_[j];
    out.dq[j] = sim_.dq_[j];
    if (sim_.cfg_.arm_model == ArmModel::kDynamic) {
      out.tau[j] = sim_.arm_dyn_.applied_tau()[j];  // the joint torque sensors: the applied (clamped) torque
    } else {
      out.tau[j] = sim_.have_arm_cmd_ ? sim_.arm_cmd_.tau[j] : 0.0;  // kinematic arm: the commanded torque is "measured"
    }
  }
  out.valid = 1;
  return Status::kOk;
}

Status SimArmIo::write(const hal::ArmCommand& cmd) noexcept {
  if (!sim_.configured_) return Status::kNotInitialized;
  for (int j = 0; j < kArmDof; ++j) {
    if (!(std::isfinite(cmd.q[j]) && std::isfinite(cmd.dq[j]) && std::isfinite(cmd.tau[j]))) {
      return Status::kInvalidArgument;
    }
  }
  sim_.arm_cmd_ = cmd;
  sim_.have_arm_cmd_ = true;
  sim_.arm_cmd_us_ = sim_.clock_.now_us();
  return Status::kOk;
}

Status SimTargetInput::read(hal::TargetObservation& out) noexcept {
  if (!sim_.configured_) return Status::kNotInitialized;
  return sim_.observations_.pop(out) ? Status::kOk : Status::kNotFound;
}

}  // namespace wbl::sim
