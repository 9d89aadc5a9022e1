// `swarmform run` and `swarmform launch`: the distributed system's processes, started from
// this program's folder. Neither opens a DDS participant, and this program links no DDS.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "swarmform/launch/plan.hpp"
#include "swarmform/node/options.hpp"
#include "swarmform/run_spec.hpp"
#include "swarmform/transport/keystore.hpp"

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
  bool secure = false;   // DDS-Security with a fresh key set in <out>/keys
  std::string security;  // DDS-Security with this key set (`swarmform keys`)
  // The live view beside the run (docs/watch.md): its port (0: 8480 if free, else any) and
  // how long it shows the end before `run` returns.
  bool watch = false;
  int watch_port = 0;
  double watch_linger_s = 10;
};
void add_run_options(CLI::App* cmd, RunOptions& o);

// `swarmform watch`: the watcher program (watcher/) with these options, in this process's place.
int exec_watcher(const node::WatchArgs& args);

// --trajectory-every K (sim and run): keep every K-th step in trajectory.csv; default by size.
void add_trajectory_option(CLI::App* cmd, int& every);
// `every` if it is 0 or more, else an InputError naming the option.
int checked_trajectory_every(int every);
int run_distributed(const RunOptions& o);
// The identities of the processes `swarmform run` would start (for `swarmform keys`).
std::vector<transport::IdentitySpec> run_identities(const RunOptions& o);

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
// The identities of every process of a plan, on every host.
std::vector<transport::IdentitySpec> plan_identities(const launch::LaunchPlan& plan);

// `swarmform keys DIR`: a DDS-Security key set for a plan's or a run's processes.
struct KeysOptions {
  std::string dir;
  std::string plan;
  RunOptions run;  // --scenario and the layout options of `run`
  int days = 3650;
  bool new_ca = false;
};
void add_keys_options(CLI::App* cmd, KeysOptions& o);
int make_keys(const KeysOptions& o);

}  // namespace swarmform::cli
