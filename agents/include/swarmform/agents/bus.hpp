// Where messages go: a DDS backend (transport/), or a MemoryHub endpoint in one process.
#pragma once

#include <chrono>
#include <vector>

#include "swarmform/agents/messages.hpp"

namespace swarmform::agents {

class Bus {
 public:
  virtual ~Bus() = default;
  virtual void publish(const Message& m) = 0;
  // Everything that arrived since the last call, in arrival order.
  virtual std::vector<Message> receive() = 0;
  // Blocks until something can be received or `timeout` passes; true if something can.
  virtual bool wait(std::chrono::milliseconds timeout) = 0;
};

}  // namespace swarmform::agents
