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

/// The rows of a run in bounded memory. The first `memory_rows()` rows stay in memory; later rows are written, a
/// block of kBlockRows at a time, to an unlinked temporary file (in $TMPDIR, else /tmp) and read back through a
/// two-block cache. So a 600 s run (600 000 rows of 86 doubles, 413 MB) holds about 55 MB, and runs up to
/// kDefaultMemoryRows ticks (65 s at 1 kHz) never touch the file. Rows are returned by value.
///
/// The robot runner keeps its log in memory only (`reserve_in_memory`): its control thread must not do file I/O,
/// and a push beyond the reserved rows is refused (`push` returns false) instead of growing.
///
/// A failed spill write (disk full) is kept in error(): the rows after it are counted in size() but lost, so the
/// run's summary fails with the message instead of checking part of the log. Not thread-safe (reading fills the
/// cache).
class TickLog {
 public:
  static constexpr std::size_t kBlockRows = 4096;             ///< rows per spill block (2.8 MB)
  static constexpr std::size_t kDefaultMemoryRows = 16 * kBlockRows;  ///< 65 536 rows (45 MB) before spilling

  TickLog();
  ~TickLog();
  TickLog(const TickLog&) = delete;
  TickLog& operator=(const TickLog&) = delete;

  /// Empties the log (closes the spill file) and allocates what pushing `expected_rows` will need: the in-memory
  /// rows (at most `memory_rows`; the tests give a small number) and, when the run is longer, the block buffer.
  /// After this, push() allocates nothing.
  void reserve(std::size_t expected_rows, std::size_t memory_rows = kDefaultMemoryRows);
  /// Memory only: room for `rows` rows, nothing spilled; push() refuses the row after them.
  void reserve_in_memory(std::size_t rows);
  void clear();
  /// Appends a row. false: refused (memory-only log full) or lost (spill failure, see error()).
  bool push(const TickRow& r) noexcept;
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  /// Row i < size() (by value; sequential reads cost one file read per kBlockRows rows).
  [[nodiscard]] TickRow operator[](std::size_t i) const noexcept;
  [[nodiscard]] std::size_t memory_rows() const noexcept { return memory_rows_; }
  /// Rows held in memory now (for the memory tests): in-memory rows plus the block buffer and the read cache.
  [[nodiscard]] std::size_t resident_rows() const noexcept;
  /// Empty, or what went wrong with the spill file ("tick log spill file: <reason>").
  [[nodiscard]] const std::string& error() const noexcept { return error_; }
  /// One column as a vector (plots).
  [[nodiscard]] std::vector<double> column(int c) const;
  /// Writes the CSV (header line with column names, %.9g values). false + *error on I/O failure.
  [[nodiscard]] bool write_csv(const std::string& path, std::string* error) const;

 private:
  struct CachedBlock {
    std::size_t block = static_cast<std::size_t>(-1);  ///< spilled block index held, or none
    std::uint64_t used = 0;                            ///< last use (LRU)
    std::vector<TickRow> rows;
  };
  bool flush_block() noexcept;
  [[nodiscard]] const CachedBlock& cached(std::size_t block) const noexcept;
  void fail(const char* what, int err) noexcept;

  std::size_t memory_rows_ = kDefaultMemoryRows;
  bool spill_allowed_ = true;
  std::size_t size_ = 0;
  std::vector<TickRow> head_;     ///< rows [0, memory_rows_)
  std::vector<TickRow> pending_;  ///< spilled rows not yet written (< kBlockRows)
  std::size_t spilled_blocks_ = 0;
  int fd_ = -1;                   ///< the unlinked spill file
  std::string error_;
  mutable CachedBlock cache_[2];
  mutable std::uint64_t clock_ = 0;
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
