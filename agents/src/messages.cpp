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

}  // namespace swarmform::agents
