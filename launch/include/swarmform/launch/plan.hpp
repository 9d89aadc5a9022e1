// A launch plan: which processes of a run go on which host (deploy/README.md has the format).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarmform/run_spec.hpp"
#include "swarmform/scenario.hpp"

namespace swarmform::launch {

struct HostPlan {
  std::string name;
  std::string address;  // on the swarm network
  std::string netns;    // run its processes in this network namespace (tests); empty: none
  bool coordinator = false;
  std::vector<int> groups;  // hosted by group agents of groups_per_agent groups each
  std::vector<int> robots;  // hosted by robot agents of robots_per_agent robots each
  int robots_per_agent = 1;
  int groups_per_agent = 1;
  int threads = 1;  // of each group and robot agent on the host
};

struct LaunchPlan {
  std::string file;
  std::string scenario_file;  // resolved against the plan's folder
  Scenario scenario;          // loaded and validated once, here
  std::optional<std::uint64_t> seed;
  int trajectory_every = 0;    // 0: by size (core/sim.hpp)
  Twins twins = Twins::kAuto;  // every process's --twins
  RunSpec spec;  // method, clock, dds (default cyclonedds, the fastest here: docs/results.md)
  std::vector<HostPlan> hosts;
  // DDS-Security key set (`swarmform keys --plan`), resolved against the plan's folder; "":
  // unsecured. Each host needs only its own processes' identities in it.
  std::string security;
};

// Reads and checks a plan against its scenario: one coordinator, every group and every
// robot exactly once, addresses that are IPv4 and distinct. InputError names the file, the
// field and the line.
LaunchPlan load_plan(const std::string& path);

}  // namespace swarmform::launch
