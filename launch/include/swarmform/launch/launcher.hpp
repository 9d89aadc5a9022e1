// Starts the processes of a run, watches them, and ends them all: on completion, on
// failure and on Ctrl-C. Used by `swarmform run` (one host) and deploy/ (launch plans).
#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace swarmform::launch {

struct ProcessSpec {
  std::string name;               // "robot_agent 3": for logs and messages
  std::vector<std::string> argv;  // argv[0] is the program's path
  bool coordinator = false;       // its exit code is the run's
  std::string log;                // file for its stdout and stderr; empty: inherit ours
};

struct LaunchOptions {
  // After the coordinator ends, how long the others get to end by themselves.
  std::chrono::milliseconds grace{3000};
  // After SIGTERM, how long before SIGKILL.
  std::chrono::milliseconds kill_after{2000};
  bool verbose = false;
};

struct LaunchResult {
  int exit_code = 1;  // kExitNotFormed                  // the coordinator's, or 1 if anything
                      // failed, 130 on Ctrl-C
  std::vector<std::string> problems;  // "robot_agent 3 exited with code 1", ...
};

// Runs every process and returns when none is left.
LaunchResult run_processes(const std::vector<ProcessSpec>& processes, const LaunchOptions& options);

// A process beside a run (the live view's watcher), in a process group of its own: the run's
// end does not end it. start_beside returns its pid; wait_beside waits for it to end by
// itself, passes Ctrl-C on to it (SIGTERM), and returns its exit code.
int start_beside(const ProcessSpec& process);
int wait_beside(int pid);

// The folder holding this program (where coordinator, group_agent and robot_agent are).
std::string own_folder();

}  // namespace swarmform::launch
