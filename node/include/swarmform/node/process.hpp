// What the three executables (coordinator, group_agent, robot_agent) share around their loop:
// the run they were started for, checked once; Ctrl-C; exit codes; ending without teardown.
// No DDS here: the `swarmform` front end links this library but no DDS stack.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "swarmform/agents/messages.hpp"
#include "swarmform/node/loop.hpp"
#include "swarmform/node/options.hpp"
#include "swarmform/scenario.hpp"

namespace swarmform::node {

// What the options name, checked.
struct Process {
  Scenario scenario;
  std::string scenario_text;  // the file as read, for the Config check
  std::uint64_t seed = 0;
  Method method = Method::kGrouped;
  Clock clock = Clock::kLockstep;
  Vendor vendor = Vendor::kCycloneDds;
  int domain = 0;
  NetworkSpec network;
  agents::Config config() const;
};
// Reads the scenario once and checks every option; throws InputError naming the option.
Process resolve(const ProcessArgs& args);

// Node options with the timing of `args`, a Ctrl-C/SIGTERM flag, and (for group and robot
// agents) the check that the coordinator runs what this process was started with.
NodeOptions node_options(const ProcessArgs& args, const Process& p, agents::Role role, int id);

// Puts the main heap in 2 MiB pages where the kernel offers them on request (transparent huge
// pages in "madvise" mode, Debian's default), for the processes that plan, simulate or step
// the swarm. A large plan touches tens of megabytes of fresh memory (its constraints, its
// search nodes), a step of thousands of robots frees and allocates buffers of hundreds of
// kilobytes, which glibc would return to the kernel and fault in again, and on a virtual
// machine a 4 KiB page fault costs microseconds: obstacles2000 spent a fifth of its time in
// them, and a run of 10,000 robots faulted 69,000 pages (29,000 with this). The heap grows once by
// 256 MiB of address space (memory is used only as it is touched), is marked for huge pages and is
// kept, not trimmed. A no-op under ASan or without glibc; harmless where the kernel has no huge
// pages.
void use_huge_pages_for_heap();

// Parses, runs `body`, and maps what escapes to exit codes (core/error.hpp), printing the
// message: bad input 2, anything else 1.
int guarded_main(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

// This machine's host name ("localhost" if it has none).
std::string host_name();

// Ends the process at once, without tearing DDS down: Fast DDS 2.9.1 (Debian's build keeps
// its assertions) can abort in PDP.cpp:1140 when many participants leave together. The
// peers see this participant's lease run out instead, and none of them needs it any more.
[[noreturn]] void exit_now(int code);

}  // namespace swarmform::node
