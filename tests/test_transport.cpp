// The DDS bus carries every message intact, between and across vendors, and never back to
// its sender. Each test has its own domain id (see tests/domains.hpp) so tests run in parallel.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "domains.hpp"
#include "swarmform/transport/dds_bus.hpp"

namespace swarmform::transport {
namespace {

using namespace std::chrono_literals;
namespace a = agents;

// Every message type with every field set to something recognisable.
std::vector<a::Message> samples() {
  a::Control c;
  c.step = 7;
  c.stop = true;
  c.failure = "robot agent 2 lost";
  return {
      a::Config{"zzu", "name: zzu\n", 42ull << 33, Method::kWhole, Clock::kRealtime, ""},
      a::Hello{3, {5, 6}, {{1.5, -2}, {3, 4.25}}},
      a::GroupingMsg{{0, 1, 1},
                     {{0, 0}, {1, 1}, {2, 2}},
                     {{3, 3}, {4, 4}, {5, 5}},
                     1765800000123456789,
                     {4, 4, 7}},
      a::PlanMsg{1, {1, 2}, {{7, 8}, {9, 10}}}, c, a::Command{9, 2, {4, 0, 2}, 1, -1, {}},
      // A group agent's command to one robot agent: its own topic.
      a::Command{10, 5, {1, 3, 0}, 5, 7, {5, 6}},
      // The three copies of a robot agent's states: the coordinator's, group 2's, cell 3's.
      a::States{11,
                3,
                {5, 6},
                {MovingDisk{{1, 2}, {3, 4}}, MovingDisk{{-1, -2}, {1e-300, 0.1}}},
                {{7, 8}, {9, 10}},
                -1,
                -1,
                1765800000987654321},
      a::States{12, 3, {5}, {MovingDisk{{1, 2}, {3, 4}}}, {{7, 8}}, 2, -1},
      a::States{13, 3, {6}, {MovingDisk{{-1, -2}, {1e-300, 0.1}}}, {{9, 10}}, -1, 3},
      // Goals by index (agents/goal_book.hpp).
      a::States{15, 3, {5, 6}, std::vector<MovingDisk>(2), {}, 4, -1, 0, {7, 0}},
      a::Verdict{14,
                 true,
                 StepMode{true, 5},
                 {0, 7, 1},
                 {2},
                 {MovingDisk{{5, 6}, {7, 8}}},
                 {{1, 2}},
                 1765800000123456789},
      a::Heartbeat{a::Role::kGroupAgent, 2, 17, 123456789012ull, a::Liveness::kReleased, "host-b"}};
}

bool same(const a::Message& x, const a::Message& y) {
  if (x.index() != y.index()) return false;
  return std::visit(
      [&](const auto& l) {
        using T = std::decay_t<decltype(l)>;
        const T& r = std::get<T>(y);
        if constexpr (std::is_same_v<T, a::Config>)
          return l.scenario_name == r.scenario_name && l.scenario_yaml == r.scenario_yaml &&
                 l.seed == r.seed && l.method == r.method && l.clock == r.clock;
        else if constexpr (std::is_same_v<T, a::Hello>)
          return l.agent == r.agent && l.robots == r.robots && l.starts == r.starts;
        else if constexpr (std::is_same_v<T, a::GroupingMsg>)
          return l.group_of == r.group_of && l.starts == r.starts && l.goals == r.goals &&
                 l.start_ns == r.start_ns && l.agent_of == r.agent_of;
        else if constexpr (std::is_same_v<T, a::PlanMsg>)
          return l.group == r.group && l.robots == r.robots && l.goals == r.goals;
        else if constexpr (std::is_same_v<T, a::Control>)
          return l.step == r.step && l.stop == r.stop && l.formed == r.formed &&
                 l.failure == r.failure;
        else if constexpr (std::is_same_v<T, a::Command>)
          return l.step == r.step && l.group == r.group && l.goal_index == r.goal_index &&
                 l.host == r.host && l.agent == r.agent && l.groups == r.groups;
        else if constexpr (std::is_same_v<T, a::Verdict>)
          return l.step == r.step && l.last == r.last && l.next.breaking == r.next.breaking &&
                 l.next.stalls == r.next.stalls && l.cell_counts == r.cell_counts &&
                 l.robots == r.robots && l.goals == r.goals && l.time_ns == r.time_ns &&
                 l.states.size() == 1 && r.states.size() == 1 &&
                 l.states[0].position == r.states[0].position &&
                 l.states[0].velocity == r.states[0].velocity;
        else if constexpr (std::is_same_v<T, a::States>) {
          if (l.step != r.step || l.agent != r.agent || l.robots != r.robots ||
              l.states.size() != r.states.size() || l.goals != r.goals || l.group != r.group ||
              l.cell != r.cell || l.time_ns != r.time_ns || l.goal_index != r.goal_index)
            return false;
          for (std::size_t i = 0; i < l.states.size(); ++i)
            if (l.states[i].position != r.states[i].position ||
                l.states[i].velocity != r.states[i].velocity)
              return false;
          return true;
        } else if constexpr (std::is_same_v<T, a::Interest>)
          return false;  // never sent
        else
          return l.role == r.role && l.id == r.id && l.step == r.step && l.beat == r.beat &&
                 l.state == r.state && l.host == r.host;
      },
      x);
}

BusOptions options(Vendor vendor, int domain, NetworkSpec network = {}) {
  BusOptions o;
  o.vendor = vendor;
  o.domain = domain;
  o.network = std::move(network);
  return o;
}

// Sends every sample from `from` to `to`; the heartbeat is volatile, so it is repeated until
// the reader has matched.
void expect_carried(Vendor from_vendor, Vendor to_vendor, int domain) {
  auto from = open_bus(options(from_vendor, domain));
  auto to = open_bus(options(to_vendor, domain));
  to->follow_group(2);  // commands and group states have a topic per group
  to->follow_group(4);
  // Cells and the commands from group agent 5 to robot agent 7 too: this opens the readers.
  to->publish(a::Interest{{3}, {5}, 7});
  const auto sent = samples();
  for (std::size_t i = 0; i + 1 < sent.size(); ++i) from->publish(sent[i]);
  std::vector<a::Message> got;
  bool beat = false;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < deadline && (got.size() < sent.size() - 1 || !beat)) {
    if (!beat) from->publish(sent.back());
    to->wait(50ms);
    for (auto& m : to->receive()) {
      if (std::holds_alternative<a::Heartbeat>(m)) {
        EXPECT_TRUE(same(m, sent.back()));
        beat = true;
      } else {
        got.push_back(std::move(m));
      }
    }
  }
  ASSERT_TRUE(beat) << "no heartbeat arrived";
  ASSERT_EQ(got.size(), sent.size() - 1);
  for (const auto& s : std::vector<a::Message>(sent.begin(), sent.end() - 1)) {
    bool found = false;
    for (const auto& g : got) found = found || same(s, g);
    EXPECT_TRUE(found) << "message type " << s.index() << " did not arrive intact";
  }
  std::this_thread::sleep_for(200ms);
  const auto heard = from->receive();
  EXPECT_TRUE(heard.empty()) << "a bus heard its own messages, the first of type "
                             << (heard.empty() ? -1 : static_cast<int>(heard.front().index()));
}

TEST(Transport, FastToFast) {
  expect_carried(Vendor::kFastDds, Vendor::kFastDds, test_domain::kTransportFastFast);
}
TEST(Transport, CycloneToCyclone) {
  expect_carried(Vendor::kCycloneDds, Vendor::kCycloneDds, test_domain::kTransportCycCyc);
}
TEST(Transport, FastToCyclone) {
  expect_carried(Vendor::kFastDds, Vendor::kCycloneDds, test_domain::kTransportFastCyc);
}
TEST(Transport, CycloneToFast) {
  expect_carried(Vendor::kCycloneDds, Vendor::kFastDds, test_domain::kTransportCycFast);
}

TEST(Transport, BadOptionsAreRejectedWithTheField) {
  auto message = [](BusOptions o) {
    try {
      validate(o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(options(Vendor::kFastDds, 233)).find("domain 233"), std::string::npos);
  EXPECT_NE(message(options(Vendor::kFastDds, -1)).find("domain -1"), std::string::npos);
  EXPECT_NE(
      message(options(Vendor::kFastDds, 1, {"10.0.0.300", {"127.0.0.1"}, 50})).find("address"),
      std::string::npos);
  EXPECT_NE(message(options(Vendor::kFastDds, 1, {"127.0.0.1", {"host"}, 50})).find("peers"),
            std::string::npos);
  EXPECT_NE(message(options(Vendor::kFastDds, 1, {"127.0.0.1", {}, 50})).find("peers"),
            std::string::npos);
  EXPECT_EQ(message(options(Vendor::kCycloneDds, 232)), "");
}

}  // namespace
}  // namespace swarmform::transport
