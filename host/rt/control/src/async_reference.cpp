#include "wbl/rt/async_reference.hpp"

namespace wbl::rt {

Status AsyncReactiveReference::init(const kmp::ReactiveReference::Config& config, kmp::Tkmp& a, kmp::Tkmp& b,
                                    const kmp::Mkmp& mkmp) noexcept {
  if (&a == &b) return Status::kInvalidArgument;
  if (const Status s = refs_[0].init(config, a, mkmp); !ok(s)) return s;
  if (const Status s = refs_[1].init(config, b, mkmp); !ok(s)) return s;
  published_.store(0);
  reading_.store(0);
  reading_local_ = 0;
  history_count_ = 0;
  applied_ = {0, 0};
  have_pending_ = false;
  last_taken_seq_ = 0;
  next_seq_ = 1;
  tick_stats_ = TickStats{};
  worker_stats_ = WorkerStats{};
  requests_.fetch();  // drop a request left from a previous use
  return Status::kOk;
}

Status AsyncReactiveReference::start(double t0, const Vec3& ee0, const BaseVec& base0) noexcept {
  if (const Status s = refs_[0].start(t0, ee0, base0); !ok(s)) return s;
  return refs_[1].start(t0, ee0, base0);
}

bool AsyncReactiveReference::begin_tick(double t_ref) noexcept {
  const std::uint8_t p = published_.load(std::memory_order_acquire);
  if (p == reading_local_) return false;
  // Switch exactly at the anchor tick; a little tolerance for the floating-point reference time.
  const double anchor = anchor_[p];
  if (t_ref + 1e-9 < anchor) return false;
  if (t_ref > anchor + 1e-9) ++tick_stats_.late_switches;
  reading_local_ = p;
  reading_.store(p, std::memory_order_release);  // the worker may now write the other instance
  ++tick_stats_.switches;
  wake_worker();  // so it replays the update on the instance just released
  return true;
}

Status AsyncReactiveReference::sample(double t, ReferenceSample& out) const noexcept {
  return refs_[static_cast<std::size_t>(reading_local_)].sample(t, out);
}

Status AsyncReactiveReference::update(double t_anchor, const kmp::Goal& goal, kmp::GoalResult*) noexcept {
  Request& r = requests_.write_slot();
  r.seq = next_seq_++;
  r.t_anchor = t_anchor;
  r.goal = goal;
  requests_.publish();
  ++tick_stats_.requests;
  wake_worker();
  return Status::kOk;
}

bool AsyncReactiveReference::idle() const noexcept {
  return done_seq_.load(std::memory_order_acquire) + 1 == next_seq_ &&
         published_.load(std::memory_order_acquire) == reading_local_;
}

void AsyncReactiveReference::wake_worker() noexcept {
  wake_.fetch_add(1, std::memory_order_release);
  wake_.notify_one();
}

bool AsyncReactiveReference::worker_poll() noexcept {
  const std::uint8_t pub = published_.load(std::memory_order_acquire);
  const std::uint8_t rd = reading_.load(std::memory_order_acquire);
  const int standby = 1 - pub;
  // The standby may be written only once the tick reads the published instance (it acknowledged the switch).
  const bool standby_free = (rd == pub);

  // 1. Catch-up: replay what the standby missed (the update that was published on the other instance).
  if (standby_free && applied_[static_cast<std::size_t>(standby)] < history_count_) {
    const Request& h = history_[static_cast<std::size_t>(applied_[static_cast<std::size_t>(standby)] % kHistory)];
    (void)refs_[static_cast<std::size_t>(standby)].set_goal(h.t_anchor, h.goal);  // succeeded once: same state
    ++applied_[static_cast<std::size_t>(standby)];
    ++worker_stats_.replays;
    return true;
  }
  // 2. Take the newest request.
  if (requests_.fetch()) {
    const Request& r = requests_.read_slot();
    if (r.seq != last_taken_seq_) {
      worker_stats_.superseded += static_cast<std::int64_t>(r.seq - last_taken_seq_ - 1) + (have_pending_ ? 1 : 0);
      pending_ = r;
      have_pending_ = true;
      last_taken_seq_ = r.seq;
    }
  }
  if (!have_pending_ || !standby_free) return false;
  if (applied_[static_cast<std::size_t>(standby)] < history_count_) return true;  // catch up first (next poll)

  // 3. Apply it to the standby and publish.
  kmp::ReactiveReference& s = refs_[static_cast<std::size_t>(standby)];
  const Status st = s.set_goal(pending_.t_anchor, pending_.goal);
  have_pending_ = false;
  worker_stats_.last_status = st;
  if (!ok(st)) {
    ++worker_stats_.rejected;  // model unchanged (set_goal's guarantee): both instances still equal
    done_seq_.store(pending_.seq, std::memory_order_release);
    return true;
  }
  history_[static_cast<std::size_t>(history_count_ % kHistory)] = pending_;
  ++history_count_;
  ++applied_[static_cast<std::size_t>(standby)];
  anchor_[static_cast<std::size_t>(standby)] = pending_.t_anchor;
  done_seq_.store(pending_.seq, std::memory_order_release);  // before the publish: idle() reads them in order
  published_.store(static_cast<std::uint8_t>(standby), std::memory_order_release);
  ++worker_stats_.applied;
  return true;
}

void AsyncReactiveReference::run_worker(const std::atomic<bool>& stop) noexcept {
  while (!stop.load(std::memory_order_acquire)) {
    const std::uint32_t seen = wake_.load(std::memory_order_acquire);
    bool worked = false;
    while (worker_poll()) worked = true;
    if (stop.load(std::memory_order_acquire)) break;
    if (!worked) wake_.wait(seen, std::memory_order_acquire);  // futex: until update(), a switch or a stop
  }
}

}  // namespace wbl::rt
