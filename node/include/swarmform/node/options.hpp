// The command line of the three processes of a run, in one place: what `swarmform run` and
// `swarmform launch` write (to_argv) and what coordinator, group_agent and robot_agent parse
// (add_process_options), so the two cannot drift apart.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarmform/agents/messages.hpp"
#include "swarmform/run_spec.hpp"

namespace swarmform::node {

// --name VALUE into an enum of core/run_spec.hpp; a bad value is an InputError naming the
// option and the choices, thrown while parsing.
template <class E>
CLI::Option* add_enum_option(CLI::App& app, const std::string& name, E& value,
                             const std::string& help) {
  return app.add_option_function<std::string>(
      name,
      [&value, name](const std::string& text) {
        value = parse_enum<E>(text, "command line", name);
      },
      help + " (" + choices<E>() + "; default " + std::string(to_string(value)) + ")");
}

struct ProcessArgs {
  // Every role.
  std::string scenario;
  std::optional<std::uint64_t> seed;  // default: the scenario's
  Method method = Method::kGrouped;
  Clock clock = Clock::kLockstep;
  Vendor dds = Vendor::kCycloneDds;
  int domain = 0;
  std::string address = "127.0.0.1";
  std::vector<std::string> peers;  // empty: the address itself
  int max_participants = 100;
  Twins twins = Twins::kAuto;
  double lost_after_s = 2.0;
  double start_timeout_s = 30.0;
  // DDS-Security: the key set (`swarmform keys`; "" runs unsecured) and the identity in it
  // ("": the role's default, transport/keystore.hpp identity_name).
  std::string security;
  std::string identity;
  // Where to write this process's wire counts (JSON) when it ends; "" for nowhere.
  std::string stats;
  // This host's name in heartbeats ("": the host name; launch plans: the plan's name).
  std::string host_name;
  // The coordinator's output folder ("": ./out/<scenario name>), and which steps its
  // trajectory keeps (0: by size; core/sim.hpp).
  std::string out;
  int trajectory_every = 0;
  // A group agent's groups ("3", "0-4", "0-1,6").
  std::string groups = "0";
  // Group and robot agents: threads for its groups' assignments or its robots' steps. One by
  // default: on a host with as many agents as cores, more threads only compete.
  int threads = 1;
  // A robot agent's robots ("0-31", "4", "0-3,8") and its id (default: its first robot).
  std::string robots;
  std::optional<int> agent;
};

// The live view's watcher (watcher/, docs/watch.md): what `swarmform watch` and
// `swarmform run --watch` give it.
struct WatchArgs {
  Vendor dds = Vendor::kCycloneDds;
  int domain = 0;
  std::string address = "127.0.0.1";
  std::vector<std::string> peers;  // empty: the address itself
  int max_participants = 100;
  std::string plan, host;  // a launch plan's network and domain, as its host NAME
  int groups = 0;          // the run's groups, if known (a plan gives them): read from the start
  std::string security, identity;  // DDS-Security; the identity defaults to "watcher"
  int port = 0;                    // 0: 8480 if free, else any free port
  int fps = 30;
  double wait_s = 10;    // no run heard this long: exit 1
  double linger_s = -1;  // after the end, serve this long (-1: until Ctrl-C)
  double lost_after_s = 2;
  std::string ready_file;  // written with the page's address once it listens
  std::string report;      // the page's own measurements and the end, as JSON, at exit
};
void add_watch_options(CLI::App& app, WatchArgs& args);
std::vector<std::string> to_argv(const std::string& program, const WatchArgs& args);

// The options of `role` on `app`, bound to `args`. A bad choice (--dds rti) is an InputError
// naming the option, thrown while parsing.
void add_process_options(CLI::App& app, ProcessArgs& args, agents::Role role);

// The argv of `program` (a path) playing `role` with `args`: parsed back by
// add_process_options, it gives `args` again.
std::vector<std::string> to_argv(const std::string& program, const ProcessArgs& args,
                                 agents::Role role);

}  // namespace swarmform::node
