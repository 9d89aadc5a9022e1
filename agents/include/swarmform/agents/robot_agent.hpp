// A robot agent of a distributed run: hosts one robot or many, says where they start, and
// moves them every step with ORCA against all their neighbours (core/step.hpp), on the
// commands of their groups.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <unordered_map>
#include <vector>

#include "swarmform/agents/agent.hpp"
#include "swarmform/step.hpp"

namespace swarmform::agents {

class RobotAgent : public Agent {
 public:
  RobotAgent(const Scenario& scenario, int agent, std::vector<int> robots, Points starts,
             Clock clock);
  std::vector<Message> start() override;
  std::vector<Message> handle(const Message& m) override;
  std::string waiting_for() const override;
  int last_step() const override { return step_ - 1; }
  std::chrono::microseconds tick_period() const override;
  std::vector<Message> tick() override;

 private:
  // My robots' preferred velocities and goals from a command of one of their groups.
  void take_command(const Command& c, Points& preferred, Points& goals) const;
  // Step step_ of my robots; `before` holds every robot's state after the step before.
  States step_mine(const std::vector<MovingDisk>& before, const Points& preferred,
                   const Points& goals);
  // Lock step: every step whose commands are complete.
  std::vector<Message> try_step();

  const Scenario& scenario_;
  int agent_;
  std::vector<int> robots_;
  std::unordered_map<int, std::size_t> slot_;  // robot id -> index into robots_
  Points starts_;
  Clock clock_;
  ControllerParams params_;
  std::size_t n_;
  std::set<int> groups_;  // of my robots, once the grouping is in
  int step_ = 1;          // the next step to compute

  // Lock step: step k waits for Command{k} of every group of my robots.
  struct PendingStep {
    std::vector<MovingDisk> before;  // every robot after step k-1
    Points preferred, goals;         // my robots
    std::size_t groups_heard = 0;
  };
  struct Lockstep {
    std::map<int, PendingStep> steps;
    SeenOnce seen;
  } lock_;
  // Realtime: my robots' states are exact; the others' come from the latest command.
  struct Realtime {
    std::vector<MovingDisk> mine;
    Points preferred, goals;  // the latest command of each of my robots
    std::optional<std::vector<MovingDisk>> swarm;
    int swarm_step = 0;
  } live_;
};

}  // namespace swarmform::agents
