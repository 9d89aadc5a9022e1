#include "swarmform/agents/messages.hpp"

#include <fmt/format.h>

namespace swarmform::agents {

std::string role_name(Role role) {
  switch (role) {
    case Role::kCoordinator:
      return "coordinator";
    case Role::kGroupAgent:
      return "group agent";
    case Role::kRobotAgent:
      return "robot agent";
    case Role::kWatcher:
      return "watcher";
  }
  return "unknown role";
}

std::string config_mismatch(const Config& theirs, const Config& mine) {
  if (!theirs.unknown.empty())
    return fmt::format(
        "the coordinator runs scenario '{}' with {}, which this build does not know; give every "
        "process the same build",
        theirs.scenario_name, theirs.unknown);
  if (theirs.scenario_yaml == mine.scenario_yaml && theirs.seed == mine.seed &&
      theirs.method == mine.method && theirs.clock == mine.clock)
    return "";
  return fmt::format(
      "the coordinator runs scenario '{}' (seed {}, method {}, clock {}), but this process was "
      "started with '{}' (seed {}, method {}, clock {}); give every process the same "
      "--scenario, --seed, --method and --clock",
      theirs.scenario_name, theirs.seed, to_string(theirs.method), to_string(theirs.clock),
      mine.scenario_name, mine.seed, to_string(mine.method), to_string(mine.clock));
}

std::size_t payload_bytes(const Message& m) {
  constexpr std::size_t kInt = 4, kPoint = 16, kMotion = 32;
  auto ints = [](const std::vector<int>& v) { return kInt + kInt * v.size(); };
  auto points = [](const Points& v) { return kInt + kPoint * v.size(); };
  auto motions = [](const std::vector<MovingDisk>& v) { return kInt + kMotion * v.size(); };
  auto text = [](const std::string& t) { return kInt + t.size() + 1; };
  return std::visit(
      [&](const auto& x) -> std::size_t {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Config>)
          return kInt + text(x.scenario_name) + text(x.scenario_yaml) + 8 + 2 * kInt;
        else if constexpr (std::is_same_v<T, Hello>)
          return kInt + ints(x.robots) + points(x.starts);
        else if constexpr (std::is_same_v<T, GroupingMsg>)
          return kInt + ints(x.group_of) + points(x.starts) + points(x.goals) + 8 +
                 ints(x.agent_of);
        else if constexpr (std::is_same_v<T, PlanMsg>)
          return kInt + ints(x.robots) + points(x.goals);
        else if constexpr (std::is_same_v<T, Control>)
          return 2 * kInt + 2 + text(x.failure);
        else if constexpr (std::is_same_v<T, Command>)
          return 4 * kInt + ints(x.goal_index) + ints(x.groups);
        else if constexpr (std::is_same_v<T, States>)
          return 4 * kInt + 8 + ints(x.robots) + motions(x.states) + points(x.goals) +
                 ints(x.goal_index);
        else if constexpr (std::is_same_v<T, Heartbeat>)
          return 4 * kInt + 8 + text(x.host);
        else if constexpr (std::is_same_v<T, Verdict>)
          return 3 * kInt + 2 + ints(x.cell_counts) + ints(x.robots) + motions(x.states) +
                 points(x.goals) + 8;
        else
          return 0;  // Interest: never sent
      },
      m);
}

}  // namespace swarmform::agents
