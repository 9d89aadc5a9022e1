#include "swarmform/agents/agent.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace swarmform::agents {

void StepStates::add(int step, const std::vector<int>& robots,
                     const std::vector<MovingDisk>& states, const Points& goals) {
  Step& s = steps_[step];
  s.robots.insert(s.robots.end(), robots.begin(), robots.end());
  s.states.insert(s.states.end(), states.begin(), states.end());
  s.goals.insert(s.goals.end(), goals.begin(), goals.end());
}

std::size_t StepStates::count(int step) const {
  const auto it = steps_.find(step);
  return it == steps_.end() ? 0 : it->second.robots.size();
}

void StepStates::take(int step, std::vector<MovingDisk>& states, Points& goals,
                      std::vector<int>* ids) {
  const auto it = steps_.find(step);
  if (it == steps_.end()) return;
  const Step& s = it->second;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const auto id = static_cast<std::size_t>(s.robots[i]);
    states[id] = s.states[i];
    goals[id] = s.goals[i];
  }
  if (ids) ids->insert(ids->end(), s.robots.begin(), s.robots.end());
  steps_.erase(it);
}

void StepStates::forget_before(int step) { steps_.erase(steps_.begin(), steps_.lower_bound(step)); }

void check_states(const States& s, std::size_t robots) {
  if (s.robots.size() != s.states.size() ||
      (s.goals.size() != s.robots.size() && s.goal_index.size() != s.robots.size()) ||
      (!s.goals.empty() && !s.goal_index.empty()))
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
