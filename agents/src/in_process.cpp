#include "swarmform/agents/in_process.hpp"

#include <chrono>
#include <stdexcept>

#include "swarmform/agents/coordinator.hpp"
#include "swarmform/agents/group_agent.hpp"
#include "swarmform/agents/robot_agent.hpp"

namespace swarmform::agents {

class MemoryEndpoint : public Bus {
 public:
  explicit MemoryEndpoint(MemoryHub& hub) : hub_(hub) { hub_.inboxes_.push_back(&inbox_); }
  ~MemoryEndpoint() override { std::erase(hub_.inboxes_, &inbox_); }
  void publish(const Message& m) override {
    if (std::holds_alternative<Interest>(m)) return;  // every endpoint hears everything
    for (auto* box : hub_.inboxes_)
      if (box != &inbox_) box->push_back(m);
  }
  std::vector<Message> receive() override {
    std::vector<Message> out(inbox_.begin(), inbox_.end());
    inbox_.clear();
    return out;
  }
  bool wait(std::chrono::milliseconds) override { return !inbox_.empty(); }

 private:
  MemoryHub& hub_;
  std::deque<Message> inbox_;
};

std::unique_ptr<Bus> MemoryHub::endpoint() { return std::make_unique<MemoryEndpoint>(*this); }

InProcessRun run_in_process(const Scenario& scenario, std::uint64_t seed, Method method,
                            int robots_per_agent, int groups_per_agent, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  MemoryHub hub;
  const Points starts = make_starts(scenario, seed);
  std::vector<std::pair<std::unique_ptr<Agent>, std::unique_ptr<Bus>>> agents;
  auto coordinator = std::make_unique<Coordinator>(scenario, seed, method, Clock::kLockstep);
  Coordinator* coord = coordinator.get();
  agents.emplace_back(std::move(coordinator), hub.endpoint());
  const int groups = group_count(scenario, method);
  for (int first = 0; first < groups; first += groups_per_agent) {
    std::vector<int> hosted;
    for (int g = first; g < std::min(groups, first + groups_per_agent); ++g) hosted.push_back(g);
    agents.emplace_back(std::make_unique<GroupAgent>(scenario, hosted, Clock::kLockstep, threads),
                        hub.endpoint());
  }
  const int n = scenario.robots.count;
  for (int first = 0, agent = 0; first < n; first += robots_per_agent, ++agent) {
    std::vector<int> ids;
    Points mine;
    for (int i = first; i < std::min(n, first + robots_per_agent); ++i) {
      ids.push_back(i);
      mine.push_back(starts[static_cast<std::size_t>(i)]);
    }
    agents.emplace_back(
        std::make_unique<RobotAgent>(scenario, agent, ids, mine, Clock::kLockstep, threads),
        hub.endpoint());
  }
  for (auto& [agent, bus] : agents)
    for (const auto& m : agent->start()) bus->publish(m);
  while (!coord->done()) {
    bool moved = false;
    for (auto& [agent, bus] : agents) {
      for (const auto& m : bus->receive()) {
        moved = true;
        for (const auto& out : agent->handle(m)) bus->publish(out);
      }
      for (const auto& out : agent->flush()) bus->publish(out);
    }
    if (!moved) throw std::runtime_error("in-process run: no message moved, the protocol is stuck");
  }
  InProcessRun run{coord->plan(), coord->result()};
  run.result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

}  // namespace swarmform::agents
