#pragma once
/// @file synthetic_task.hpp
/// A synthetic loco-manipulation task for runner tests and the instruction-budget driver when no learned model is
/// at hand: smooth T-KMP and M-KMP reference sets (min-jerk base drive with a turn, EE carried by the base at the
/// ready pose's offset plus a small vertical wave), a trivial kinematic plant behind the HAL interfaces, and a
/// scripted target. Host/test code (not the real task; the shipped model lives in host/data/model/).
#include <cstdint>

#include "wbl/hal/interfaces.hpp"
#include "wbl/kinematics/whole_body.hpp"
#include "wbl/kmp/kmp.hpp"
#include "wbl/kmp/reactive_reference.hpp"
#include "wbl/model/model.hpp"
#include "wbl/skill/skill_config.hpp"

namespace wbl::rt::synthetic {

inline constexpr double kDuration = 26.0;   ///< [s] T-KMP span [0, kDuration]
inline constexpr int kPoints = 100;         ///< reference points per KMP (the kmp budget's N = 100)

/// Desired whole-body state of the synthetic task at time t [s] (clamped to the span).
[[nodiscard]] TkmpOutput task_state(double t) noexcept;
/// EE position of the initial configuration (base at 0, arm at the ready pose), frame W.
[[nodiscard]] Vec3 initial_ee() noexcept;

void make_tkmp_reference(kmp::TkmpReference& out) noexcept;
void make_mkmp_reference(kmp::MkmpReference& out) noexcept;
[[nodiscard]] kmp::KmpConfig tkmp_config() noexcept;
[[nodiscard]] kmp::KmpConfig mkmp_config() noexcept;
/// The synthetic task as a model (both references, hyper-parameters, task metadata: pick point on the path at
/// t = 18 s) for the skill. ModelImage is ~110 KB: pass static or heap storage.
void make_model_image(model::ModelImage& out) noexcept;
/// The skill configuration of the synthetic task: a reaching skill (no grasp), no obstacles (the task drives
/// through the paper's lab table).
[[nodiscard]] skill::SkillConfig skill_config() noexcept;

/// Kinematic plant: the base integrates the commanded body twist, the arm follows q* exactly. Valid states.
class Plant final {
 public:
  Plant() noexcept;
  void step(double dt) noexcept;  ///< applies the last commands over dt [s]
  [[nodiscard]] hal::BaseIo& base() noexcept { return base_io_; }
  [[nodiscard]] hal::ArmIo& arm() noexcept { return arm_io_; }
  hal::TimeUs now_us = 0;
  hal::BaseState base_state{};
  hal::ArmState arm_state{};
  hal::BaseCommand base_cmd{};
  hal::ArmCommand arm_cmd{};
  std::int64_t base_writes = 0, arm_writes = 0;

 private:
  struct BaseIo final : hal::BaseIo {
    Plant* p = nullptr;
    Status read(hal::BaseState& out) noexcept override { out = p->base_state; return Status::kOk; }
    Status write(const hal::BaseCommand& c) noexcept override { p->base_cmd = c; ++p->base_writes; return Status::kOk; }
  };
  struct ArmIo final : hal::ArmIo {
    Plant* p = nullptr;
    Status read(hal::ArmState& out) noexcept override { out = p->arm_state; return Status::kOk; }
    Status write(const hal::ArmCommand& c) noexcept override { p->arm_cmd = c; ++p->arm_writes; return Status::kOk; }
  };
  BaseIo base_io_;
  ArmIo arm_io_;
};

/// Target input the test/driver scripts: every move() queues one object observation (sequence + 1), read once.
class ScriptedTarget final : public hal::TargetInput {
 public:
  Status read(hal::TargetObservation& out) noexcept override {
    if (!pending_) return Status::kNotFound;
    out = obs_;
    pending_ = false;
    return Status::kOk;
  }
  /// The object moves to p at time t [us]; the robot is asked to reach it by via_time [us] (0 = the skill chooses).
  void move(const Vec3& p, hal::TimeUs t, hal::TimeUs via_time = 0) noexcept {
    obs_.x = p.x(); obs_.y = p.y(); obs_.z = p.z();
    obs_.timestamp = t;
    obs_.valid = 1;
    obs_.role = static_cast<std::uint8_t>(hal::TargetRole::kObject);
    obs_.intent = static_cast<std::uint8_t>(hal::TargetIntent::kReach);
    obs_.via_time = via_time;
    ++obs_.sequence;
    pending_ = true;
  }

 private:
  hal::TargetObservation obs_{};
  bool pending_ = false;
};

}  // namespace wbl::rt::synthetic
