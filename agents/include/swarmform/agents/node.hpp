// One process of a distributed run: feeds an agent from its bus, says it is alive, and
// watches that the others are. Shared by the executables in coordinator/, group_agent/ and
// robot_agent/; it knows the Bus interface only, not DDS.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <string>

#include "swarmform/agents/agents.hpp"

namespace swarmform::agents {

std::string role_name(Role role);

struct NodeOptions {
  Role role = Role::kCoordinator;
  int id = 0;
  std::chrono::milliseconds heartbeat_period{500};
  // A peer heard before and silent this long is lost: killed, stopped or cut off.
  std::chrono::milliseconds lost_after{2000};
  // The run must have started (every robot present, every group planned) by then.
  std::chrono::milliseconds start_timeout{30000};
  // The coordinator's: what the run still waits for, and whether it has started.
  std::function<std::string()> waiting_for;
  std::function<bool()> started;
  // The coordinator's step under way; a run whose step stays the same this long is stuck
  // (a lost sample, a peer that only pretends to be alive) and fails.
  std::function<int()> step;
  std::chrono::milliseconds stuck_after{15000};
  // Group and robot agents: "" if the coordinator's Config is what this process runs, else
  // why not (the run then fails with bad_input).
  std::function<std::string(const Config&)> check_config;
  // Called about every `heartbeat_period`, e.g. for progress output.
  std::function<void()> tick;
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
NodeResult run_node(Agent& agent, Bus& bus, const NodeOptions& options);

}  // namespace swarmform::agents
