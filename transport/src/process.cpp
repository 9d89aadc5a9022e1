#include "swarmform/transport/process.hpp"

#include <fmt/format.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "swarmform/error.hpp"

namespace swarmform::transport {

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void process_on_signal(int) { g_interrupted.store(true); }

}  // namespace

void add_process_options(CLI::App& app, ProcessOptions& o) {
  app.add_option("--scenario", o.scenario,
                 "scenario file (YAML); every process of a run names the same")
      ->required();
  app.add_option("--seed", o.seed, "seed of the random starts (default: the scenario's)");
  app.add_option("--method", o.method, "grouped or whole")
      ->check(CLI::IsMember({"grouped", "whole"}));
  app.add_option("--dds", o.dds, "cyclonedds (default) or fastdds");
  app.add_option("--clock", o.clock,
                 "lockstep (default) or realtime; every process of a run the same");
  app.add_option("--domain", o.domain, "DDS domain id, 0..232");
  app.add_option("--address", o.address,
                 "this host's address on the swarm network (default 127.0.0.1)");
  app.add_option("--peers", o.peers, "addresses of the hosts to discover (default: --address)")
      ->delimiter(',');
  app.add_option("--max-participants", o.max_participants,
                 "DDS participants per host to probe, 1..119 (default 100)");
  app.add_option("--lost-after", o.lost_after_s,
                 "seconds of silence after which a peer is lost (default 2)");
  app.add_option("--start-timeout", o.start_timeout_s,
                 "seconds for everyone to show up (default 30)");
}

agents::Config Process::config() const {
  return {scenario.name, scenario_text, seed, method == Method::kWhole ? 1 : 0,
          clock == agents::Clock::kRealtime ? 1 : 0};
}

Process resolve(const ProcessOptions& o, const std::string& participant_name, agents::Role role,
                int group, std::vector<int> robots) {
  Process p;
  p.scenario = load_scenario(o.scenario);
  std::ifstream f(o.scenario);
  std::stringstream text;
  text << f.rdbuf();
  p.scenario_text = text.str();
  p.seed = o.seed.value_or(p.scenario.robots.seed);
  p.method = o.method == "whole" ? Method::kWhole : Method::kGrouped;
  if (o.clock != "lockstep" && o.clock != "realtime")
    throw InputError("command line", "--clock",
                     fmt::format("'{}': use lockstep or realtime", o.clock));
  p.clock = o.clock == "realtime" ? agents::Clock::kRealtime : agents::Clock::kLockstep;
  try {
    p.bus.vendor = parse_vendor(o.dds);
  } catch (const std::invalid_argument& e) {
    throw InputError("command line", "--dds", e.what());
  }
  p.bus.domain = o.domain;
  p.bus.network.address = o.address;
  p.bus.network.peers = o.peers.empty() ? std::vector<std::string>{o.address} : o.peers;
  p.bus.network.max_participants_per_host = o.max_participants;
  p.bus.name = participant_name;
  p.bus.role = role;
  p.bus.group = group;
  p.bus.robots = std::move(robots);
  try {
    validate(p.bus);
  } catch (const std::invalid_argument& e) {
    throw InputError("command line", "DDS options", e.what());
  }
  if (!(o.lost_after_s >= 0.5 && o.lost_after_s <= 600))
    throw InputError("command line", "--lost-after", "must be 0.5..600 seconds");
  if (!(o.start_timeout_s >= 1 && o.start_timeout_s <= 3600))
    throw InputError("command line", "--start-timeout", "must be 1..3600 seconds");
  return p;
}

agents::NodeOptions node_options(const ProcessOptions& o, const Process& p, agents::Role role,
                                 int id) {
  std::signal(SIGINT, process_on_signal);
  std::signal(SIGTERM, process_on_signal);
  agents::NodeOptions n;
  n.role = role;
  n.id = id;
  n.lost_after = std::chrono::milliseconds(static_cast<int>(o.lost_after_s * 1000));
  n.start_timeout = std::chrono::milliseconds(static_cast<int>(o.start_timeout_s * 1000));
  n.interrupted = &g_interrupted;
  const agents::Config mine = p.config();
  n.check_config = [mine](const agents::Config& theirs) -> std::string {
    if (theirs.scenario_yaml != mine.scenario_yaml || theirs.seed != mine.seed ||
        theirs.method != mine.method || theirs.clock != mine.clock)
      return fmt::format(
          "the coordinator runs scenario '{}' (seed {}, method {}, clock {}), but this process was "
          "started with '{}' "
          "(seed {}, method {}, clock {}); give every process the same --scenario, --seed, "
          "--method and --clock",
          theirs.scenario_name, theirs.seed, theirs.method ? "whole" : "grouped",
          theirs.clock ? "realtime" : "lockstep", mine.scenario_name, mine.seed,
          mine.method ? "whole" : "grouped", mine.clock ? "realtime" : "lockstep");
    return "";
  };
  return n;
}

void exit_now(int code) {
  std::fflush(nullptr);
  std::_Exit(code);
}

int guarded_main(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    return body();
  } catch (const InputError& e) {  // bad input: the message names the file and the field
    fmt::print(stderr, "{}: error: {}\n", app.get_name(), e.what());
    return 2;
  } catch (const InfeasibleError& e) {  // a scenario without a solution is bad input too
    fmt::print(stderr, "{}: error: {}\n", app.get_name(), e.what());
    return 2;
  } catch (const std::exception& e) {  // never a crash: say what went wrong
    fmt::print(stderr, "{}: error: {}\n", app.get_name(), e.what());
    return 1;
  }
}

}  // namespace swarmform::transport
