// What the three executables (coordinator, group_agent, robot_agent) share: their common
// options, the scenario they agree on, the bus, signals and exit codes.
#pragma once

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <functional>
#include <optional>
#include <string>

#include "swarmform/agents/node.hpp"
#include "swarmform/scenario.hpp"
#include "swarmform/transport/dds_bus.hpp"

namespace swarmform::transport {

struct ProcessOptions {
  std::string scenario;
  std::optional<std::uint64_t> seed;
  std::string method = "grouped";
  std::string dds = "cyclonedds";
  std::string clock = "lockstep";
  int domain = 0;
  std::string address = "127.0.0.1";
  std::vector<std::string> peers;  // default: the address itself
  int max_participants = 100;
  double lost_after_s = 2.0;
  double start_timeout_s = 30.0;
};
void add_process_options(CLI::App& app, ProcessOptions& o);

// What the options name, checked: the scenario loaded, the bus options validated. Throws
// InputError naming the option and the problem.
struct Process {
  Scenario scenario;
  std::string scenario_text;
  std::uint64_t seed = 0;
  Method method = Method::kGrouped;
  agents::Clock clock = agents::Clock::kLockstep;
  BusOptions bus;
  agents::Config config() const;
};
Process resolve(const ProcessOptions& o, const std::string& participant_name, agents::Role role,
                int group = 0, std::vector<int> robots = {});

// Node options with the timing of `o`, a Ctrl-C/SIGTERM flag, and (for group and robot
// agents) a check that the coordinator runs what this process was started with.
agents::NodeOptions node_options(const ProcessOptions& o, const Process& p, agents::Role role,
                                 int id);

// Parses, runs `body`, and maps what escapes to exit codes: bad input 2, anything else 1.
int guarded_main(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

// Ends the process at once, without tearing DDS down: Fast DDS 2.9.1 (Debian's build keeps
// its assertions) can abort in PDP.cpp:1140 when many participants leave together. The
// peers see this participant's lease run out instead, and none of them needs it any more.
[[noreturn]] void exit_now(int code);

}  // namespace swarmform::transport
