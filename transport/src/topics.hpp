// Topic names and QoS, the same for both vendors (idl/README.md is the table).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include "swarmform/agents/messages.hpp"

namespace swarmform::transport {

// The wire carries the run's choices as integers (idl/swarm.idl): one mapping for both
// vendors. A value this build does not know is a malformed sample.
template <class E>
int enum_to_wire(E value) {
  return static_cast<int>(value);
}
template <class E>
E enum_from_wire(int value, const char* field) {
  if (const auto e = enum_from_int<E>(value)) return *e;
  throw std::runtime_error(std::string("malformed RunConfig: ") + field + " " +
                           std::to_string(value));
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
inline constexpr const char* kStatesTopic = "swarmform_states";
inline constexpr const char* kHeartbeatTopic = "swarmform_heartbeat";
inline constexpr const char* kPulseTopic = "swarmform_pulse";  // the coordinator's heartbeat

// Every topic is reliable. All but the heartbeat are transient-local, so a reader matched
// after a write (discovery is not instant) still gets it; a lock-step writer is never more
// than a step or two ahead, so `depth` samples per key is plenty.
struct TopicQos {
  bool transient_local = true;
  int depth = 1;
};
inline constexpr TopicQos kOnceQos{true, 1};   // config, hello, grouping, plan
inline constexpr TopicQos kStepQos{true, 64};  // control, command, states
inline constexpr TopicQos kBeatQos{false, 1};  // heartbeat
inline constexpr int kMaxInstances = 4096;     // Fast DDS's default of 10 drops the 11th key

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
  kHeartbeat,
  kPulse
};
inline bool reads(const std::optional<agents::Role>& role, Topic t) {
  using agents::Role;
  if (!role) return true;
  switch (*role) {
    case Role::kCoordinator:
      return t == Topic::kHello || t == Topic::kPlan || t == Topic::kStates ||
             t == Topic::kHeartbeat;
    case Role::kGroupAgent:
      return t == Topic::kConfig || t == Topic::kGrouping || t == Topic::kStates ||
             t == Topic::kControl || t == Topic::kPulse;
    case Role::kRobotAgent:  // and the commands of its robots' groups, once it knows them
      return t == Topic::kConfig || t == Topic::kGrouping || t == Topic::kControl ||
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
             t == Topic::kPulse;
    case Role::kGroupAgent:
      return t == Topic::kPlan || t == Topic::kHeartbeat;  // and its group's commands
    case Role::kRobotAgent:
      return t == Topic::kHello || t == Topic::kStates || t == Topic::kHeartbeat;
  }
  return true;
}

}  // namespace swarmform::transport
