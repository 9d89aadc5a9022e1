#include "run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>

#include "swarmform/error.hpp"
#include "swarmform/launch/launcher.hpp"
#include "swarmform/launch/plan.hpp"
#include "swarmform/output.hpp"
#include "swarmform/scenario.hpp"
#include "swarmform/transport/dds_bus.hpp"

namespace swarmform::cli {

namespace fs = std::filesystem;

namespace {

// The command line of one process of a run.
struct Invocation {
  std::string scenario, method, clock;
  std::uint64_t seed = 0;
  int domain = 0;
  std::string address, peers;  // empty: loopback
  int participants = 0;        // on the busiest host: how many participant indices to probe
};
std::vector<std::string> process_args(const std::string& program, const Invocation& run,
                                      const std::string& vendor) {
  std::vector<std::string> a{launch::own_folder() + "/" + program,
                             "--scenario",
                             run.scenario,
                             "--seed",
                             std::to_string(run.seed),
                             "--method",
                             run.method,
                             "--domain",
                             std::to_string(run.domain),
                             "--dds",
                             vendor,
                             "--clock",
                             run.clock};
  if (!run.address.empty()) a.insert(a.end(), {"--address", run.address, "--peers", run.peers});
  // Probing fewer indices than the default 100 is less discovery traffic, and faster.
  if (run.participants > 0)
    a.insert(a.end(), {"--max-participants", std::to_string(std::min(119, run.participants + 8))});
  return a;
}

int launch_and_report(const std::vector<launch::ProcessSpec>& procs, const fs::path& logs,
                      bool verbose) {
  std::fflush(stdout);
  launch::LaunchOptions lo;
  lo.verbose = verbose;
  const launch::LaunchResult r = launch::run_processes(procs, lo);
  for (const auto& p : r.problems) fmt::print(stderr, "run: {}\n", p);
  if (!r.problems.empty())
    fmt::print(stderr, "run: the logs of every process are in {}\n", logs.string());
  return r.exit_code;
}

}  // namespace

void add_run_options(CLI::App* cmd, RunOptions& o) {
  cmd->add_option("scenario", o.scenario, "scenario file (YAML)")->required();
  cmd->add_option("--seed", o.seed, "seed of the random starts (overrides the scenario's)");
  cmd->add_option("--method", o.method, "grouped (the paper's method) or whole (the baseline)")
      ->check(CLI::IsMember({"grouped", "whole"}));
  cmd->add_option("--dds", o.dds,
                  "cyclonedds (default), fastdds, or mixed (processes alternate between the two)");
  cmd->add_option("--robots-per-agent", o.robots_per_agent,
                  "robots hosted by one robot agent (default: 1 up to 64 robots, else 8 agents)");
  cmd->add_option("--clock", o.clock,
                  "lockstep: every step waits for its inputs (the result of sim); realtime: robots "
                  "move every dt "
                  "of wall time with the latest data, as real robots would");
  cmd->add_option("--domain", o.domain,
                  "DDS domain id, 0..232 (default 0); one per concurrent run");
  cmd->add_option("--out", o.out, "output folder (default ./out/<scenario name>)");
  cmd->add_flag("--verbose", o.verbose, "say when each process ends");
}

int run_distributed(const RunOptions& o) {
  const Scenario s = load_scenario(o.scenario);  // bad input stops here, before any process
  if (o.dds != "fastdds" && o.dds != "cyclonedds" && o.dds != "mixed")
    throw InputError("command line", "--dds",
                     fmt::format("'{}': use fastdds, cyclonedds or mixed", o.dds));
  if (o.clock != "lockstep" && o.clock != "realtime")
    throw InputError("command line", "--clock",
                     fmt::format("'{}': use lockstep or realtime", o.clock));
  try {
    transport::BusOptions bus;
    bus.domain = o.domain;
    transport::validate(bus);
  } catch (const std::invalid_argument& e) {
    throw InputError("command line", "--domain", e.what());
  }
  const int n = s.robots.count;
  const int per_agent = o.robots_per_agent.value_or(n <= 64 ? 1 : (n + 7) / 8);
  if (per_agent < 1 || per_agent > n)
    throw InputError("command line", "--robots-per-agent",
                     fmt::format("{}: must be 1..{}", per_agent, n));
  const std::uint64_t seed = o.seed.value_or(s.robots.seed);
  const fs::path dir = out_dir(o.out, s.name);
  const fs::path logs = dir / "logs";
  fs::create_directories(logs);

  const int groups_n = o.method == "whole" ? 1 : static_cast<int>(s.patterns.size());
  const Invocation run{
      o.scenario, o.method, o.clock, seed,
      o.domain,   "",       "",      1 + groups_n + (n + per_agent - 1) / per_agent};
  int index = 0;  // mixed: processes alternate vendors
  auto vendor = [&] { return o.dds != "mixed" ? o.dds : (index++ % 2 ? "cyclonedds" : "fastdds"); };
  std::vector<launch::ProcessSpec> procs;
  auto coordinator = process_args("coordinator", run, vendor());
  coordinator.insert(coordinator.end(), {"--out", dir.string()});
  procs.push_back({"coordinator", coordinator, true, ""});
  const int groups = o.method == "whole" ? 1 : static_cast<int>(s.patterns.size());
  for (int g = 0; g < groups; ++g) {
    auto args = process_args("group_agent", run, vendor());
    args.insert(args.end(), {"--group", std::to_string(g)});
    procs.push_back({fmt::format("group_agent {}", g), args, false,
                     (logs / fmt::format("group_agent_{}.log", g)).string()});
  }
  int agents = 0;
  for (int first = 0; first < n; first += per_agent, ++agents) {
    const int last = std::min(n, first + per_agent) - 1;
    auto args = process_args("robot_agent", run, vendor());
    args.insert(args.end(),
                {"--robots", fmt::format("{}-{}", first, last), "--agent", std::to_string(agents)});
    procs.push_back({fmt::format("robot_agent {} (robots {}-{})", agents, first, last), args, false,
                     (logs / fmt::format("robot_agent_{}.log", agents)).string()});
  }
  fmt::print(
      "{}: starting {} processes on this host (1 coordinator, {} group agent(s), {} robot "
      "agent(s)), DDS {}, "
      "domain {}, clock {}\n",
      s.name, procs.size(), groups, agents, o.dds, o.domain, o.clock);
  return launch_and_report(procs, logs, o.verbose);
}

void add_launch_options(CLI::App* cmd, LaunchOptions& o) {
  cmd->add_option("plan", o.plan, "launch plan (YAML, see deploy/README.md)")->required();
  cmd->add_option("--host", o.host, "start only this host's processes (run it on that host)");
  cmd->add_option("--out", o.out,
                  "the coordinator's output folder (default ./out/<scenario name>)");
  cmd->add_flag("--verbose", o.verbose, "say when each process ends");
}

int run_launch_plan(const LaunchOptions& o) {
  const launch::LaunchPlan plan = launch::load_plan(o.plan);
  const Scenario s = load_scenario(plan.scenario);
  bool found = o.host.empty();
  for (const auto& h : plan.hosts) found = found || h.name == o.host;
  if (!found)
    throw InputError(o.plan, "--host", fmt::format("no host named '{}' in the plan", o.host));
  const fs::path dir = out_dir(o.out, s.name);
  const fs::path logs = dir / "logs";
  fs::create_directories(logs);
  std::string peers;
  for (const auto& h : plan.hosts) {
    if (!peers.empty()) peers += ',';
    peers += h.address;
  }
  int index = 0;
  auto vendor = [&] {
    return plan.dds != "mixed" ? plan.dds : (index++ % 2 ? "cyclonedds" : "fastdds");
  };
  std::vector<launch::ProcessSpec> procs;
  for (const auto& h : plan.hosts) {
    const Invocation run{plan.scenario, plan.method, plan.clock, plan.seed.value_or(s.robots.seed),
                         plan.domain,   h.address,   peers,      0};
    const bool here = o.host.empty() || o.host == h.name;
    auto add = [&](const std::string& name, std::vector<std::string> args, bool coordinator,
                   const std::string& log) {
      if (!here) return;
      if (o.host.empty() && !h.netns.empty())
        args.insert(args.begin(), {"/usr/sbin/ip", "netns", "exec", h.netns});
      procs.push_back({fmt::format("{} on {}", name, h.name), std::move(args), coordinator, log});
    };
    if (h.coordinator) {
      auto args = process_args("coordinator", run, vendor());
      args.insert(args.end(), {"--out", dir.string()});
      add("coordinator", args, true, "");
    }
    for (int g : h.groups) {
      auto args = process_args("group_agent", run, vendor());
      args.insert(args.end(), {"--group", std::to_string(g)});
      add(fmt::format("group_agent {}", g), args, false,
          (logs / fmt::format("group_agent_{}.log", g)).string());
    }
    for (std::size_t i = 0; i < h.robots.size();
         i += static_cast<std::size_t>(h.robots_per_agent)) {
      std::string ids;
      for (std::size_t j = i;
           j < std::min(h.robots.size(), i + static_cast<std::size_t>(h.robots_per_agent)); ++j) {
        if (!ids.empty()) ids += ',';
        ids += std::to_string(h.robots[j]);
      }
      auto args = process_args("robot_agent", run, vendor());
      args.insert(args.end(), {"--robots", ids});
      add(fmt::format("robot_agent {}", h.robots[i]), args, false,
          (logs / fmt::format("robot_agent_{}.log", h.robots[i])).string());
    }
  }
  fmt::print("{}: starting {} processes of {} ({}), DDS {}, domain {}\n", s.name, procs.size(),
             o.plan, o.host.empty() ? "every host" : "host " + o.host, plan.dds, plan.domain);
  return launch_and_report(procs, logs, o.verbose);
}

}  // namespace swarmform::cli
