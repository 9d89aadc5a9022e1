// A group agent of a distributed run: takes its group's optimal pattern from the grouping,
// then steers its robots every step.
#include <fmt/format.h>

#include "swarmform/agents/group_agent.hpp"
#include "swarmform/error.hpp"
#include "swarmform/node/process.hpp"
#include "swarmform/transport/dds_bus.hpp"

using namespace swarmform;

int main(int argc, char** argv) {
  CLI::App app{"swarmform group agent: plans one group's pattern and steers its robots",
               "group_agent"};
  node::ProcessArgs args;
  node::add_process_options(app, args, agents::Role::kGroupAgent);
  node::exit_now(node::guarded_main(app, argc, argv, [&] {
    const node::Process p = node::resolve(args);
    const int group = args.group, groups = group_count(p.scenario, p.method);
    if (group < 0 || group >= groups)
      throw InputError(
          "command line", "--group",
          fmt::format("{} is not a group: this run has groups 0..{}", group, groups - 1));
    auto bus_options = transport::BusOptions::for_role(agents::Role::kGroupAgent,
                                                       fmt::format("group_agent {}", group),
                                                       p.vendor, p.domain, p.network);
    bus_options.group = group;
    auto bus = transport::open_bus(bus_options);
    agents::GroupAgent agent(p.scenario, group, p.clock);
    const node::NodeResult r =
        node::run_node(agent, *bus, node::node_options(args, p, agents::Role::kGroupAgent, group));
    if (!args.stats.empty())
      transport::write_wire_counts(args.stats, agents::Role::kGroupAgent, group, agent.last_step(),
                                   bus->counts());
    if (!r.ok) fmt::print(stderr, "group_agent {}: {}\n", group, r.failure);
    return r.ok ? kExitDone : r.bad_input ? kExitBadInput : kExitNotFormed;
  }));
}
