// A robot agent of a distributed run: hosts one robot or many, says where they start, and
// moves them every step with ORCA against all their neighbours.
#include <algorithm>
#include <sstream>

#include "swarmform/error.hpp"
#include "swarmform/planner.hpp"
#include "swarmform/transport/process.hpp"

using namespace swarmform;
using namespace swarmform::transport;

namespace {

// "0-31", "4", "0-3,8,10-11" -> robot ids; InputError unless each is a robot of the scenario.
std::vector<int> parse_robots(const std::string& text, int count) {
  std::vector<int> ids;
  std::stringstream in(text);
  std::string part;
  auto bad = [&](const std::string& why) {
    return InputError("command line", "--robots", fmt::format("'{}': {}", text, why));
  };
  while (std::getline(in, part, ',')) {
    int first = 0, last = 0;
    char dash = 0;
    std::stringstream p(part);
    if (!(p >> first)) throw bad("expected ranges like 0-31 or 4,7");
    last = first;
    if (p >> dash) {
      if (dash != '-' || !(p >> last)) throw bad("expected ranges like 0-31 or 4,7");
    }
    if (!p.eof() && p.peek() != EOF) throw bad("expected ranges like 0-31 or 4,7");
    if (first < 0 || last >= count || first > last)
      throw bad(fmt::format("robots must be in 0..{} and ranges ascending", count - 1));
    for (int i = first; i <= last; ++i) ids.push_back(i);
  }
  std::vector<int> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  if (ids.empty()) throw bad("names no robot");
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    throw bad("names a robot twice");
  return ids;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarmform robot agent: hosts robots and moves them with ORCA", "robot_agent"};
  ProcessOptions po;
  std::string robots;
  std::optional<int> agent_id;
  app.add_option("--robots", robots, "the robots it hosts: 0-31, 4 or 0-3,8")->required();
  app.add_option("--agent", agent_id, "its id among the robot agents (default: its first robot)");
  add_process_options(app, po);
  exit_now(guarded_main(app, argc, argv, [&] {
    const std::vector<int> ids = parse_robots(robots, load_scenario(po.scenario).robots.count);
    Process p = resolve(po, "robot_agent " + robots, agents::Role::kRobotAgent, 0, ids);
    const int id = agent_id.value_or(ids.front());
    // Its robots start where the scenario's random starts put them (the same in every process).
    const Points all = make_starts(p.scenario, p.seed);
    Points starts;
    for (int i : ids) starts.push_back(all[static_cast<std::size_t>(i)]);
    auto bus = open_bus(p.bus);
    agents::RobotAgent agent(p.scenario, id, ids, starts, p.clock);
    const agents::NodeResult r =
        run_node(agent, *bus, node_options(po, p, agents::Role::kRobotAgent, id));
    if (!r.ok) fmt::print(stderr, "robot_agent {}: {}\n", id, r.failure);
    return r.ok ? 0 : r.bad_input ? 2 : 1;
  }));
}
