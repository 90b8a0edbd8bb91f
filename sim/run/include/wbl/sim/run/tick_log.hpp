#pragma once
/// @file tick_log.hpp
/// The per-tick log of a run: one row of doubles per control tick (time, reference, commands, states, EE actual,
/// faults, HQP iterations), written as CSV and hashed (FNV-1a-style 64-bit over the raw IEEE-754 bits: two runs are
/// bit-identical iff the hashes match). Frames: W unless the column says R (arm base) or B (base body).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace wbl::sim::run {

// X(name, description-with-unit-and-frame)
#define WBL_TICK_COLUMNS(X)                                                                  \
  X(t, "[s] simulation time")                                                                \
  X(tau, "[s] T-KMP (reference) time; advances by time_rate per second of t")                  \
  X(ref_px, "[m] desired EE position x_d, W") X(ref_py, "") X(ref_pz, "")                    \
  X(ref_vx, "[m/s] desired EE velocity in run time (d p / d tau x time_rate), W")             \
  X(ref_vy, "") X(ref_vz, "")                                                                \
  X(ref_bx, "[m] desired base pose q_b,d, W") X(ref_by, "") X(ref_byaw, "[rad]")             \
  X(ee_px, "[m] actual EE (hand TCP) position, W") X(ee_py, "") X(ee_pz, "")                 \
  X(ee_vx, "[m/s] actual EE velocity, W") X(ee_vy, "") X(ee_vz, "")                          \
  X(ee_rx, "[m] actual EE position in the arm frame R") X(ee_ry, "") X(ee_rz, "")            \
  X(refr_x, "[m] desired EE in R of the desired base pose") X(refr_y, "") X(refr_z, "")      \
  X(base_x, "[m] actual base pose, W") X(base_y, "") X(base_yaw, "[rad]")                    \
  X(base_dx, "[m/s] actual base rates, W") X(base_dy, "") X(base_dyaw, "[rad/s]")            \
  X(cmd_vx, "[m/s] base command twist, B") X(cmd_vy, "") X(cmd_wz, "[rad/s]")                \
  X(shaped_vx, "[m/s] base twist after command shaping, B") X(shaped_vy, "") X(shaped_wz, "") \
  X(q1, "[rad] arm joints") X(q2, "") X(q3, "") X(q4, "") X(q5, "") X(q6, "") X(q7, "")        \
  X(dq1, "[rad/s] arm joint rates") X(dq2, "") X(dq3, "") X(dq4, "") X(dq5, "") X(dq6, "")     \
  X(dq7, "")                                                                                 \
  X(qc1, "[rad] commanded q_a*") X(qc2, "") X(qc3, "") X(qc4, "") X(qc5, "") X(qc6, "")        \
  X(qc7, "")                                                                                 \
  X(dqc1, "[rad/s] commanded dq_a*") X(dqc2, "") X(dqc3, "") X(dqc4, "") X(dqc5, "")           \
  X(dqc6, "") X(dqc7, "")                                                                    \
  X(tau1, "[Nm] commanded torque (eq. 8)") X(tau2, "") X(tau3, "") X(tau4, "") X(tau5, "")     \
  X(tau6, "") X(tau7, "")                                                                    \
  X(obj_x, "[m] object position, W") X(obj_y, "") X(obj_z, "")                               \
  X(obj_grasped, "1 = in the gripper")                                                       \
  X(obj_seq, "target sequence number (human moves)")                                        \
  X(goal_update, "1 = Algorithm 1 updated the T-KMP this tick")                              \
  X(goal_status, "wbl::Status of this tick's goal decision (0 = ok or none)")                \
  X(ctrl_mode, "0 = tracking, 1 = safe stop")                                                \
  X(ctrl_faults, "ControllerFaults bits (see summary)")                                      \
  X(hqp_iters, "HQP iterations this tick")                                                   \
  X(hqp_outcome, "hqp::Outcome")                                                             \
  X(shaper_faults, "bit0 watchdog, bit1 speed limited, bit2 accel limited")                  \
  X(clearance, "[m] base-obstacle clearance (true geometry; < 0 = penetration)")             \
  X(touching, "1 = base touches an obstacle (a Box2D contact this tick)")                     \
  X(gripper, "1 = the skill commands the gripper closed")                                    \
  X(time_rate, "[-] d tau / d t this tick")

enum Column : int {
#define WBL_X(n, d) k_##n,
  WBL_TICK_COLUMNS(WBL_X)
#undef WBL_X
  kColumnCount
};

using TickRow = std::array<double, kColumnCount>;

[[nodiscard]] const char* column_name(int c) noexcept;
[[nodiscard]] const char* column_description(int c) noexcept;

class TickLog {
 public:
  void reserve(std::size_t rows) { rows_.reserve(rows); }
  void clear() { rows_.clear(); }
  void push(const TickRow& r) { rows_.push_back(r); }
  [[nodiscard]] std::size_t size() const noexcept { return rows_.size(); }
  [[nodiscard]] const TickRow& operator[](std::size_t i) const noexcept { return rows_[i]; }
  [[nodiscard]] const std::vector<TickRow>& rows() const noexcept { return rows_; }
  /// One column as a vector (plots).
  [[nodiscard]] std::vector<double> column(int c) const;
  /// Writes the CSV (header line with column names, %.9g values). false + *error on I/O failure.
  [[nodiscard]] bool write_csv(const std::string& path, std::string* error) const;

 private:
  std::vector<TickRow> rows_;
};

/// Incremental FNV-1a-style 64-bit hash over the IEEE-754 bits of every double of every row (one xor-multiply per
/// 64-bit word).
class LogHash {
 public:
  void add(const TickRow& r) noexcept;
  [[nodiscard]] std::uint64_t value() const noexcept { return h_; }
  [[nodiscard]] std::string hex() const;

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

}  // namespace wbl::sim::run
