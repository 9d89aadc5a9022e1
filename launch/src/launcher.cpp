#include "swarmform/launch/launcher.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <thread>

#include "swarmform/error.hpp"

namespace swarmform::launch {

namespace {

using Clock = std::chrono::steady_clock;
std::atomic<int> g_signal{0};
extern "C" void launcher_on_signal(int sig) { g_signal.store(sig); }

pid_t spawn(const ProcessSpec& p, pid_t group) {
  std::vector<char*> args;
  for (const auto& a : p.argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    setpgid(0, group);  // one group for the whole run: one signal reaches every process
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    if (!p.log.empty()) {
      const int fd = open(p.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, STDOUT_FILENO);
        dup2(fd, STDERR_FILENO);
        close(fd);
      }
    }
    execv(args[0], args.data());
    fmt::print(stderr, "cannot start {}: {}\n", p.argv[0], strerror(errno));
    _exit(127);
  }
  setpgid(pid, group == 0 ? pid : group);  // also from here: no race with the child
  return pid;
}

}  // namespace

int start_beside(const ProcessSpec& process) { return spawn(process, 0); }

int wait_beside(int pid) {
  struct sigaction sa {};
  sa.sa_handler = launcher_on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  g_signal = 0;
  bool told = false;
  int status = 0;
  pid_t ended = 0;
  while ((ended = waitpid(pid, &status, WNOHANG)) == 0) {
    if (g_signal.load() && !told) {
      told = true;
      kill(pid, SIGTERM);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  if (ended < 0) return kExitNotFormed;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string own_folder() {
  return std::filesystem::canonical("/proc/self/exe").parent_path().string();
}

LaunchResult run_processes(const std::vector<ProcessSpec>& processes, const LaunchOptions& o) {
  struct sigaction sa {};
  sa.sa_handler = launcher_on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  g_signal = 0;

  LaunchResult result;
  std::map<pid_t, std::size_t> running;
  pid_t group = 0;
  for (std::size_t i = 0; i < processes.size(); ++i) {
    const pid_t pid = spawn(processes[i], group);
    if (group == 0) group = pid;
    running[pid] = i;
  }
  bool failed = false, interrupted = false, coordinator_done = false, terminated = false,
       killed = false;
  Clock::time_point deadline = Clock::time_point::max();  // then SIGTERM
  Clock::time_point kill_at = Clock::time_point::max();   // then SIGKILL
  auto terminate_all = [&](Clock::time_point now) {
    if (terminated) return;
    terminated = true;
    kill(-group, SIGTERM);
    kill(-group, SIGCONT);  // a stopped process must run to see SIGTERM
    kill_at = now + o.kill_after;
  };
  while (!running.empty()) {
    int status = 0;
    const pid_t pid = waitpid(-group, &status, WNOHANG);  // not a process beside the run
    const auto now = Clock::now();
    if (pid > 0 && running.count(pid)) {
      const ProcessSpec& p = processes[running[pid]];
      running.erase(pid);
      const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      if (o.verbose) fmt::print(stderr, "launch: {} ended with code {}\n", p.name, code);
      if (p.coordinator) {
        coordinator_done = true;
        result.exit_code = code;
        if (deadline == Clock::time_point::max()) deadline = now + o.grace;
      } else if (code != 0 && !terminated) {
        failed = true;
        result.problems.push_back(
            WIFEXITED(status)
                ? fmt::format("{} exited with code {}", p.name, code)
                : fmt::format("{} was killed by signal {}", p.name, WTERMSIG(status)));
        // The coordinator notices the loss and stops the run; give it the time to say so.
        if (deadline == Clock::time_point::max())
          deadline = now + o.grace + std::chrono::seconds(2);
      }
      continue;
    }
    if (g_signal.load() && !interrupted) {
      interrupted = true;
      result.problems.push_back("interrupted");
      terminate_all(now);
    }
    if (now >= deadline) {
      if (!coordinator_done) failed = true;
      for (const auto& [pid2, index] : running)
        if (!processes[index].coordinator || !coordinator_done)
          result.problems.push_back(fmt::format("{} did not end by itself", processes[index].name));
      terminate_all(now);
      deadline = Clock::time_point::max();
    }
    if (now >= kill_at && !killed) {
      killed = true;
      kill(-group, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  bool has_coordinator = false;
  for (const auto& p : processes) has_coordinator = has_coordinator || p.coordinator;
  if (!has_coordinator && !failed) result.exit_code = kExitDone;  // a host without the coordinator
  if (interrupted)
    result.exit_code = kExitInterrupted;
  else if (failed && result.exit_code == 0)
    result.exit_code = kExitNotFormed;
  else if (has_coordinator && !coordinator_done)
    result.exit_code = kExitNotFormed;
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  return result;
}

}  // namespace swarmform::launch
