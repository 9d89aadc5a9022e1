// The distributed protocol without the network: every role over an in-memory bus, in one
// process, for tests.
#pragma once

#include <deque>
#include <memory>
#include <vector>

#include "swarmform/agents/bus.hpp"
#include "swarmform/planner.hpp"
#include "swarmform/sim.hpp"

namespace swarmform::agents {

// Every message reaches every other endpoint, in publish order.
class MemoryHub {
 public:
  std::unique_ptr<Bus> endpoint();

 private:
  friend class MemoryEndpoint;
  std::vector<std::deque<Message>*> inboxes_;
};

// All roles over a MemoryHub, robots hosted `robots_per_agent` to a robot agent and groups
// `groups_per_agent` to a group agent, each agent on `threads` threads, lock step.
struct InProcessRun {
  Plan plan;
  SimResult result;
};
InProcessRun run_in_process(const Scenario& scenario, std::uint64_t seed, Method method,
                            int robots_per_agent, int groups_per_agent = 1, int threads = 1);

}  // namespace swarmform::agents
