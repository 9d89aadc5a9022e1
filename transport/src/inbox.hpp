// What the DDS listener threads hand to the process's own thread.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <vector>

#include "swarmform/agents/messages.hpp"

namespace swarmform::transport {

class Inbox {
 public:
  void push(agents::Message m) {
    {
      std::lock_guard lock(mutex_);
      messages_.push_back(std::move(m));
    }
    ready_.notify_one();
  }
  std::vector<agents::Message> take() {
    std::lock_guard lock(mutex_);
    std::vector<agents::Message> out;
    out.swap(messages_);
    return out;
  }
  bool wait(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return ready_.wait_for(lock, timeout, [&] { return !messages_.empty(); });
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  std::vector<agents::Message> messages_;
};

}  // namespace swarmform::transport
