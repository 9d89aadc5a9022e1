// The coordinator of a distributed run: waits for every robot, groups them, starts and
// paces the steps, decides when the formation is complete, and writes the output folder.
#include <unistd.h>

#include <chrono>
#include <thread>

#include "swarmform/output.hpp"
#include "swarmform/transport/process.hpp"

using namespace swarmform;
using namespace swarmform::transport;

int main(int argc, char** argv) {
  CLI::App app{"swarmform coordinator: groups the robots, paces the steps, writes the result", "coordinator"};
  ProcessOptions po;
  std::string out;
  app.add_option("--out", out, "output folder (default ./out/<scenario name>)");
  add_process_options(app, po);
  return guarded_main(app, argc, argv, [&] {
    const auto t0 = std::chrono::steady_clock::now();
    const Process p = resolve(po, "coordinator");
    const auto dir = out_dir(out, p.scenario.name);
    auto bus = open_bus(p.bus);
    agents::Coordinator coordinator(p.scenario, p.seed, p.method);
    agents::NodeOptions n = node_options(po, p, agents::Role::kCoordinator, 0);
    n.started = [&] { return coordinator.step() > 0; };
    n.waiting_for = [&] { return coordinator.waiting_for(); };
    const bool tty = isatty(STDERR_FILENO);
    auto last = t0;
    n.tick = [&] {
      const auto now = std::chrono::steady_clock::now();
      if (now - last < std::chrono::seconds(1)) return;
      last = now;
      const std::string line =
          coordinator.step() == 0
              ? fmt::format("coordinator: waiting for {}", coordinator.waiting_for())
              : fmt::format("coordinator: step {:>6}  {:>5}/{} robots at their goals", coordinator.step(),
                            coordinator.at_goal_count(), p.scenario.robots.count);
      if (tty)
        fmt::print(stderr, "\r{:70}", line);
      else
        fmt::print(stderr, "{}\n", line);
    };
    bus->publish(p.config());
    const agents::NodeResult r = run_node(coordinator, *bus, n);
    if (tty) fmt::print(stderr, "\r{:70}\r", "");
    if (!r.ok) {
      fmt::print(stderr, "coordinator: run failed: {}\n", r.failure);
      std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the stop reaches everyone
      return r.bad_input ? 2 : 1;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write_run(dir, p.scenario, coordinator.plan(), coordinator.result(), p.seed, wall,
              {{"dds", vendor_name(p.bus.vendor)}, {"domain", p.bus.domain}});
    return coordinator.result().formed ? 0 : 1;
  });
}
