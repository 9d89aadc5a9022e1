// What the processes of a distributed run say to each other, as plain C++ values. The DDS
// layer (transport/) maps each to its IDL type in idl/swarm.idl. See docs/distributed.md for
// the protocol.
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "swarmform/geometry.hpp"
#include "swarmform/orca.hpp"
#include "swarmform/run_spec.hpp"

namespace swarmform::agents {

// Coordinator -> all: what is being run, so that a process started with another scenario,
// seed, method or clock finds out and stops instead of computing something else.
struct Config {
  std::string scenario_name;
  std::string scenario_yaml;  // the scenario file's text
  std::uint64_t seed = 0;
  Method method = Method::kGrouped;
  Clock clock = Clock::kLockstep;
};
// "" if `theirs` (the coordinator's) is what `mine` runs, else what differs and what to do.
std::string config_mismatch(const Config& theirs, const Config& mine);

// Robot agent -> all: the robots it hosts and where they start.
struct Hello {
  int agent = 0;
  std::vector<int> robots;
  Points starts;
};

// Coordinator -> all: the group of every robot (by robot id), and every start.
struct GroupingMsg {
  std::vector<int> group_of;
  Points starts;
};

// Group agent -> coordinator: its group is planned; its goals in the order of its robots.
struct PlanMsg {
  int group = 0;
  std::vector<int> robots;
  Points goals;
};

// Coordinator -> all: the run is over after step - 1: formed, the step limit, or a failure
// with its reason.
struct Control {
  int step = 0;
  bool stop = false;
  bool formed = false;
  std::string failure;  // set when the run is stopped because something went wrong
};

// Group agent -> the robot agents of its group: preferred velocities of its robots for
// `step` and the goals they hold, with every robot's state after step - 1 (their neighbours).
struct Command {
  int step = 0;
  int group = 0;
  std::vector<int> robots;
  Points preferred, goals;
  std::vector<MovingDisk> states;  // by robot id
};

// Robot agent -> coordinator and group agents: the states of its robots after `step`, and
// the goal each headed for during it (step 0: the starts, no goals).
struct States {
  int step = 0;
  int agent = 0;
  std::vector<int> robots;
  std::vector<MovingDisk> states;
  Points goals;
};

// Every process -> all, several times a second: it is alive. See node/loop.hpp.
enum class Role { kCoordinator = 0, kGroupAgent = 1, kRobotAgent = 2 };
std::string role_name(Role role);  // "group agent"

struct Heartbeat {
  Role role = Role::kCoordinator;
  int id = 0;
  int step = 0;  // the last step it finished
  std::uint64_t beat = 0;
};

using Message =
    std::variant<Config, Hello, GroupingMsg, PlanMsg, Control, Command, States, Heartbeat>;

}  // namespace swarmform::agents
