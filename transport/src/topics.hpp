// Topic names and QoS, the same for both vendors (idl/README.md is the table).
#pragma once

namespace swarmform::transport {

inline constexpr const char* kConfigTopic = "swarmform_config";
inline constexpr const char* kHelloTopic = "swarmform_hello";
inline constexpr const char* kGroupingTopic = "swarmform_grouping";
inline constexpr const char* kPlanTopic = "swarmform_plan";
inline constexpr const char* kControlTopic = "swarmform_control";
inline constexpr const char* kCommandTopic = "swarmform_command";
inline constexpr const char* kStatesTopic = "swarmform_states";
inline constexpr const char* kHeartbeatTopic = "swarmform_heartbeat";

// Every topic is reliable. All but the heartbeat are transient-local, so a reader matched
// after a write (discovery is not instant) still gets it; a lock-step writer is never more
// than a step or two ahead, so `depth` samples per key is plenty.
struct TopicQos {
  bool transient_local = true;
  int depth = 1;
};
inline constexpr TopicQos kOnceQos{true, 1};     // config, hello, grouping, plan
inline constexpr TopicQos kStepQos{true, 64};    // control, command, states
inline constexpr TopicQos kBeatQos{false, 1};    // heartbeat
inline constexpr int kMaxInstances = 4096;       // Fast DDS's default of 10 drops the 11th key

}  // namespace swarmform::transport
