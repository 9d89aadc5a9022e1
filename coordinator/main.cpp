// The coordinator of a distributed run: waits for every robot, groups them, judges every
// step, decides when the formation is complete, and writes the output folder.
#include <fmt/format.h>

#include <chrono>
#include <thread>

#include "swarmform/agents/coordinator.hpp"
#include "swarmform/error.hpp"
#include "swarmform/node/process.hpp"
#include "swarmform/output.hpp"
#include "swarmform/transport/dds_bus.hpp"

using namespace swarmform;

int main(int argc, char** argv) {
  CLI::App app{"swarmform coordinator: groups the robots, judges the steps, writes the result",
               "coordinator"};
  node::ProcessArgs args;
  node::add_process_options(app, args, agents::Role::kCoordinator);
  node::use_huge_pages_for_heap();  // it plans
  node::exit_now(node::guarded_main(app, argc, argv, [&]() -> int {
    const auto t0 = std::chrono::steady_clock::now();
    const node::Process p = node::resolve(args);
    const auto dir = out_dir(args.out, p.scenario.name);
    auto bus_options = transport::BusOptions::for_role(agents::Role::kCoordinator, "coordinator",
                                                       p.vendor, p.domain, p.network);
    bus_options.groups = group_count(p.scenario, p.method);
    bus_options.security =
        transport::SecuritySpec::of(args.security, args.identity, agents::Role::kCoordinator, 0);
    auto bus = transport::open_bus(bus_options);
    agents::CoordinatorOptions options;
    options.trajectory.every = args.trajectory_every;
    agents::Coordinator coordinator(p.scenario, p.seed, p.method, p.clock, options);
    node::NodeOptions n = node::node_options(args, p, agents::Role::kCoordinator, 0);
    n.show_progress = true;
    bus->publish(p.config());
    const node::NodeResult r = node::run_node(coordinator, *bus, n);
    if (!args.stats.empty())
      transport::write_wire_counts(args.stats, agents::Role::kCoordinator, 0,
                                   coordinator.result().steps, bus->counts(),
                                   coordinator.data_age());
    if (!r.ok) {
      fmt::print(stderr, "coordinator: run failed: {}\n", r.failure);
      std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the stop reaches everyone
      // Ends here, the bus still open (node::exit_now).
      node::exit_now(r.bad_input ? kExitBadInput : kExitNotFormed);
    }
    const auto end = std::chrono::steady_clock::now();
    const double wall = std::chrono::duration<double>(end - t0).count();
    // How long until the steps began (discovery, grouping, planning, connecting), and the rate
    // of the steps alone: from then to the last step's verdict, without the end's handshake.
    const auto started = coordinator.started_at().value_or(end);
    const double startup = std::chrono::duration<double>(started - t0).count();
    const double stepping =
        std::chrono::duration<double>(coordinator.stopped_at().value_or(end) - started).count();
    const int steps = coordinator.result().steps;
    const double rate = stepping > 0 ? steps / stepping : 0.0;
    fmt::print("distributed run: startup {:.2f} s, {:.0f} steps/s\n", startup, rate);
    write_run(dir, p.scenario, coordinator.plan(), coordinator.result(), p.seed, wall,
              {{"dds", to_string(p.vendor)},
               {"domain", p.domain},
               {"clock", to_string(p.clock)},
               {"startup_s", startup},
               {"steps_per_s", rate}});
    if (auto why = contact_failure(p.scenario, coordinator.result()); !why.empty()) {
      fmt::print(stderr, "coordinator: run failed: {}\n", why);
      // Ends here, the bus still open (node::exit_now).
      node::exit_now(kExitNotFormed);
    }
    // Ends here, the bus still open (node::exit_now).
    node::exit_now(coordinator.result().formed ? kExitDone : kExitNotFormed);
  }));
}
