// `swarmform run` and `swarmform launch`: the distributed system's processes, started from
// this program's folder. Neither opens a DDS participant, and this program links no DDS.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "swarmform/run_spec.hpp"

namespace swarmform::cli {

// `swarmform run SCENARIO`: every role its own process on this host, over loopback.
struct RunOptions {
  std::string scenario;
  std::optional<std::uint64_t> seed;
  RunSpec spec;  // method, clock, dds (Cyclone DDS: the fastest here, docs/results.md), domain
  std::optional<int> robots_per_agent;
  std::optional<int> groups_per_agent;
  int trajectory_every = 0;
  std::string out;
  bool verbose = false;
};
void add_run_options(CLI::App* cmd, RunOptions& o);

// --trajectory-every K (sim and run): keep every K-th step in trajectory.csv; default by size.
void add_trajectory_option(CLI::App* cmd, int& every);
// `every` if it is 0 or more, else an InputError naming the option.
int checked_trajectory_every(int every);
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
