// One process of a distributed run: feeds an agent from its bus, says it is alive, and
// watches that the others are. Shared by the executables in coordinator/, group_agent/ and
// robot_agent/; it knows the Bus interface only, not DDS.
#pragma once

#include <atomic>
#include <chrono>
#include <optional>
#include <string>

#include "swarmform/agents/agent.hpp"
#include "swarmform/agents/bus.hpp"

namespace swarmform::node {

struct NodeOptions {
  agents::Role role = agents::Role::kCoordinator;
  int id = 0;
  std::string host;  // said in every heartbeat (the live view's process table)
  std::chrono::milliseconds heartbeat_period{500};
  // A peer heard before and silent this long is lost: killed, stopped or cut off.
  std::chrono::milliseconds lost_after{2000};
  // The run must have started (every robot's Hello at the coordinator) by then.
  std::chrono::milliseconds start_timeout{30000};
  // A run whose pacing step (Agent::pacing_step) stays the same this long is stuck (a lost
  // sample, a peer that only pretends to be alive) and fails.
  std::chrono::milliseconds stuck_after{15000};
  // Group and robot agents: the run this process was started for. A coordinator's Config
  // that differs fails the run as bad input (exit code 2).
  std::optional<agents::Config> expected_config;
  // Print the agent's progress line about once a second on stderr.
  bool show_progress = false;
  // Set by a signal handler: end now, as a failure.
  const std::atomic<bool>* interrupted = nullptr;
};

struct NodeResult {
  bool ok = false;
  std::string failure;     // why not, for the log: "robot agent 3 lost: silent for 2.0 s"
  bool bad_input = false;  // the failure is a configuration mistake (exit code 2)
};

// Runs until the agent is done, the run is stopped, or something fails. A coordinator that
// fails tells everyone to stop, with the reason.
NodeResult run_node(agents::Agent& agent, agents::Bus& bus, const NodeOptions& options);

}  // namespace swarmform::node
