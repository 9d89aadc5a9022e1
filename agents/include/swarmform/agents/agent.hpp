// What every role of a distributed run is: a message-driven state machine with no DDS in it.
// The executables in coordinator/, group_agent/ and robot_agent/ feed one from the DDS bus
// (node/loop.hpp), the tests from a MemoryHub. Each role calls the same step functions as the
// reference simulator (core/step.hpp), so a lock-step run reproduces `swarmform sim` exactly.
#pragma once

#include <chrono>
#include <climits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "swarmform/agents/data_age.hpp"
#include "swarmform/agents/messages.hpp"

namespace swarmform::agents {

class Agent {
 public:
  virtual ~Agent() = default;
  // Hand it what arrived; it returns what it says.
  virtual std::vector<Message> handle(const Message& m) = 0;
  // After each batch of handled messages: work that several messages complete together, done
  // at once (a group agent assigns all its ready groups in parallel).
  virtual std::vector<Message> flush() { return {}; }
  virtual std::vector<Message> start() { return {}; }
  bool done() const { return done_; }

  // For the process loop and its messages:
  // what it waits for now ("step 4: robot agent 5"), for messages about a stuck run;
  virtual std::string waiting_for() const { return ""; }
  // the last step it finished, for its heartbeat;
  virtual int last_step() const { return 0; }
  // the process that paces the run (the coordinator): the step it waits for, 0 before the
  // run started; the loop fails a run that does not start or stops moving;
  virtual std::optional<int> pacing_step() const { return std::nullopt; }
  // a line of progress output, printed about once a second ("" for none).
  virtual std::string progress() const { return ""; }

  // The realtime clock: tick() is due every tick_period() of wall time (zero: never), at
  // tick_origin() plus a whole number of periods once it has one (the run's common clock).
  virtual std::chrono::microseconds tick_period() const { return std::chrono::microseconds(0); }
  virtual std::optional<std::chrono::steady_clock::time_point> tick_origin() const {
    return std::nullopt;
  }
  virtual std::vector<Message> tick() { return {}; }
  // Realtime: the age of what it acted on (null: nothing to say).
  virtual const DataAge* data_age() const { return nullptr; }

 protected:
  bool done_ = false;
};

// Which (step, sender) samples were handled: DDS may deliver a sample twice (a reader that
// matches late gets the writer's history), and each must count once.
class SeenOnce {
 public:
  bool first(int step, int sender) { return seen_.insert({step, sender}).second; }
  bool has(int step, int sender) const { return seen_.count({step, sender}) > 0; }
  void forget_before(int step) { seen_.erase(seen_.begin(), seen_.lower_bound({step, INT_MIN})); }

 private:
  std::set<std::pair<int, int>> seen_;
};

// Robot states of each step as they come in (from States or a Verdict), kept compact until
// the step is taken out into by-id vectors.
class StepStates {
 public:
  void add(int step, const std::vector<int>& robots, const std::vector<MovingDisk>& states,
           const Points& goals);
  std::size_t count(int step) const;
  // Writes the step's states and goals into `states` and `goals` (by robot id), appends the
  // robots to `ids` if given, and forgets the step.
  void take(int step, std::vector<MovingDisk>& states, Points& goals,
            std::vector<int>* ids = nullptr);
  void forget_before(int step);

 private:
  struct Step {
    std::vector<int> robots;
    std::vector<MovingDisk> states;
    Points goals;
  };
  std::map<int, Step> steps_;
};

// A States sample from another process: sizes agree and every robot id exists; throws
// std::runtime_error otherwise.
void check_states(const States& s, std::size_t robots);

// Realtime: every dt of wall time; lock step: never.
std::chrono::microseconds realtime_period(double dt, Clock clock);

}  // namespace swarmform::agents
