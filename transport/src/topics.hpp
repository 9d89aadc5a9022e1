// Topic names and QoS, the same for both vendors (idl/README.md is the table).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "swarmform/agents/messages.hpp"
#include "swarmform/run_spec.hpp"

namespace swarmform::transport {

// The wire carries the run's choices as integers (idl/swarm.idl): one mapping for both
// vendors. A value this build does not know never throws (this runs in DDS's listener): the
// Config says so, and the Config check fails the run as bad input.
template <class E>
int enum_to_wire(E value) {
  return static_cast<int>(value);
}
inline agents::Config config_from_wire(std::string name, std::string yaml, std::uint64_t seed,
                                       int method, int clock) {
  agents::Config c{std::move(name), std::move(yaml), seed, Method::kGrouped, Clock::kLockstep, ""};
  if (const auto m = enum_from_int<Method>(method))
    c.method = *m;
  else
    c.unknown = "method " + std::to_string(method);
  if (const auto k = enum_from_int<Clock>(clock))
    c.clock = *k;
  else
    c.unknown += (c.unknown.empty() ? "clock " : ", clock ") + std::to_string(clock);
  return c;
}

inline constexpr const char* kConfigTopic = "swarmform_config";
inline constexpr const char* kHelloTopic = "swarmform_hello";
inline constexpr const char* kGroupingTopic = "swarmform_grouping";
inline constexpr const char* kPlanTopic = "swarmform_plan";
inline constexpr const char* kControlTopic = "swarmform_control";
inline constexpr const char* kCommandTopic = "swarmform_command";  // + "_<group>"
inline std::string command_topic_name(int group) {
  return std::string(kCommandTopic) + "_" + std::to_string(group);
}
// A group agent's commands to one robot agent (lock step, agents/messages.hpp Command).
inline std::string command_topic_name(int host, int agent) {
  return command_topic_name(host) + "_" + std::to_string(agent);
}
inline constexpr const char* kStatesTopic = "swarmform_states";  // unrouted: tools only
inline std::string group_states_topic_name(int group) {
  return std::string(kStatesTopic) + "_" + std::to_string(group);
}
inline std::string cell_topic_name(int cell) { return "swarmform_cell_" + std::to_string(cell); }
inline constexpr const char* kVerdictTopic = "swarmform_verdict";
inline constexpr const char* kHeartbeatTopic = "swarmform_heartbeat";
inline constexpr const char* kPulseTopic = "swarmform_pulse";  // the coordinator's heartbeat

// Every topic is reliable and transient-local, so a reader matched after a write (discovery
// is not instant) still gets it; a lock-step writer is never more than a step or two ahead, so
// `depth` samples per key is plenty. The heartbeats keep their last beat per process: a
// process that joins late (a watcher) learns at once who is there, even in a run shorter than
// a heartbeat period.
struct TopicQos {
  bool transient_local = true;
  int depth = 1;
};
inline constexpr TopicQos kOnceQos{true, 1};   // config, hello, grouping, plan
inline constexpr TopicQos kStepQos{true, 64};  // control, command, states, cells, verdict
inline constexpr TopicQos kBeatQos{true, 1};   // heartbeat, pulse
inline constexpr int kMaxInstances = 4096;     // Fast DDS's default of 10 drops the 11th key
// How a topic's endpoints deliver. kReliable: as above. kLatest: a watcher's reader, best
// effort and volatile, one sample per key (behind, it skips, not lags). kTwin: the best-effort
// copy of a step topic (below), writer and reader best effort and volatile, kStepQos's depth.
enum class Delivery { kReliable, kLatest, kTwin };

// Twins (docs/dds-notes.md 9c). A lock step waits for every sample, and a lost datagram of a
// reliable writer is repeated only after a heartbeat, an ACKNACK and the repair, each of which
// may be lost too. Off loopback each small step sample (a copy of a large one costs more than
// its repair) is therefore also written, best effort, to the twin topic "<name>_twin"; a
// reader reads both and the agents count each (step, sender) once (agents/agent.hpp
// SeenOnce), so one of the two copies is enough. Loopback loses nothing, and secured runs keep to
// the topics their permissions name.
inline constexpr const char* kTwinSuffix = "_twin";
inline constexpr std::size_t kTwinMaxBytes = 4096;  // payload bytes
inline bool twins_on(const NetworkSpec& n, bool secured) {
  if (secured || n.twins == Twins::kOff) return false;
  return n.twins == Twins::kOn || !n.address.starts_with("127.");
}
// Socket buffers: a step's samples arrive in bursts that overflow the OS default of 208 KiB
// at scale (loopback drops are retransmitted, late). The kernel caps it at rmem_max/wmem_max.
inline constexpr std::uint32_t kSocketBufferBytes = 4u << 20;

// Who reads and writes what. A process has endpoints only for these: every reader costs
// discovery, and every sample a CPU wake-up in every process that reads it.
enum class Topic {
  kConfig,
  kHello,
  kGrouping,
  kPlan,
  kControl,
  kCommand,
  kStates,
  kVerdict,
  kHeartbeat,
  kPulse
};
inline bool reads(const std::optional<agents::Role>& role, Topic t) {
  using agents::Role;
  if (!role) return true;
  switch (*role) {
    case Role::kCoordinator:  // and every group's states
      return t == Topic::kHello || t == Topic::kPlan || t == Topic::kHeartbeat;
    case Role::kGroupAgent:  // and its group's states
      return t == Topic::kConfig || t == Topic::kGrouping || t == Topic::kControl ||
             t == Topic::kPulse;
    case Role::kRobotAgent:  // and its groups' commands and the cells near its robots
      return t == Topic::kConfig || t == Topic::kGrouping || t == Topic::kControl ||
             t == Topic::kVerdict || t == Topic::kPulse;
    case Role::kWatcher:  // and every group's states; these and the verdict best effort
      return t == Topic::kConfig || t == Topic::kHello || t == Topic::kGrouping ||
             t == Topic::kControl || t == Topic::kVerdict || t == Topic::kHeartbeat ||
             t == Topic::kPulse;
  }
  return true;
}
inline bool writes(const std::optional<agents::Role>& role, Topic t) {
  using agents::Role;
  if (!role) return true;
  switch (*role) {
    case Role::kCoordinator:
      return t == Topic::kConfig || t == Topic::kGrouping || t == Topic::kControl ||
             t == Topic::kVerdict || t == Topic::kPulse;
    case Role::kGroupAgent:
      return t == Topic::kPlan || t == Topic::kHeartbeat;  // and its group's commands
    case Role::kRobotAgent:  // and its groups' states and the cells of its robots
      return t == Topic::kHello || t == Topic::kHeartbeat;
    case Role::kWatcher:
      return false;
  }
  return true;
}

}  // namespace swarmform::transport
