// A robot agent of a distributed run: hosts one robot or many, says where they start, and
// moves them every step with ORCA against all their neighbours.
#include <fmt/format.h>

#include <stdexcept>

#include "swarmform/agents/robot_agent.hpp"
#include "swarmform/error.hpp"
#include "swarmform/node/process.hpp"
#include "swarmform/parse.hpp"
#include "swarmform/transport/dds_bus.hpp"

using namespace swarmform;

int main(int argc, char** argv) {
  CLI::App app{"swarmform robot agent: hosts robots and moves them with ORCA", "robot_agent"};
  node::ProcessArgs args;
  node::add_process_options(app, args, agents::Role::kRobotAgent);
  node::use_huge_pages_for_heap();  // it allocates per step
  node::exit_now(node::guarded_main(app, argc, argv, [&]() -> int {
    const node::Process p = node::resolve(args);
    std::vector<int> ids;
    try {
      ids = parse_id_ranges(args.robots, p.scenario.robots.count);
    } catch (const std::invalid_argument& e) {
      throw InputError("command line", "--robots", fmt::format("'{}': {}", args.robots, e.what()));
    }
    const int id = args.agent.value_or(ids.front());
    // Its robots start where the scenario's random starts put them (the same in every process).
    const Points all = make_starts(p.scenario, p.seed);
    Points starts;
    for (int i : ids) starts.push_back(all[static_cast<std::size_t>(i)]);
    auto bus_options = transport::BusOptions::for_role(agents::Role::kRobotAgent,
                                                       fmt::format("robot_agent {}", id), p.vendor,
                                                       p.domain, p.network);
    bus_options.robots = ids;
    bus_options.security =
        transport::SecuritySpec::of(args.security, args.identity, agents::Role::kRobotAgent, id);
    auto bus = transport::open_bus(bus_options);
    agents::RobotAgent agent(p.scenario, id, ids, starts, p.clock, args.threads);
    const node::NodeResult r =
        node::run_node(agent, *bus, node::node_options(args, p, agents::Role::kRobotAgent, id));
    if (!args.stats.empty())
      transport::write_wire_counts(args.stats, agents::Role::kRobotAgent, id, agent.last_step(),
                                   bus->counts(), agent.data_age());
    if (!r.ok) fmt::print(stderr, "robot_agent {}: {}\n", id, r.failure);
    // Ends here, the bus still open (node::exit_now).
    node::exit_now(r.ok ? kExitDone : r.bad_input ? kExitBadInput : kExitNotFormed);
  }));
}
