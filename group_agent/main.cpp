// A group agent of a distributed run: takes its groups' optimal patterns from the grouping,
// then steers their robots every step.
#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "swarmform/agents/group_agent.hpp"
#include "swarmform/error.hpp"
#include "swarmform/node/process.hpp"
#include "swarmform/parse.hpp"
#include "swarmform/transport/dds_bus.hpp"

using namespace swarmform;

int main(int argc, char** argv) {
  CLI::App app{"swarmform group agent: steers the robots of one group or several", "group_agent"};
  node::ProcessArgs args;
  node::add_process_options(app, args, agents::Role::kGroupAgent);
  node::use_huge_pages_for_heap();  // it allocates per step
  node::exit_now(node::guarded_main(app, argc, argv, [&]() -> int {
    const node::Process p = node::resolve(args);
    const int groups = group_count(p.scenario, p.method);
    std::vector<int> hosted;
    try {
      hosted = parse_id_ranges(args.groups, groups);
    } catch (const std::invalid_argument& e) {
      throw InputError(
          "command line", "--group",
          fmt::format("'{}': {} (this run has groups 0..{})", args.groups, e.what(), groups - 1));
    }
    // Its id, in heartbeats and messages, is its first group.
    const int id = *std::min_element(hosted.begin(), hosted.end());
    auto bus_options = transport::BusOptions::for_role(agents::Role::kGroupAgent,
                                                       fmt::format("group_agent {}", id), p.vendor,
                                                       p.domain, p.network);
    bus_options.hosted = hosted;
    bus_options.security =
        transport::SecuritySpec::of(args.security, args.identity, agents::Role::kGroupAgent, id);
    auto bus = transport::open_bus(bus_options);
    agents::GroupAgent agent(p.scenario, hosted, p.clock, args.threads);
    const node::NodeResult r =
        node::run_node(agent, *bus, node::node_options(args, p, agents::Role::kGroupAgent, id));
    if (!args.stats.empty())
      transport::write_wire_counts(args.stats, agents::Role::kGroupAgent, id, agent.last_step(),
                                   bus->counts(), agent.data_age());
    if (!r.ok) fmt::print(stderr, "group_agent {}: {}\n", id, r.failure);
    // Ends here, the bus still open (node::exit_now).
    node::exit_now(r.ok ? kExitDone : r.bad_input ? kExitBadInput : kExitNotFormed);
  }));
}
