// What both backends' buses share: which topic each message goes to, the topics a role
// opens, one command topic per group, and the inbox. A backend supplies its topic type
// (a template over the message, with open(read, write), writes() and write(message)) and
// how to make one.
#pragma once

#include <fmt/format.h>

#include <functional>
#include <map>
#include <memory>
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
SWARMFORM_TOPIC_OF(Heartbeat, kHeartbeatTopic, kBeatQos, kHeartbeat)
#undef SWARMFORM_TOPIC_OF

template <template <class> class TopicT>
class TopicBus : public DdsBus {
 public:
  using DdsBus::DdsBus;

  void publish(const agents::Message& m) override {
    if (const auto* h = std::get_if<agents::Heartbeat>(&m);
        h && h->role == agents::Role::kCoordinator)
      return pulse_->write(*h);
    if (const auto* c = std::get_if<agents::Command>(&m)) {
      auto& topic = command_topic(c->group);
      if (!topic.writes()) {
        if (role_)
          throw std::logic_error(
              fmt::format("this process does not write the commands of group {}", c->group));
        topic.open(false, true);
      }
      return topic.write(*c);
    }
    std::visit(
        [&](const auto& msg) {
          using M = std::decay_t<decltype(msg)>;
          if constexpr (!std::is_same_v<M, agents::Command>)
            std::get<std::unique_ptr<TopicT<M>>>(topics_)->write(msg);
        },
        m);
  }
  std::vector<agents::Message> receive() override {
    auto messages = inbox_.take();
    follow_my_groups(messages);
    return messages;
  }
  bool wait(std::chrono::milliseconds timeout) override { return inbox_.wait(timeout); }
  void follow_group(int group) override { command_topic(group).open(true, false); }

 protected:
  // `make(std::type_identity<M>{}, name)` makes the backend's topic for message M. Opens the
  // endpoints of the role's topics, and the writer of a group agent's command topic.
  template <class Make>
  void open_topics(const BusOptions& o, Make make) {
    std::apply(
        [&](auto&... t) {
          auto one = [&](auto& topic) {
            using M = typename std::decay_t<decltype(topic)>::element_type::Message;
            topic = make(std::type_identity<M>{}, TopicOf<M>::name);
            topic->open(reads(o.role, TopicOf<M>::topic), writes(o.role, TopicOf<M>::topic));
          };
          (one(t), ...);
        },
        topics_);
    pulse_ = make(std::type_identity<agents::Heartbeat>{}, kPulseTopic);
    pulse_->open(reads(o.role, Topic::kPulse), writes(o.role, Topic::kPulse));
    make_command_ = [make](const std::string& name) {
      return make(std::type_identity<agents::Command>{}, name);
    };
    if (o.role == agents::Role::kGroupAgent) command_topic(o.group).open(false, true);
  }
  // Endpoints go before the participant: the backend's destructor deletes the participant,
  // which deletes the endpoints, and only then are these objects destroyed.
  Inbox inbox_;

 private:
  TopicT<agents::Command>& command_topic(int group) {
    auto& t = commands_[group];
    if (!t) t = make_command_(command_topic_name(group));
    return *t;
  }
  std::tuple<std::unique_ptr<TopicT<agents::Config>>, std::unique_ptr<TopicT<agents::Hello>>,
             std::unique_ptr<TopicT<agents::GroupingMsg>>, std::unique_ptr<TopicT<agents::PlanMsg>>,
             std::unique_ptr<TopicT<agents::Control>>, std::unique_ptr<TopicT<agents::States>>,
             std::unique_ptr<TopicT<agents::Heartbeat>>>
      topics_;
  std::unique_ptr<TopicT<agents::Heartbeat>> pulse_;
  std::map<int, std::unique_ptr<TopicT<agents::Command>>> commands_;  // by group
  std::function<std::unique_ptr<TopicT<agents::Command>>(const std::string&)> make_command_;
};

}  // namespace swarmform::transport
