// How old the data was that a process of a realtime run acted on, and how far it fell behind
// the wall clock: counts by whole steps and by milliseconds, which a process writes to its
// stats file and `swarmform run` adds up per role (report.json "data_age", "behind").
#pragma once

#include <chrono>
#include <cstdint>
#include <map>

namespace swarmform::agents {

// The wall clock that stamps every state (States::time_ns): comparable between processes on
// one host, and between hosts as far as their clocks agree.
inline std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// A histogram of non-negative whole values (steps, or milliseconds rounded up).
class Tally {
 public:
  void add(std::int64_t value, std::uint64_t times = 1) {
    if (value < 0) value = 0;
    counts_[value] += times;
    total_ += times;
  }
  void merge(const Tally& other) {
    for (const auto& [v, c] : other.counts_) add(v, c);
  }
  std::uint64_t total() const { return total_; }
  // The smallest value with at least `fraction` of the counts at or below it (0 if empty).
  std::int64_t quantile(double fraction) const {
    std::uint64_t seen = 0;
    for (const auto& [v, c] : counts_) {
      seen += c;
      if (static_cast<double>(seen) >= fraction * static_cast<double>(total_)) return v;
    }
    return 0;
  }
  std::int64_t max() const { return counts_.empty() ? 0 : counts_.rbegin()->first; }
  const std::map<std::int64_t, std::uint64_t>& counts() const { return counts_; }

 private:
  std::map<std::int64_t, std::uint64_t> counts_;
  std::uint64_t total_ = 0;
};

// A realtime process that is more steps than this behind its wall clock is reported: the
// emulation then runs slower than real time (docs/distributed.md, "Realtime").
inline constexpr int kBehindBudgetSteps = 3;

// Milliseconds from `taken_ns` to `now_ns` (wall_ns()), rounded up.
inline std::int64_t ms_between(std::int64_t taken_ns, std::int64_t now_ns) {
  return (now_ns - taken_ns + 999'999) / 1'000'000;
}

struct DataAge {
  Tally steps;   // how many steps old each state acted on was
  Tally ms;      // and in wall time
  Tally behind;  // per step taken: how many steps it was behind the wall clock
  // A state taken at `taken_ns`, acted on at `now_ns`, its age in steps of `dt` s from that.
  void add_wall(std::int64_t taken_ns, std::int64_t now_ns, double dt) {
    ms.add(ms_between(taken_ns, now_ns));
    steps.add(static_cast<std::int64_t>(static_cast<double>(now_ns - taken_ns) / (dt * 1e9)));
  }
};

}  // namespace swarmform::agents
