// A launch plan: which processes of a run go on which host (deploy/README.md has the format).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace swarmform::launch {

struct HostPlan {
  std::string name;
  std::string address;  // on the swarm network
  std::string netns;    // run its processes in this network namespace (tests); empty: none
  bool coordinator = false;
  std::vector<int> groups;  // one group agent each
  std::vector<int> robots;  // hosted by robot agents of robots_per_agent robots each
  int robots_per_agent = 1;
};

struct LaunchPlan {
  std::string file;
  std::string scenario;  // resolved against the plan's folder
  std::optional<std::uint64_t> seed;
  std::string method = "grouped";
  std::string dds =
      "cyclonedds";  // fastdds, cyclonedds or mixed (the fastest here: docs/results.md)
  std::string clock = "lockstep";  // or realtime
  int domain = 0;
  std::vector<HostPlan> hosts;
};

// Reads and checks a plan against its scenario: one coordinator, every group and every
// robot exactly once, addresses that are IPv4 and distinct. InputError names the field.
LaunchPlan load_plan(const std::string& path);

}  // namespace swarmform::launch
