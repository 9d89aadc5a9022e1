// A group agent of a distributed run: plans its group's optimal pattern once the grouping is
// in, then sends its robots their commands every step. In the lock step it paces the run: it
// judges every step as the coordinator does (core/step.hpp) and commands the next one.
#pragma once

#include <map>
#include <optional>
#include <vector>

#include "swarmform/agents/agent.hpp"
#include "swarmform/step.hpp"

namespace swarmform::agents {

class GroupAgent : public Agent {
 public:
  GroupAgent(const Scenario& scenario, std::uint64_t seed, Method method, int group, Clock clock);
  std::vector<Message> handle(const Message& m) override;
  std::string waiting_for() const override;
  int last_step() const override { return next_ > 0 ? next_ - 1 : 0; }
  std::chrono::microseconds tick_period() const override;
  std::vector<Message> tick() override;

 private:
  std::vector<Message> on_grouping(const GroupingMsg& g);
  // Command{k} from every robot's state after step k-1 and the verdict on it.
  Command command(int k, const std::vector<MovingDisk>& before, const StepJudge::Verdict* verdict);
  // Lock step: every step whose inputs are complete.
  std::vector<Message> try_step();

  const Scenario& scenario_;
  std::uint64_t seed_;
  Method method_;
  int group_;
  Clock clock_;
  std::size_t n_;
  std::optional<GroupController> controller_;  // once the grouping is in
  int next_ = 1;                               // the next step to command; -1 after the last

  struct Lockstep {
    explicit Lockstep(std::size_t n) : states(n) {}
    StepStates states;
    SeenOnce seen;
    std::optional<StepJudge> judge;
  } lock_;
  struct Realtime {
    std::map<int, int> latest_step;  // robot agent -> its latest step
    std::vector<MovingDisk> states;  // the latest of every robot
  } live_;
};

}  // namespace swarmform::agents
