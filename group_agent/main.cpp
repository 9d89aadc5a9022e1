// A group agent of a distributed run: plans its group's optimal pattern once the grouping
// is in, then steers its robots every step.
#include "swarmform/error.hpp"
#include "swarmform/transport/process.hpp"

using namespace swarmform;
using namespace swarmform::transport;

int main(int argc, char** argv) {
  CLI::App app{"swarmform group agent: plans one group's pattern and steers its robots",
               "group_agent"};
  ProcessOptions po;
  int group = 0;
  app.add_option("--group", group,
                 "which group (0-based; one per pattern, or 0 for --method whole)")
      ->required();
  add_process_options(app, po);
  exit_now(guarded_main(app, argc, argv, [&] {
    const Process p =
        resolve(po, fmt::format("group_agent {}", group), agents::Role::kGroupAgent, group);
    const int groups =
        p.method == Method::kWhole ? 1 : static_cast<int>(p.scenario.patterns.size());
    if (group < 0 || group >= groups)
      throw InputError(
          "command line", "--group",
          fmt::format("{} is not a group: this run has groups 0..{}", group, groups - 1));
    auto bus = open_bus(p.bus);
    agents::GroupAgent agent(p.scenario, p.seed, p.method, group, p.clock);
    const agents::NodeResult r =
        run_node(agent, *bus, node_options(po, p, agents::Role::kGroupAgent, group));
    if (!r.ok) fmt::print(stderr, "group_agent {}: {}\n", group, r.failure);
    return r.ok ? 0 : r.bad_input ? 2 : 1;
  }));
}
