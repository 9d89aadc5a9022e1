// The coordinator's bookkeeping of the steps (record_step of core/sim.hpp: distances, least
// distances, speeds, the kept trajectory) on a thread of its own at the lowest CPU priority.
// The verdict goes out first and the bookkeeping never takes a core from the processes that
// step the swarm; the result is the same, every step recorded in order.
#pragma once

#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

#include "swarmform/sim.hpp"

namespace swarmform::agents {

class StepRecorder {
 public:
  // Records into `result` (begun with begin_run) from the states `start`.
  StepRecorder(SimResult& result, const Scenario& scenario, std::vector<MovingDisk> start);
  ~StepRecorder();
  StepRecorder(const StepRecorder&) = delete;
  StepRecorder& operator=(const StepRecorder&) = delete;
  void push(const std::vector<MovingDisk>& after, const Points& goals, int step);
  // Returns once every step pushed is recorded; then `result` may be read.
  void finish();

 private:
  struct Step {
    std::vector<MovingDisk> after;
    Points goals;
    int step;
  };
  void work();

  SimResult& result_;
  const Scenario& scenario_;
  std::vector<MovingDisk> before_;
  std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::deque<Step> queue_;
  bool busy_ = false, stop_ = false;
  std::thread thread_;  // last: starts after the members it uses
};

}  // namespace swarmform::agents
