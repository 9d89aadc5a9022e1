#include "swarmform/agents/agent.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace swarmform::agents {

void StepStates::add(const States& s) {
  Step& step = steps_[s.step];
  if (step.states.empty()) {
    step.states.assign(n_, MovingDisk{});
    step.goals.assign(n_, Vec2::Zero());
  }
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    step.states[static_cast<std::size_t>(s.robots[i])] = s.states[i];
    step.goals[static_cast<std::size_t>(s.robots[i])] = s.goals[i];
  }
  step.count += s.robots.size();
}

void StepStates::put(int step, std::vector<MovingDisk> states, Points goals) {
  const std::size_t count = states.size();
  steps_[step] = Step{std::move(states), std::move(goals), count};
}

bool StepStates::complete(int step) const { return count(step) >= n_; }

std::size_t StepStates::count(int step) const {
  const auto it = steps_.find(step);
  return it == steps_.end() ? 0 : it->second.count;
}

std::pair<std::vector<MovingDisk>, Points> StepStates::take(int step) {
  auto node = steps_.extract(step);
  return {std::move(node.mapped().states), std::move(node.mapped().goals)};
}

void check_states(const States& s, std::size_t robots) {
  if (s.robots.size() != s.states.size() || (s.step > 0 && s.goals.size() != s.robots.size()))
    throw std::runtime_error("malformed States message");
  for (int id : s.robots)
    if (id < 0 || static_cast<std::size_t>(id) >= robots)
      throw std::runtime_error(fmt::format("States names robot {}", id));
}

std::chrono::microseconds realtime_period(double dt, Clock clock) {
  if (clock != Clock::kRealtime) return std::chrono::microseconds(0);
  return std::chrono::microseconds(static_cast<long>(dt * 1e6));
}

}  // namespace swarmform::agents
