// A group agent of a distributed run: takes its group's optimal pattern from the grouping,
// then, every step, assigns its robots their goals from their states (it hears its own
// robots only) and sends them the command.
#pragma once

#include <map>
#include <optional>
#include <vector>

#include "swarmform/agents/agent.hpp"
#include "swarmform/step.hpp"

namespace swarmform::agents {

class GroupAgent : public Agent {
 public:
  GroupAgent(const Scenario& scenario, int group, Clock clock);
  std::vector<Message> handle(const Message& m) override;
  std::string waiting_for() const override;
  int last_step() const override { return next_ - 1; }
  std::chrono::microseconds tick_period() const override;
  std::vector<Message> tick() override;

 private:
  std::vector<Message> on_grouping(const GroupingMsg& g);
  // Command{k} from its robots' states after step k-1 (in before_).
  Command command(int k);
  // Lock step: every step whose inputs are complete.
  std::vector<Message> try_step();

  const Scenario& scenario_;
  int group_;
  Clock clock_;
  std::size_t n_;
  std::optional<GroupController> controller_;  // once the grouping is in
  int next_ = 1;                               // the next step to command
  std::vector<MovingDisk> before_;             // by robot id; its own robots only
  Points before_goals_;

  struct Lockstep {
    StepStates states;
    SeenOnce seen;
  } lock_;
  struct Realtime {
    std::map<int, int> latest_step;  // robot agent -> its latest step
  } live_;
};

}  // namespace swarmform::agents
