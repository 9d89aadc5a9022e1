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
#include "swarmform/step.hpp"

namespace swarmform::agents {

// Coordinator -> all: what is being run, so that a process started with another scenario,
// seed, method or clock finds out and stops instead of computing something else.
struct Config {
  std::string scenario_name;
  std::string scenario_yaml;  // the scenario file's text
  std::uint64_t seed = 0;
  Method method = Method::kGrouped;
  Clock clock = Clock::kLockstep;
  // Set by the transport when the sample names a method or clock this build does not know
  // ("method 7"): the run is then not what this process runs.
  std::string unknown;
};
// "" if `theirs` (the coordinator's) is what `mine` runs, else what differs and what to do.
std::string config_mismatch(const Config& theirs, const Config& mine);

// Robot agent -> all: the robots it hosts and where they start.
struct Hello {
  int agent = 0;
  std::vector<int> robots;
  Points starts;
};

// Coordinator -> all: the group of every robot, every start, and every robot's goal in the
// plan (by robot id). The coordinator solves the layout once, since the rule that keeps
// letters apart couples every group; each group agent then steers its own.
// `agent_of`: the robot agent hosting each robot (from the Hellos), so that a group agent
// sends each robot agent one command for all its robots of the agent's groups.
// `start_ns`: realtime runs, the wall time (wall_ns()) at which step 1 is due in every process,
// so that all take step k at the same time.
struct GroupingMsg {
  std::vector<int> group_of;
  Points starts;
  Points goals;
  std::int64_t start_ns = 0;
  std::vector<int> agent_of = {};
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

// Group agent -> robot agents: the goal each robot holds for `step` (each robot computes its
// own preferred velocity from it), as an index into its group's goals (both follow from the
// grouping: 4 bytes a robot instead of 20). `host` is the group agent that sends it (its id,
// its first group): robot agents send that agent one States copy for all their robots of its
// groups. Two forms (docs/distributed.md):
// - `agent` < 0, on the group's own topic: the goals of `group`'s robots in ascending id order.
//   Step 0 (lock step): the probe, no goals, which tells the robot agents of the group its
//   host, and with `groups` = {group} that the group is direct (below).
// - `agent` >= 0, lock step, a direct group's (one of whose robot agents is in another group
//   of the host): on the topic from `host` to robot agent `agent`, for each group of `groups`
//   (ascending), the goals of that agent's robots of it in ascending id order; one sample for
//   all the direct groups the host commands at once, instead of one a group. Step 0: the probe
//   of that path, no groups. `group` is `host` (the topic's one key).
struct Command {
  int step = 0;
  int group = 0;
  std::vector<int> goal_index;
  int host = 0;
  int agent = -1;
  std::vector<int> groups = {};
};

// Robot agent -> the states of its robots after `step`, and the goal each headed for during
// it. One sample per reader: `group` >= 0 is the copy for group agent `group` (its robots of
// that agent's groups; the coordinator reads these copies too), `cell` >= 0 the copy for the
// robot agents near that cell (its robots in the cell, cells.hpp).
// `time_ns` is when the step was taken (wall_ns(), data_age.hpp): realtime runs measure the age
// of what they act on by it.
// `goal_index`: instead of `goals`, each goal as an index into its robot's group's goals
// (goal_book.hpp; 4 bytes instead of 16).
struct States {
  int step = 0;
  int agent = 0;
  std::vector<int> robots;
  std::vector<MovingDisk> states;
  Points goals;
  int group = -1;
  int cell = -1;
  std::int64_t time_ns = 0;
  std::vector<int> goal_index = {};
};

// Coordinator -> robot agents, after each step of the lock step: what the next step needs of
// the judgement on this one, and how many robots each cell holds, so that a robot agent knows
// when it has heard all its neighbours. With a single cell (small swarms) the verdict carries
// every robot's state and goal instead, and no cell copies are sent.
struct Verdict {
  int step = 0;
  bool last = false;  // the run ends after this step
  StepMode next;
  std::vector<int> cell_counts;
  std::vector<int> robots;  // single cell only: every robot, its state and goal
  std::vector<MovingDisk> states;
  Points goals;
  std::int64_t time_ns = 0;  // when it was sent (wall_ns()): a watcher's latency
};

// Robot agent -> its own bus, never sent: the cells whose states it needs from now on, and
// the group agents whose commands to it (robot agent `agent`) it reads from now on.
struct Interest {
  std::vector<int> cells;
  std::vector<int> hosts = {};
  int agent = -1;
};

// Every process -> all, several times a second: it is alive. See node/loop.hpp. A watcher
// (`swarmform watch`, docs/watch.md) only reads: it never sends a heartbeat or anything else.
enum class Role { kCoordinator = 0, kGroupAgent = 1, kRobotAgent = 2, kWatcher = 3 };
std::string role_name(Role role);  // "group agent"

// The end of a run is a handshake (docs/distributed.md, "Failure"): an agent that has seen
// the stop says kFinished; the coordinator, once the run is over, says kFinished until every
// agent has, or a bounded wait has passed, then kReleased, and only then ends.
enum class Liveness { kRunning = 0, kFinished = 1, kReleased = 2 };
struct Heartbeat {
  Role role = Role::kCoordinator;
  int id = 0;
  int step = 0;  // the last step it finished
  std::uint64_t beat = 0;
  Liveness state = Liveness::kRunning;
  std::string host;  // the host it runs on (a launch plan's name, else the host name)
};

using Message = std::variant<Config, Hello, GroupingMsg, PlanMsg, Control, Command, States,
                             Heartbeat, Verdict, Interest>;

// The payload of a message as XCDR1 encodes it (4-byte integers and lengths, 8-byte doubles,
// alignment ignored), without RTPS headers: the measure of "bytes on the wire" in reports,
// the same for both vendors.
std::size_t payload_bytes(const Message& m);

}  // namespace swarmform::agents
