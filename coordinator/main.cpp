// The coordinator of a distributed run: waits for every robot, groups them, starts and
// paces the steps, decides when the formation is complete, and writes the output folder.
#include <unistd.h>

#include <chrono>
#include <optional>
#include <thread>

#include "swarmform/output.hpp"
#include "swarmform/transport/process.hpp"

using namespace swarmform;
using namespace swarmform::transport;

int main(int argc, char** argv) {
  CLI::App app{"swarmform coordinator: groups the robots, paces the steps, writes the result",
               "coordinator"};
  ProcessOptions po;
  std::string out;
  app.add_option("--out", out, "output folder (default ./out/<scenario name>)");
  add_process_options(app, po);
  exit_now(guarded_main(app, argc, argv, [&] {
    const auto t0 = std::chrono::steady_clock::now();
    const Process p = resolve(po, "coordinator", agents::Role::kCoordinator);
    const auto dir = out_dir(out, p.scenario.name);
    auto bus = open_bus(p.bus);
    agents::Coordinator coordinator(p.scenario, p.seed, p.method, true, p.clock);
    agents::NodeOptions n = node_options(po, p, agents::Role::kCoordinator, 0);
    n.started = [&] { return coordinator.step() > 0; };
    n.waiting_for = [&] { return coordinator.waiting_for(); };
    n.step = [&] { return coordinator.step(); };
    const bool tty = isatty(STDERR_FILENO);
    auto last = t0;
    int last_step = 0;
    n.tick = [&] {
      const auto now = std::chrono::steady_clock::now();
      if (now - last < std::chrono::seconds(1)) return;
      last = now;
      std::string line =
          coordinator.step() == 0
              ? fmt::format("coordinator: waiting for {}", coordinator.waiting_for())
              : fmt::format("coordinator: step {:>6}  {:>5}/{} robots at their goals",
                            coordinator.step(), coordinator.at_goal_count(),
                            p.scenario.robots.count);
      if (coordinator.step() > 0 && coordinator.step() == last_step)
        line += "  waiting for " + coordinator.waiting_for();
      last_step = coordinator.step();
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
    const auto end = std::chrono::steady_clock::now();
    const double wall = std::chrono::duration<double>(end - t0).count();
    // How long until the steps began (discovery, grouping, planning), and the step rate.
    const double startup =
        std::chrono::duration<double>(coordinator.started_at().value_or(end) - t0).count();
    const double stepping = wall - startup;
    const int steps = coordinator.result().steps;
    fmt::print("distributed run: startup {:.2f} s, {:.0f} steps/s\n", startup,
               stepping > 0 ? steps / stepping : 0.0);
    write_run(dir, p.scenario, coordinator.plan(), coordinator.result(), p.seed, wall,
              {{"dds", vendor_name(p.bus.vendor)},
               {"domain", p.bus.domain},
               {"clock", p.clock == agents::Clock::kRealtime ? "realtime" : "lockstep"},
               {"startup_s", startup},
               {"steps_per_s", stepping > 0 ? steps / stepping : 0.0}});
    return coordinator.result().formed ? 0 : 1;
  }));
}
