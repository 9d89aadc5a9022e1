// A group agent of a distributed run: hosts one or more groups. For each it takes the group's
// optimal pattern from the grouping, then, every step, assigns the group's robots their goals
// from their states (it hears its own groups' robots only) and sends them the command. Its id
// is its first group; robot agents send it one States copy for all its groups.
#pragma once

#include <memory>
#include <optional>
#include <set>
#include <vector>

#include "swarmform/agents/agent.hpp"
#include "swarmform/agents/goal_book.hpp"
#include "swarmform/step.hpp"

namespace swarmform {
class ThreadPool;
}

namespace swarmform::agents {

class GroupAgent : public Agent {
 public:
  // `groups`: not empty. With `threads` > 1 the groups ready together are assigned in
  // parallel; the commands are the same with any count.
  GroupAgent(const Scenario& scenario, std::vector<int> groups, Clock clock, int threads = 1);
  ~GroupAgent() override;
  std::vector<Message> handle(const Message& m) override;
  std::vector<Message> flush() override;
  std::string waiting_for() const override;
  int last_step() const override;  // the least over its groups
  std::chrono::microseconds tick_period() const override;
  std::vector<Message> tick() override;
  // Realtime: 0.8 of a step after each step is due: the deadline of a group's command for the
  // next step when not all of its robots' states came in before (a fresh command goes out as
  // soon as they have, GroupAgent::flush), late enough for slow agents, early enough to arrive.
  std::optional<std::chrono::steady_clock::time_point> tick_origin() const override {
    return origin_;
  }
  const DataAge* data_age() const override { return &age_; }
  int id() const { return id_; }

 private:
  class Steering;  // one group
  // Each ready group's command, assigned in parallel; `fresh`: from a new step of all its
  // robots. Realtime: one per group; lock step: one per robot agent of their robots.
  std::vector<Message> commands(const std::vector<Steering*>& ready, bool fresh = false);
  std::vector<char> direct_groups(std::set<int>& reached) const;  // lock step, by slot
  const Scenario& scenario_;
  Clock clock_;
  int id_;
  std::vector<std::unique_ptr<Steering>> groups_;  // ascending group ids
  std::vector<int> slot_of_group_;                 // group id -> index into groups_, or -1
  std::vector<int> group_of_;                      // every robot's, once the grouping is in
  std::vector<int> agent_of_;                      // every robot's robot agent (lock step)
  GoalBook book_;                                  // every group's goals, from the grouping
  std::unique_ptr<ThreadPool> pool_;
  // Lock step: the coordinator's Control of step 0 came (connecting), and its go (step 1).
  bool control0_ = false, go_ = false;
  DataAge age_;  // realtime: of the states each command is made from
  std::optional<std::chrono::steady_clock::time_point> origin_;
};

}  // namespace swarmform::agents
