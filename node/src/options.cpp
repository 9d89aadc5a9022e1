#include "swarmform/node/options.hpp"

#include <fmt/format.h>

namespace swarmform::node {

namespace {

using agents::Role;

std::string join(const std::vector<std::string>& parts) {
  std::string text;
  for (const auto& p : parts) text += (text.empty() ? "" : ",") + p;
  return text;
}

// The swarm network's options, the same for the processes and the watcher.
void add_network_options(CLI::App& app, std::string& address, std::vector<std::string>& peers,
                         int& max_participants) {
  app.add_option("--address", address,
                 "this host's address on the swarm network (default 127.0.0.1)");
  app.add_option("--peers", peers, "addresses of the hosts to discover (default: --address)")
      ->delimiter(',');
  app.add_option("--max-participants", max_participants,
                 fmt::format("DDS participants per host to probe, 1..{} (default 100)",
                             kMaxParticipantsPerHost));
}

}  // namespace

void add_process_options(CLI::App& app, ProcessArgs& a, Role role) {
  app.add_option("--scenario", a.scenario,
                 "scenario file (YAML); every process of a run names the same")
      ->required();
  app.add_option("--seed", a.seed, "seed of the random starts (default: the scenario's)");
  add_enum_option(app, "--method", a.method, "the method");
  add_enum_option(app, "--clock", a.clock, "the clock; every process of a run the same");
  add_enum_option(app, "--dds", a.dds, "this process's DDS");
  app.add_option("--domain", a.domain, fmt::format("DDS domain id, 0..{}", kMaxDomain));
  add_network_options(app, a.address, a.peers, a.max_participants);
  add_enum_option(app, "--twins", a.twins,
                  "best-effort twin copies of small step samples, against lost datagrams "
                  "(auto: off loopback, unsecured)");
  app.add_option("--lost-after", a.lost_after_s,
                 "seconds of silence after which a peer is lost (default 2)");
  app.add_option("--start-timeout", a.start_timeout_s,
                 "seconds for everyone to show up (default 30)");
  app.add_option("--security", a.security,
                 "DDS-Security key set (a folder made by `swarmform keys`); default: unsecured");
  app.add_option("--identity", a.identity,
                 "this process's identity in the key set (default: coordinator, "
                 "group_agent_<first group>, robot_agent_<agent id>)");
  app.add_option("--stats", a.stats,
                 "write this process's samples and payload bytes sent and received (JSON) here");
  app.add_option("--host-name", a.host_name,
                 "the host's name in heartbeats, for the live view (default: the host name)");
  switch (role) {
    case Role::kCoordinator:
      app.add_option("--out", a.out, "output folder (default ./out/<scenario name>)");
      app.add_option("--trajectory-every", a.trajectory_every,
                     "keep every K-th step in trajectory.csv (default 0: chosen by size)");
      break;
    case Role::kGroupAgent:
      app.add_option("--group", a.groups,
                     "the groups it hosts (0-based; one per pattern, or 0 for --method whole): "
                     "3, 0-4 or 0-1,6")
          ->required();
      app.add_option("--threads", a.threads,
                     "threads assigning its groups in parallel (default 1; the same result)");
      break;
    case Role::kRobotAgent:
      app.add_option("--robots", a.robots, "the robots it hosts: 0-31, 4 or 0-3,8")->required();
      app.add_option("--agent", a.agent,
                     "its id among the robot agents (default: its first robot)");
      app.add_option("--threads", a.threads,
                     "threads stepping its robots in parallel (default 1; the same result)");
      break;
    case Role::kWatcher:  // watcher/main.cpp has options of its own
      break;
  }
}

std::vector<std::string> to_argv(const std::string& program, const ProcessArgs& a, Role role) {
  std::vector<std::string> v{program,
                             "--scenario",
                             a.scenario,
                             "--method",
                             std::string(to_string(a.method)),
                             "--clock",
                             std::string(to_string(a.clock)),
                             "--dds",
                             std::string(to_string(a.dds)),
                             "--domain",
                             std::to_string(a.domain),
                             "--address",
                             a.address,
                             "--max-participants",
                             std::to_string(a.max_participants),
                             "--lost-after",
                             fmt::format("{}", a.lost_after_s),
                             "--start-timeout",
                             fmt::format("{}", a.start_timeout_s)};
  if (a.seed) v.insert(v.end(), {"--seed", std::to_string(*a.seed)});
  if (!a.peers.empty()) v.insert(v.end(), {"--peers", join(a.peers)});
  if (a.twins != Twins::kAuto) v.insert(v.end(), {"--twins", std::string(to_string(a.twins))});
  if (!a.stats.empty()) v.insert(v.end(), {"--stats", a.stats});
  if (!a.security.empty()) v.insert(v.end(), {"--security", a.security});
  if (!a.identity.empty()) v.insert(v.end(), {"--identity", a.identity});
  if (!a.host_name.empty()) v.insert(v.end(), {"--host-name", a.host_name});
  switch (role) {
    case Role::kCoordinator:
      if (!a.out.empty()) v.insert(v.end(), {"--out", a.out});
      if (a.trajectory_every != 0)
        v.insert(v.end(), {"--trajectory-every", std::to_string(a.trajectory_every)});
      break;
    case Role::kGroupAgent:
      v.insert(v.end(), {"--group", a.groups});
      if (a.threads != 1) v.insert(v.end(), {"--threads", std::to_string(a.threads)});
      break;
    case Role::kRobotAgent:
      v.insert(v.end(), {"--robots", a.robots});
      if (a.agent) v.insert(v.end(), {"--agent", std::to_string(*a.agent)});
      if (a.threads != 1) v.insert(v.end(), {"--threads", std::to_string(a.threads)});
      break;
    case Role::kWatcher:
      break;
  }
  return v;
}

void add_watch_options(CLI::App& app, WatchArgs& a) {
  add_enum_option(app, "--dds", a.dds, "the watcher's DDS (either watches a mixed run)");
  app.add_option("--domain", a.domain, fmt::format("the run's DDS domain id, 0..{}", kMaxDomain));
  add_network_options(app, a.address, a.peers, a.max_participants);
  app.add_option("--plan", a.plan,
                 "a launch plan: its domain, DDS, hosts and key set (with --host)");
  app.add_option("--host", a.host, "the plan's host this watcher runs on");
  app.add_option("--groups", a.groups,
                 "the run's number of groups, if known (a plan gives it): their states are read "
                 "from the start rather than once the run's config has come");
  app.add_option("--security", a.security,
                 "DDS-Security key set (`swarmform keys`); default: unsecured, or the plan's");
  app.add_option("--identity", a.identity, "the identity in the key set (default: watcher)");
  app.add_option("--port", a.port,
                 "the page's port on 127.0.0.1 (default: 8480 if free, else any)");
  app.add_option("--fps", a.fps, "frames per second at most (1..120, default 30)");
  app.add_option("--wait", a.wait_s, "seconds to wait for a run before giving up (default 10)");
  app.add_option("--linger", a.linger_s,
                 "seconds to keep serving after the run ended (default: until Ctrl-C)");
  app.add_option("--lost-after", a.lost_after_s,
                 "seconds of silence after which a process is shown stale (default 2)");
  app.add_option("--ready-file", a.ready_file, "write the page's address here once it listens");
  app.add_option("--report", a.report,
                 "write the run's end and what the page measured of itself (JSON) here at exit");
}

std::vector<std::string> to_argv(const std::string& program, const WatchArgs& a) {
  std::vector<std::string> v{program,
                             "--dds",
                             std::string(to_string(a.dds)),
                             "--domain",
                             std::to_string(a.domain),
                             "--address",
                             a.address,
                             "--max-participants",
                             std::to_string(a.max_participants),
                             "--port",
                             std::to_string(a.port),
                             "--fps",
                             std::to_string(a.fps),
                             "--wait",
                             fmt::format("{}", a.wait_s),
                             "--linger",
                             fmt::format("{}", a.linger_s),
                             "--lost-after",
                             fmt::format("{}", a.lost_after_s),
                             "--groups",
                             std::to_string(a.groups)};
  auto add = [&](const char* option, const std::string& value) {
    if (!value.empty()) v.insert(v.end(), {option, value});
  };
  add("--peers", join(a.peers));
  add("--plan", a.plan);
  add("--host", a.host);
  add("--security", a.security);
  add("--identity", a.identity);
  add("--ready-file", a.ready_file);
  add("--report", a.report);
  return v;
}

}  // namespace swarmform::node
