#include "wbl/skill/skill_config.hpp"

#include <algorithm>
#include <cmath>

#include "wbl/index.hpp"

namespace wbl::skill {
namespace {

/// Checks each field of the table; stops at the first failure.
struct Validator {
  SkillError* err;
  Status status = Status::kOk;

  void fail(Status s, SkillProblem p, const FieldSpec& f, double found) noexcept {
    status = s;
    if (err != nullptr) {
      *err = SkillError{};
      err->problem = p;
      err->field = f.key;
      err->min = f.min;
      err->max = f.max;
      err->found = found;
    }
  }
  void operator()(const FieldSpec&, const bool&) noexcept {}  // a bool is always 0 or 1
  void operator()(const FieldSpec& f, const double& v) noexcept {
    if (status != Status::kOk) return;
    if (!std::isfinite(v)) {
      fail(Status::kInvalidArgument, SkillProblem::kNonFinite, f, v);
    } else if (v < f.min || v > f.max) {
      fail(Status::kInvalidConfig, SkillProblem::kOutOfRange, f, v);
    }
  }
  void operator()(const FieldSpec& f, const ArmVec& v) noexcept {
    for (int j = 0; j < kArmDof; ++j) (*this)(f, v.coeff(j));
  }
  void obstacles(const world::ObstacleMap& m) noexcept {
    if (status != Status::kOk || world::validate(m) == Status::kOk) return;
    status = Status::kInvalidConfig;
    if (err == nullptr) return;
    *err = SkillError{};
    err->problem = SkillProblem::kBadObstacle;
    err->field = "obstacle";
    err->found = m.count;
    // The first box that fails on its own names the index (else the count is at fault).
    for (int i = 0; i < m.count && i < kObstacleCapacity; ++i) {
      world::ObstacleMap one{};
      one.count = 1;
      one.boxes[0] = m.boxes[to_index(i)];
      if (world::validate(one) != Status::kOk) {
        err->index = i;
        break;
      }
    }
  }
};

}  // namespace

Status validate(const SkillConfig& config, SkillError* err) noexcept {
  Validator v{err};
  visit_skill_fields(config, v);
  if (v.status == Status::kOk && err != nullptr) *err = SkillError{};
  return v.status;
}

control::Workspace skill_workspace(const world::ObstacleMap& obstacles) noexcept {
  const control::Workspace plausible{};
  control::Workspace room{};
  bool walls = false;
  const int n = obstacles.count < kObstacleCapacity ? obstacles.count : kObstacleCapacity;
  for (int i = 0; i < n; ++i) {
    const world::Obstacle& b = obstacles.boxes[to_index(i)];
    if (b.kind != world::ObstacleKind::kWall) continue;
    if (!walls) {
      room.x_min = b.x_min;
      room.x_max = b.x_max;
      room.y_min = b.y_min;
      room.y_max = b.y_max;
      room.ee_z_min = 0.0;  // [m] the floor: every obstacle box stands on it (obstacle_map.hpp)
      room.ee_z_max = b.top_z;
      walls = true;
      continue;
    }
    room.x_min = std::min(room.x_min, b.x_min);
    room.x_max = std::max(room.x_max, b.x_max);
    room.y_min = std::min(room.y_min, b.y_min);
    room.y_max = std::max(room.y_max, b.y_max);
    room.ee_z_max = std::max(room.ee_z_max, b.top_z);
  }
  return walls ? control::intersect(room, plausible) : plausible;
}

}  // namespace wbl::skill
