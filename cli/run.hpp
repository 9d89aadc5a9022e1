// `swarmform run`: the distributed system on this host, every role its own process.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

namespace swarmform::cli {

struct RunOptions {
  std::string scenario;
  std::optional<std::uint64_t> seed;
  std::string method = "grouped";
  std::string dds =
      "cyclonedds";  // fastdds, cyclonedds or mixed (the fastest here: docs/results.md)
  std::optional<int> robots_per_agent;
  std::string clock = "lockstep";
  int domain = 0;
  std::string out;
  bool verbose = false;
};

void add_run_options(CLI::App* cmd, RunOptions& o);
int run_distributed(const RunOptions& o);

// `swarmform launch PLAN`: the processes of a launch plan (deploy/README.md), all of them or
// those of one host.
struct LaunchOptions {
  std::string plan;
  std::string host;  // empty: every host, each in its netns if it names one
  std::string out;
  bool verbose = false;
};
void add_launch_options(CLI::App* cmd, LaunchOptions& o);
int run_launch_plan(const LaunchOptions& o);

}  // namespace swarmform::cli
