#include "run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>

#include "swarmform/error.hpp"
#include "swarmform/launch/launcher.hpp"
#include "swarmform/output.hpp"
#include "swarmform/scenario.hpp"
#include "swarmform/transport/dds_bus.hpp"

namespace swarmform::cli {

namespace fs = std::filesystem;

void add_run_options(CLI::App* cmd, RunOptions& o) {
  cmd->add_option("scenario", o.scenario, "scenario file (YAML)")->required();
  cmd->add_option("--seed", o.seed, "seed of the random starts (overrides the scenario's)");
  cmd->add_option("--method", o.method, "grouped (the paper's method) or whole (the baseline)")
      ->check(CLI::IsMember({"grouped", "whole"}));
  cmd->add_option("--dds", o.dds, "fastdds, cyclonedds, or mixed (processes alternate between the two)");
  cmd->add_option("--robots-per-agent", o.robots_per_agent,
                  "robots hosted by one robot agent (default: 1 up to 64 robots, else 8 agents)");
  cmd->add_option("--clock", o.clock, "lockstep: every step waits for its inputs (same result as sim)");
  cmd->add_option("--domain", o.domain, "DDS domain id, 0..232 (default 0); one per concurrent run");
  cmd->add_option("--out", o.out, "output folder (default ./out/<scenario name>)");
  cmd->add_flag("--verbose", o.verbose, "say when each process ends");
}

int run_distributed(const RunOptions& o) {
  const Scenario s = load_scenario(o.scenario);  // bad input stops here, before any process
  if (o.dds != "fastdds" && o.dds != "cyclonedds" && o.dds != "mixed")
    throw InputError("command line", "--dds", fmt::format("'{}': use fastdds, cyclonedds or mixed", o.dds));
  if (o.clock != "lockstep")
    throw InputError("command line", "--clock", fmt::format("'{}': only lockstep is built so far", o.clock));
  try {
    transport::validate({transport::Vendor::kFastDds, o.domain, {}, "", {}});
  } catch (const std::invalid_argument& e) {
    throw InputError("command line", "--domain", e.what());
  }
  const int n = s.robots.count;
  const int per_agent = o.robots_per_agent.value_or(n <= 64 ? 1 : (n + 7) / 8);
  if (per_agent < 1 || per_agent > n)
    throw InputError("command line", "--robots-per-agent", fmt::format("{}: must be 1..{}", per_agent, n));
  const std::uint64_t seed = o.seed.value_or(s.robots.seed);
  const fs::path dir = out_dir(o.out, s.name);
  const fs::path logs = dir / "logs";
  fs::create_directories(logs);

  const std::string bin = launch::own_folder();
  int index = 0;  // mixed: processes alternate vendors
  auto vendor = [&] { return o.dds != "mixed" ? o.dds : (index++ % 2 ? "cyclonedds" : "fastdds"); };
  auto common = [&](const std::string& program) {
    return std::vector<std::string>{bin + "/" + program, "--scenario", o.scenario, "--seed", std::to_string(seed),
                                    "--method", o.method, "--domain", std::to_string(o.domain), "--dds", vendor()};
  };
  std::vector<launch::ProcessSpec> procs;
  auto coordinator = common("coordinator");
  coordinator.insert(coordinator.end(), {"--out", dir.string()});
  procs.push_back({"coordinator", coordinator, true, ""});
  const int groups = o.method == "whole" ? 1 : static_cast<int>(s.patterns.size());
  for (int g = 0; g < groups; ++g) {
    auto args = common("group_agent");
    args.insert(args.end(), {"--group", std::to_string(g)});
    const std::string name = fmt::format("group_agent {}", g);
    procs.push_back({name, args, false, (logs / fmt::format("group_agent_{}.log", g)).string()});
  }
  int agents = 0;
  for (int first = 0; first < n; first += per_agent, ++agents) {
    const int last = std::min(n, first + per_agent) - 1;
    auto args = common("robot_agent");
    args.insert(args.end(), {"--robots", fmt::format("{}-{}", first, last), "--agent", std::to_string(agents)});
    procs.push_back({fmt::format("robot_agent {} (robots {}-{})", agents, first, last), args, false,
                     (logs / fmt::format("robot_agent_{}.log", agents)).string()});
  }
  fmt::print("{}: starting {} processes on this host (1 coordinator, {} group agent(s), {} robot agent(s)), DDS {}, "
             "domain {}, clock {}\n",
             s.name, procs.size(), groups, agents, o.dds, o.domain, o.clock);
  std::fflush(stdout);
  launch::LaunchOptions lo;
  lo.verbose = o.verbose;
  const launch::LaunchResult r = launch::run_processes(procs, lo);
  for (const auto& p : r.problems) fmt::print(stderr, "run: {}\n", p);
  if (!r.problems.empty()) fmt::print(stderr, "run: the logs of every process are in {}\n", logs.string());
  return r.exit_code;
}

}  // namespace swarmform::cli
