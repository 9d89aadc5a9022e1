// A small persistent thread pool for the per-step loops of the simulator and the agents:
// starting threads every step would cost more than the work. Results never depend on the
// thread count, because each index is computed from the same inputs whoever runs it.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace swarmform {

class ThreadPool {
 public:
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  // Runs body(i) for i in [0, n), split into contiguous chunks, and waits for all.
  void parallel_for(std::size_t n, const std::function<void(std::size_t)>& body);
  int size() const { return static_cast<int>(workers_.size()) + 1; }

 private:
  void work(int index);
  void run_chunk(int index);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t)>* body_ = nullptr;
  std::size_t n_ = 0;
  long generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
};

}  // namespace swarmform
