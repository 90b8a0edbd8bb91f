#pragma once
/// @file async_reference.hpp
/// The reactive update (ReactiveReference::set_goal: M-KMP, via-point + continuity anchor, Schur re-solve) on a
/// non-real-time worker thread, handed to the 1 kHz tick without a lock.
///
/// Why a thread: on a machine where set_goal does not fit the tick budget, the robot can compute it off the tick
/// (the skill's inline port is the default; `wbl run --hal socketcan --async-update` selects this one). The tick itself stays at the normal-tick cost: it only samples the reference in force and, when an
/// update is finished, switches to it (two atomic operations).
///
/// Structure: two complete references (each its own T-KMP; the M-KMP is read-only and shared). The tick reads the
/// ACTIVE one; the worker writes only the STANDBY one, and only after the tick has acknowledged the last switch, so
/// the two threads never touch the same T-KMP. Both references receive the same sequence of set_goal() calls (the
/// standby replays the update it missed right after each switch), so they stay bit-identical: set_goal() evaluates
/// its continuity anchor on the instance's own reference, which is the same on both.
///   tick  --request (TripleBuffer, latest wins; atomic notify)--> worker
///   worker --published_ index (release) + anchor time--> tick: switches at the first tick with t_ref >= anchor
///   tick  --reading_ index (release)--> worker: may now modify the other instance
/// Continuity: the tick requests the update anchored at t_ref + lead (lead = one period by default); the switch
/// happens exactly at that tick if the worker is done by then (no jump: the new reference passes the old one in
/// position, velocity and base there), otherwise at the first tick after it is done (a "late" switch, counted;
/// the jump is second order in the delay). With lead = T the new reference is in force T after the request, i.e.
/// within 2 T of the target change, provided the worker's set_goal takes < T minus the tick's own time.
#include <array>
#include <atomic>
#include <cstdint>

#include "wbl/kmp/kmp.hpp"
#include "wbl/kmp/reactive_reference.hpp"
#include "wbl/skill/reference_port.hpp"
#include "wbl/rt/triple_buffer.hpp"

namespace wbl::rt {

class AsyncReactiveReference final : public skill::ReferencePort {
 public:
  /// Worker-side counters (read them from the worker thread, or after it stopped).
  struct WorkerStats {
    std::int64_t applied = 0;       ///< set_goal() calls that returned kOk and were published
    std::int64_t rejected = 0;      ///< set_goal() errors (nothing published; the old reference stays)
    std::int64_t replays = 0;       ///< catch-up set_goal() calls on the standby after a switch
    std::int64_t superseded = 0;    ///< requests overwritten by a newer one before the worker took them
    Status last_status = Status::kOk;
  };
  /// Tick-side counters.
  struct TickStats {
    std::int64_t requests = 0;
    std::int64_t switches = 0;
    std::int64_t late_switches = 0;  ///< switched after the anchor time (the worker was slower than the lead)
  };

  /// Binds two T-KMPs initialised with the same model and the shared M-KMP. kNotInitialized / kInvalidConfig as
  /// ReactiveReference::init. Not thread-safe: call before the worker starts.
  [[nodiscard]] Status init(const kmp::ReactiveReference::Config& config, kmp::Tkmp& a, kmp::Tkmp& b,
                            const kmp::Mkmp& mkmp) noexcept;
  /// ReactiveReference::start on both instances. Before the worker starts.
  [[nodiscard]] Status start(double t0, const Vec3& ee0, const BaseVec& base0) noexcept override;

  // ---- tick side (the real-time thread) ----
  bool begin_tick(double t_ref) noexcept override;
  [[nodiscard]] Status sample(double t, ReferenceSample& out) const noexcept override;
  /// Queues the update (latest wins) and wakes the worker. Wait-free except for the futex wake. kOk = queued;
  /// *result is not filled (the worker reports the outcome in worker_stats()).
  [[nodiscard]] Status update(double t_anchor, const kmp::Goal& goal, kmp::GoalResult* result) noexcept override;
  [[nodiscard]] bool synchronous() const noexcept override { return false; }
  /// Every request so far was applied or rejected by the worker, and the tick reads the newest published instance.
  [[nodiscard]] bool idle() const noexcept override;
  [[nodiscard]] const TickStats& tick_stats() const noexcept { return tick_stats_; }

  // ---- worker side (one non-real-time thread) ----
  /// Does one unit of work (a catch-up replay, or a queued update) and returns true, or returns false if there is
  /// nothing to do right now. Deterministic tests call it at chosen simulated instants; run_worker() loops on it.
  bool worker_poll() noexcept;
  /// Worker thread body: polls until stop is requested, sleeping on an atomic wait between requests.
  void run_worker(const std::atomic<bool>& stop) noexcept;
  /// Wakes run_worker() (after setting its stop flag, for example).
  void wake_worker() noexcept;
  [[nodiscard]] const WorkerStats& worker_stats() const noexcept { return worker_stats_; }

  /// Test access: the two instances (do not use while the worker runs).
  [[nodiscard]] const kmp::ReactiveReference& instance(int i) const noexcept { return refs_[static_cast<std::size_t>(i & 1)]; }
  [[nodiscard]] int active_index() const noexcept { return reading_local_; }

 private:
  struct Request {
    std::uint64_t seq = 0;
    double t_anchor = 0.0;
    kmp::Goal goal{};
  };
  static constexpr int kHistory = 4;

  std::array<kmp::ReactiveReference, 2> refs_{};
  TripleBuffer<Request> requests_;
  std::atomic<std::uint8_t> published_{0};  // worker -> tick: newest complete instance
  std::atomic<std::uint8_t> reading_{0};    // tick -> worker: instance the tick reads
  std::atomic<std::uint32_t> wake_{0};
  std::atomic<std::uint64_t> done_seq_{0};  // worker -> tick: newest request applied or rejected
  std::array<double, 2> anchor_{0.0, 0.0};  // written by the worker before publishing that instance
  // tick-owned
  int reading_local_ = 0;
  std::uint64_t next_seq_ = 1;
  TickStats tick_stats_{};
  // worker-owned
  std::array<Request, kHistory> history_{};
  std::int64_t history_count_ = 0;
  std::array<std::int64_t, 2> applied_{0, 0};  // history entries applied to each instance
  Request pending_{};
  bool have_pending_ = false;
  std::uint64_t last_taken_seq_ = 0;
  WorkerStats worker_stats_{};
};

}  // namespace wbl::rt
