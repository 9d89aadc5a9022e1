#include "step_recorder.hpp"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace swarmform::agents {

StepRecorder::StepRecorder(SimResult& result, const Scenario& scenario,
                           std::vector<MovingDisk> start)
    : result_(result),
      scenario_(scenario),
      before_(std::move(start)),
      thread_([this] { work(); }) {}

StepRecorder::~StepRecorder() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void StepRecorder::push(const std::vector<MovingDisk>& after, const Points& goals, int step) {
  {
    std::lock_guard lock(mutex_);
    queue_.push_back({after, goals, step});
  }
  wake_.notify_one();
}

void StepRecorder::finish() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [this] { return queue_.empty() && !busy_; });
}

void StepRecorder::work() {
  // Linux: a thread's nice value is its own (best effort: an error leaves it as it is).
  setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 19);
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping, nothing left
    Step s = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    record_step(result_, scenario_, before_, s.after, s.goals, s.step);
    before_ = std::move(s.after);
    lock.lock();
    busy_ = false;
    if (queue_.empty()) idle_.notify_all();
  }
}

}  // namespace swarmform::agents
