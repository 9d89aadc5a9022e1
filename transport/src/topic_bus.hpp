// What both backends' buses share: which topic each message goes to, the topics a role
// opens, the command topics (one per group, one per group agent and robot agent), and the
// inbox. A backend supplies its topic type
// (a template over the message, with open(read, write), writes() and write(message)) and
// how to make one.
#pragma once

#include <fmt/format.h>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>

#include "inbox.hpp"
#include "swarmform/transport/dds_bus.hpp"
#include "topics.hpp"

namespace swarmform::transport {

// The name, role-table entry and QoS of each message's topic, the same for both vendors.
template <class Msg>
struct TopicOf;
#define SWARMFORM_TOPIC_OF(MSG, NAME, QOS, TOPIC) \
  template <>                                     \
  struct TopicOf<agents::MSG> {                   \
    static constexpr const char* name = NAME;     \
    static constexpr TopicQos qos = QOS;          \
    static constexpr Topic topic = Topic::TOPIC;  \
  };
SWARMFORM_TOPIC_OF(Config, kConfigTopic, kOnceQos, kConfig)
SWARMFORM_TOPIC_OF(Hello, kHelloTopic, kOnceQos, kHello)
SWARMFORM_TOPIC_OF(GroupingMsg, kGroupingTopic, kOnceQos, kGrouping)
SWARMFORM_TOPIC_OF(PlanMsg, kPlanTopic, kOnceQos, kPlan)
SWARMFORM_TOPIC_OF(Control, kControlTopic, kStepQos, kControl)
SWARMFORM_TOPIC_OF(Command, kCommandTopic, kStepQos, kCommand)
SWARMFORM_TOPIC_OF(States, kStatesTopic, kStepQos, kStates)
SWARMFORM_TOPIC_OF(Verdict, kVerdictTopic, kStepQos, kVerdict)
SWARMFORM_TOPIC_OF(Heartbeat, kHeartbeatTopic, kBeatQos, kHeartbeat)
#undef SWARMFORM_TOPIC_OF

template <template <class> class TopicT>
class TopicBus : public DdsBus {
 public:
  using DdsBus::DdsBus;

  void publish(const agents::Message& m) override {
    const std::size_t bytes = agents::payload_bytes(m);
    if (!std::holds_alternative<agents::Interest>(m)) count_written(bytes);
    if (const auto* h = std::get_if<agents::Heartbeat>(&m);
        h && h->role == agents::Role::kCoordinator)
      return pulse_ ? pulse_->write(*h)
                    : throw std::logic_error("this process may not write the coordinator's pulse");
    if (const auto* c = std::get_if<agents::Command>(&m)) {
      if (c->agent >= 0)
        return write_step(direct_commands_, twin_direct_commands_, path_key(c->host, c->agent),
                          command_topic_name(c->host, c->agent), *c, bytes,
                          agents::Role::kGroupAgent);
      return write_step(commands_, twin_commands_, c->group, command_topic_name(c->group), *c,
                        bytes, std::nullopt);
    }
    if (const auto* s = std::get_if<agents::States>(&m)) {
      if (s->group >= 0)
        return write_step(group_states_, twin_group_states_, s->group,
                          group_states_topic_name(s->group), *s, bytes, agents::Role::kRobotAgent);
      if (s->cell >= 0)
        return write_step(cells_, twin_cells_, s->cell, cell_topic_name(s->cell), *s, bytes,
                          agents::Role::kRobotAgent);
    }
    if (const auto* i = std::get_if<agents::Interest>(&m)) {  // never sent: open the readers
      for (int cell : i->cells)
        attempt([&] { read_step(cells_, twin_cells_, cell, cell_topic_name(cell)); });
      for (int host : i->hosts)
        attempt([&] {
          read_step(direct_commands_, twin_direct_commands_, path_key(host, i->agent),
                    command_topic_name(host, i->agent));
        });
      return;
    }
    std::visit(
        [&](const auto& msg) {
          using M = std::decay_t<decltype(msg)>;
          if constexpr (!std::is_same_v<M, agents::Command> &&
                        !std::is_same_v<M, agents::Interest>) {
            auto& t = std::get<std::unique_ptr<TopicT<M>>>(topics_);
            if (!t)
              throw std::logic_error(
                  fmt::format("this process's role does not write {}", TopicOf<M>::name));
            t->write(msg);
          }
        },
        m);
    if (const auto* v = std::get_if<agents::Verdict>(&m); v && verdict_twin_)
      to_twin(*verdict_twin_, *v, bytes);
  }
  std::vector<agents::Message> receive() override {
    auto messages = inbox_.take();
    count_read(messages);
    follow_my_groups(messages);
    return messages;
  }
  bool wait(std::chrono::milliseconds timeout) override { return inbox_.wait(timeout); }
  void follow_group(int group) override {
    if (role_ == agents::Role::kWatcher)  // best effort: a slow watcher drops, never delays
      return attempt([&] {
        topic(group_states_, group, group_states_topic_name(group))
            .open(true, false, Delivery::kLatest);
      });
    attempt([&] { read_step(commands_, twin_commands_, group, command_topic_name(group)); });
    if (!role_)
      attempt(
          [&] { topic(group_states_, group, group_states_topic_name(group)).open(true, false); });
  }

 protected:
  // `make(std::type_identity<M>{}, name)` makes the backend's topic for message M. Opens the
  // endpoints of the role's topics, and the writer of a group agent's command topic. A topic
  // the role neither reads nor writes is not made: under DDS-Security its permissions do
  // not grant it.
  template <class Make>
  void open_topics(const BusOptions& o, Make make) {
    twins_ = o.role && *o.role != agents::Role::kWatcher && twins_on(o.network, o.security.on());
    std::apply(
        [&](auto&... t) {
          auto one = [&](auto& topic) {
            using M = typename std::decay_t<decltype(topic)>::element_type::Message;
            const bool read = reads(o.role, TopicOf<M>::topic),
                       write = writes(o.role, TopicOf<M>::topic);
            if (!read && !write) return;
            attempt([&] {
              auto made = make(std::type_identity<M>{}, TopicOf<M>::name);
              topic = std::move(made);
              // A watcher's verdict reader is best effort, as its states readers.
              topic->open(read, write,
                          o.role == agents::Role::kWatcher && TopicOf<M>::topic == Topic::kVerdict
                              ? Delivery::kLatest
                              : Delivery::kReliable);
              if constexpr (std::is_same_v<M, agents::Verdict>)
                if (twins_) {
                  verdict_twin_ =
                      make(std::type_identity<M>{}, std::string(TopicOf<M>::name) + kTwinSuffix);
                  verdict_twin_->open(read, write, Delivery::kTwin);
                }
            });
          };
          (one(t), ...);
        },
        topics_);
    attempt([&] {
      pulse_ = make(std::type_identity<agents::Heartbeat>{}, kPulseTopic);
      pulse_->open(reads(o.role, Topic::kPulse), writes(o.role, Topic::kPulse));
    });
    make_command_ = [make](const std::string& name) {
      return make(std::type_identity<agents::Command>{}, name);
    };
    make_states_ = [make](const std::string& name) {
      return make(std::type_identity<agents::States>{}, name);
    };
    if (o.role == agents::Role::kCoordinator || o.role == agents::Role::kWatcher)
      for (int g = 0; g < o.groups; ++g)
        attempt([&] {
          if (o.role == agents::Role::kWatcher)
            topic(group_states_, g, group_states_topic_name(g))
                .open(true, false, Delivery::kLatest);
          else
            read_step(group_states_, twin_group_states_, g, group_states_topic_name(g));
        });
    if (o.role == agents::Role::kGroupAgent)
      for (int g : o.hosted) {
        topic(commands_, g, command_topic_name(g)).open(false, true);
        read_step(group_states_, twin_group_states_, g, group_states_topic_name(g));
      }
  }
  // Endpoints go before the participant: the backend's destructor deletes the participant,
  // which deletes the endpoints, and only then are these objects destroyed.
  Inbox inbox_;

 private:
  template <class M>
  using TopicMap = std::map<std::int64_t, std::unique_ptr<TopicT<M>>>;
  // A group agent's path to a robot agent, as a key of direct_commands_.
  static std::int64_t path_key(int host, int agent) {
    return (static_cast<std::int64_t>(host) << 32) | static_cast<std::uint32_t>(agent);
  }
  // The topic of a group's commands, a group's states or a cell, made when first needed.
  template <class M>
  TopicT<M>& topic(TopicMap<M>& map, std::int64_t key, const std::string& name) {
    auto& t = map[key];
    if (!t) {
      if constexpr (std::is_same_v<M, agents::Command>)
        t = make_command_(name);
      else
        t = make_states_(name);
    }
    return *t;
  }
  // The same, with a writer, which `opener` (the role that makes such writers as it needs
  // them: a robot agent its groups' states and its cells, a group agent its commands to robot
  // agents) or a process with no role (tests, tools) opens on first use; a group agent's own
  // groups' command writers (no opener) are opened with the bus.
  template <class M>
  TopicT<M>& writable(TopicMap<M>& map, std::int64_t key, const std::string& name,
                      std::optional<agents::Role> opener) {
    auto& t = topic(map, key, name);
    if (!t.writes()) {
      if (role_ && role_ != opener)
        throw std::logic_error(fmt::format("this process does not write {}", name));
      t.open(false, true);
    }
    return t;
  }
  // A step sample: to its topic and, with twins on and if it fits a datagram, to its twin.
  template <class M>
  void write_step(TopicMap<M>& map, TopicMap<M>& twins, std::int64_t key, const std::string& name,
                  const M& msg, std::size_t bytes, std::optional<agents::Role> opener) {
    writable(map, key, name, opener).write(msg);
    if (!twins_ || bytes > kTwinMaxBytes) return;
    auto& twin = topic(twins, key, name + kTwinSuffix);
    if (!twin.writes()) twin.open(false, true, Delivery::kTwin);
    to_twin(twin, msg, bytes);
  }
  // The best-effort copy, if the sample is small enough to be worth one (topics.hpp).
  template <class M>
  void to_twin(TopicT<M>& twin, const M& msg, std::size_t bytes) {
    if (bytes > kTwinMaxBytes) return;
    twin.write(msg);
    count_written(bytes);
  }
  // A step topic's reader and, with twins on, its twin's.
  template <class M>
  void read_step(TopicMap<M>& map, TopicMap<M>& twins, std::int64_t key, const std::string& name) {
    topic(map, key, name).open(true, false);
    if (twins_) topic(twins, key, name + kTwinSuffix).open(true, false, Delivery::kTwin);
  }
  std::tuple<std::unique_ptr<TopicT<agents::Config>>, std::unique_ptr<TopicT<agents::Hello>>,
             std::unique_ptr<TopicT<agents::GroupingMsg>>, std::unique_ptr<TopicT<agents::PlanMsg>>,
             std::unique_ptr<TopicT<agents::Control>>, std::unique_ptr<TopicT<agents::States>>,
             std::unique_ptr<TopicT<agents::Verdict>>, std::unique_ptr<TopicT<agents::Heartbeat>>>
      topics_;
  std::unique_ptr<TopicT<agents::Heartbeat>> pulse_;
  TopicMap<agents::Command> commands_;         // by group
  TopicMap<agents::Command> direct_commands_;  // by path_key: a group agent's to a robot agent
  TopicMap<agents::States> group_states_;      // by group
  TopicMap<agents::States> cells_;             // by cell
  // Their twins and the verdict's, when twins_ (topics.hpp).
  bool twins_ = false;
  TopicMap<agents::Command> twin_commands_, twin_direct_commands_;
  TopicMap<agents::States> twin_group_states_, twin_cells_;
  std::unique_ptr<TopicT<agents::Verdict>> verdict_twin_;
  std::function<std::unique_ptr<TopicT<agents::Command>>(const std::string&)> make_command_;
  std::function<std::unique_ptr<TopicT<agents::States>>(const std::string&)> make_states_;
};

}  // namespace swarmform::transport
