#include "run.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <thread>

#include "swarmform/agents/data_age.hpp"
#include "swarmform/cells.hpp"
#include "swarmform/error.hpp"
#include "swarmform/launch/launcher.hpp"
#include "swarmform/launch/layout.hpp"
#include "swarmform/launch/plan.hpp"
#include "swarmform/node/options.hpp"
#include "swarmform/output.hpp"
#include "swarmform/parse.hpp"
#include "swarmform/planner.hpp"
#include "swarmform/scenario.hpp"
#include "swarmform/transport/keystore.hpp"

namespace swarmform::cli {

namespace fs = std::filesystem;
using agents::Role;

namespace {

// The default layout. Up to kSmallSwarm robots, the paper's picture: a process per robot and
// per group. Larger swarms: one group agent hosting every group and one robot agent per core,
// each on one thread; on one host fewer, fuller processes are fewer wake-ups and copies a
// step, and so faster, and thread pools beside them only compete for the cores
// (docs/results.md). The layout never changes the trajectory.
constexpr int kSmallSwarm = 64;
int default_robot_agents() {
  return static_cast<int>(std::max(2u, std::thread::hardware_concurrency()));
}

std::string program(Role role) {
  const char* name = role == Role::kCoordinator  ? "coordinator"
                     : role == Role::kGroupAgent ? "group_agent"
                                                 : "robot_agent";
  return launch::own_folder() + "/" + name;
}

// What every process of a run is given.
node::ProcessArgs common_args(const std::string& scenario, std::uint64_t seed,
                              const RunSpec& spec) {
  node::ProcessArgs a;
  a.scenario = scenario;
  a.seed = seed;
  a.method = spec.method;
  a.clock = spec.clock;
  a.domain = spec.domain;
  return a;
}

// Realtime: how old the data each role acted on was, and how far the robot agents fell behind
// the wall clock, into report.json ("data_age", "behind") and two summary lines.
void report_data_age(nlohmann::json& report, const std::map<std::string, agents::DataAge>& ages) {
  if (ages.empty()) return;
  auto summary = [](const agents::Tally& t) {
    return nlohmann::json{{"median", t.quantile(0.5)}, {"p95", t.quantile(0.95)}, {"max", t.max()}};
  };
  std::string line;
  int behind = 0;
  for (const auto& [role, age] : ages) {
    report["data_age"][role] = {{"steps", summary(age.steps)}, {"ms", summary(age.ms)}};
    line += fmt::format("{}{}s {}/{}/{} steps ({} ms p95)", line.empty() ? "" : ", ", role,
                        age.steps.quantile(0.5), age.steps.quantile(0.95), age.steps.max(),
                        age.ms.quantile(0.95));
    if (age.behind.total() == 0) continue;
    report["behind"][role] = summary(age.behind);
    behind = std::max(behind, static_cast<int>(age.behind.quantile(0.95)));
  }
  report["behind_budget_steps"] = agents::kBehindBudgetSteps;
  fmt::print("  data age (p50/p95/max): {}\n", line);
  if (behind > agents::kBehindBudgetSteps)
    fmt::print(
        "  behind the wall clock: {} steps at the 95th percentile (budget {}): this machine could "
        "not step the swarm in real time, so the emulation ran slower than it\n",
        behind, agents::kBehindBudgetSteps);
}

// The wire counts every process wrote to logs/*.stats.json, per role and per step, into
// report.json ("wire") and one summary line. Payload bytes as agents::payload_bytes counts them.
void report_wire(const fs::path& dir, int robots) {
  const fs::path report_file = dir / "report.json";
  if (!fs::exists(report_file)) return;
  nlohmann::json report = nlohmann::json::parse(std::ifstream(report_file));
  const double steps = std::max(1, report.value("steps", 0));
  nlohmann::json wire = nlohmann::json::object();
  double read_bytes = 0, written_bytes = 0;
  std::map<std::string, agents::DataAge> ages;  // realtime runs, by role
  for (const auto& entry : fs::directory_iterator(dir / "logs")) {
    if (entry.path().string().find(".stats.json") == std::string::npos) continue;
    const nlohmann::json c = nlohmann::json::parse(std::ifstream(entry.path()));
    if (c.contains("age_steps")) {
      agents::DataAge& age = ages[c["role"].get<std::string>()];
      auto add = [&](const char* key, agents::Tally& t) {
        for (const auto& pair : c[key])
          t.add(pair[0].get<std::int64_t>(), pair[1].get<std::uint64_t>());
      };
      add("age_steps", age.steps);
      add("age_ms", age.ms);
      add("behind", age.behind);
    }
    nlohmann::json& role = wire["roles"][c["role"].get<std::string>()];
    if (role.is_null()) role = nlohmann::json::object();
    role["processes"] = role.value("processes", 0) + 1;
    for (const char* key : {"samples_written", "bytes_written", "samples_read", "bytes_read"})
      role[std::string(key) + "_per_step"] =
          role.value(std::string(key) + "_per_step", 0.0) + c[key].get<double>() / steps;
    read_bytes += c["bytes_read"].get<double>();
    written_bytes += c["bytes_written"].get<double>();
  }
  if (wire.empty()) return;
  // What each robot costs the network per step: every payload byte delivered, over robots.
  wire["bytes_read_per_robot_per_step"] = read_bytes / steps / robots;
  wire["bytes_written_per_robot_per_step"] = written_bytes / steps / robots;
  report["wire"] = wire;
  report_data_age(report, ages);
  std::ofstream(report_file) << report.dump(1) << "\n";
  fmt::print("  wire: {:.0f} payload bytes delivered per robot per step ({:.0f} written)\n",
             wire["bytes_read_per_robot_per_step"].get<double>(),
             wire["bytes_written_per_robot_per_step"].get<double>());
  // The player's path stays the last line, as the README promises.
  if (fs::exists(dir / "player.html"))
    fmt::print("  player: {}\n", fs::absolute(dir / "player.html").string());
}

// The logs folder of a run, without the wire counts of an earlier one.
fs::path fresh_logs(const fs::path& dir) {
  const fs::path logs = dir / "logs";
  fs::create_directories(logs);
  for (const auto& entry : fs::directory_iterator(logs))
    if (entry.path().string().find(".stats.json") != std::string::npos) fs::remove(entry.path());
  return logs;
}

// The coordinator's grouping, made here too (it is deterministic) to lay out robot agents that
// host more than one robot; without such agents (or groups) every robot is in group 0.
std::vector<int> layout_groups(const Scenario& s, const Points& starts, std::uint64_t seed,
                               Method method, bool shared_agents) {
  return shared_agents && method == Method::kGrouped ? group_starts(s, starts, seed)
                                                     : std::vector<int>(starts.size(), 0);
}

// Refuses, before any process starts, more DDS participants on one host than a domain's ports
// allow (docs/distributed.md), naming the field of the role that has more processes.
void check_participants(const std::string& file, const std::string& host, std::size_t total,
                        std::size_t group_agents, std::size_t robot_agents,
                        const std::string& robots_field, const std::string& groups_field) {
  if (total <= static_cast<std::size_t>(kMaxParticipantsPerHost)) return;
  const bool robots_most = robot_agents >= group_agents;
  throw InputError(
      file, robots_most ? robots_field : groups_field,
      fmt::format("{}{} processes ({} group agents, {} robot agents) are more DDS "
                  "participants than one host can run on a domain ({}); host more "
                  "{} per agent",
                  host.empty() ? "" : "host " + host + ": ", total, group_agents, robot_agents,
                  kMaxParticipantsPerHost, robots_most ? "robots" : "groups"));
}

int launch_and_report(const std::vector<launch::ProcessSpec>& procs, const fs::path& logs,
                      bool verbose) {
  std::fflush(stdout);
  launch::LaunchOptions lo;
  lo.verbose = verbose;
  const launch::LaunchResult r = launch::run_processes(procs, lo);
  for (const auto& p : r.problems) fmt::print(stderr, "run: {}\n", p);
  if (!r.problems.empty())
    fmt::print(stderr, "run: the logs of every process are in {}\n", logs.string());
  return r.exit_code;
}

}  // namespace

void add_trajectory_option(CLI::App* cmd, int& every) {
  cmd->add_option("--trajectory-every", every,
                  "keep every K-th step in trajectory.csv and the pictures (default: every step "
                  "up to 1,000,000 robot states, then every 2nd, 4th, ...; the last step always)");
}

int checked_trajectory_every(int every) {
  if (auto why = trajectory_every_problem(every); !why.empty())
    throw InputError("command line", "--trajectory-every", why);
  return every;
}

void add_run_options(CLI::App* cmd, RunOptions& o) {
  cmd->add_option("scenario", o.scenario, "scenario file (YAML)")->required();
  cmd->add_option("--seed", o.seed, "seed of the random starts (overrides the scenario's)");
  node::add_enum_option(*cmd, "--method", o.spec.method,
                        "grouped: the paper's method; whole: the baseline");
  node::add_enum_option(*cmd, "--dds", o.spec.dds,
                        "the DDS of every process, or mixed (processes alternate)");
  cmd->add_option("--robots-per-agent", o.robots_per_agent,
                  fmt::format("robots hosted by one robot agent (default: 1 up to {} robots, "
                              "else one agent per core, here {})",
                              kSmallSwarm, default_robot_agents()));
  cmd->add_option("--groups-per-agent", o.groups_per_agent,
                  fmt::format("groups hosted by one group agent (default: 1 up to {} robots, "
                              "else all in one)",
                              kSmallSwarm));
  node::add_enum_option(*cmd, "--clock", o.spec.clock,
                        "lockstep: every step waits for its inputs (the result of sim); "
                        "realtime: robots move every dt of wall time on the latest data");
  cmd->add_option(
      "--domain", o.spec.domain,
      fmt::format("DDS domain id, 0..{} (default 0); one per concurrent run", kMaxDomain));
  cmd->add_option("--out", o.out, "output folder (default ./out/<scenario name>)");
  cmd->add_flag("--verbose", o.verbose, "say when each process ends");
  cmd->add_flag("--secure", o.secure,
                "DDS-Security (authenticated, access-controlled, encrypted) with a fresh key set "
                "in <out>/keys");
  cmd->add_option("--security", o.security,
                  "DDS-Security with this key set (made by `swarmform keys DIR --scenario ...`)");
  cmd->add_flag("--watch", o.watch,
                "serve the live view beside the run (docs/watch.md); its address is printed first");
  cmd->add_option("--watch-port", o.watch_port,
                  "the live view's port on 127.0.0.1 (default: 8480 if free, else any)");
  cmd->add_option("--watch-linger", o.watch_linger_s,
                  "seconds the live view shows the end before `run` returns (default 10)");
  add_trajectory_option(cmd, o.trajectory_every);
}

int exec_watcher(const node::WatchArgs& args) {
  const std::vector<std::string> argv = node::to_argv(launch::own_folder() + "/watcher", args);
  std::vector<char*> c;
  for (const auto& a : argv) c.push_back(const_cast<char*>(a.c_str()));
  c.push_back(nullptr);
  std::fflush(nullptr);
  execv(c[0], c.data());
  throw std::runtime_error(fmt::format("cannot start {}: {}", argv[0], std::strerror(errno)));
}

namespace {

// Fast DDS 2.9 and Cyclone DDS 0.10 authenticate each other (keystore.hpp orders the
// handshakes), but secured together an endpoint made after the handshakes (a robot agent's
// command reader, made once it knows its groups) sometimes stays unmatched, and about one run
// in four stalls for good (docs/dds-notes.md 9b, bench/probe_secure_mixed.sh).
constexpr const char* kMixedUnsecurable =
    "mixed vendors cannot run secured: Fast DDS 2.9 and Cyclone DDS 0.10 with DDS-Security "
    "lose endpoint matches between them (about one run in four stalls for good); "
    "use one vendor (cyclonedds or fastdds) for a secure run";

// SWARMFORM_TRY_SECURE_MIXED=1 lets the mix run secured anyway, to measure the problem
// (bench/probe_secure_mixed.sh) or to try newer vendor builds.
bool try_secure_mixed() {
  const char* v = std::getenv("SWARMFORM_TRY_SECURE_MIXED");
  return v && std::string(v) == "1";
}

// A process under DDS-Security: its identity and its vendor (which certificate it shows).
struct Secured {
  transport::IdentitySpec identity;
  Vendor vendor;
};

// The processes of `swarmform run`, and who they are under DDS-Security, without starting
// anything: `run` starts them, `keys --scenario` makes their identities.
struct RunProcesses {
  Scenario scenario;
  int group_agents = 0, robot_agents = 0;
  std::vector<launch::ProcessSpec> procs;
  std::vector<Secured> secured;  // procs' identities, in their order
};

RunProcesses run_processes_of(const RunOptions& o, const fs::path& dir, const fs::path& logs,
                              const std::string& security) {
  RunProcesses r;
  r.scenario = load_scenario(o.scenario);  // bad input stops here, before any process
  const Scenario& s = r.scenario;
  if (auto why = domain_problem(o.spec.domain); !why.empty())
    throw InputError("command line", "--domain", why);
  const int n = s.robots.count;
  const int robot_agents_wanted = default_robot_agents();
  // DDS-Security authenticates every pair of participants: the paper's picture of 36
  // processes is 630 handshakes, more than Cyclone DDS 0.10 completes in the start timeout on
  // two cores (docs/dds-notes.md, "Security"), so a secure run defaults to the fuller layout.
  const bool small = n <= kSmallSwarm && security.empty();
  const int per_agent =
      o.robots_per_agent.value_or(small ? 1 : (n + robot_agents_wanted - 1) / robot_agents_wanted);
  if (per_agent < 1 || per_agent > n)
    throw InputError("command line", "--robots-per-agent",
                     fmt::format("{}: must be 1..{}", per_agent, n));
  const int groups = group_count(s, o.spec.method);
  const int groups_per_agent = o.groups_per_agent.value_or(small ? 1 : groups);
  if (groups_per_agent < 1 || groups_per_agent > groups)
    throw InputError("command line", "--groups-per-agent",
                     fmt::format("{}: must be 1..{} (this run has {} group(s))", groups_per_agent,
                                 groups, groups));
  std::vector<int> all_groups(static_cast<std::size_t>(groups));
  std::iota(all_groups.begin(), all_groups.end(), 0);
  const auto group_agents = launch::group_agent_layout(all_groups, groups_per_agent);
  const std::uint64_t seed = o.seed.value_or(s.robots.seed);

  const Points starts = make_starts(s, seed);
  const std::vector<int> group_of = layout_groups(s, starts, seed, o.spec.method, per_agent > 1);
  const std::vector<std::vector<int>> layout =
      launch::robot_agent_layout(starts, group_of, per_agent);
  r.robot_agents = static_cast<int>(layout.size());
  r.group_agents = static_cast<int>(group_agents.size());
  check_participants(
      "command line", "", 1 + group_agents.size() + layout.size() + (o.watch ? 1 : 0),
      group_agents.size(), layout.size(), "--robots-per-agent", "--groups-per-agent");
  node::ProcessArgs common = common_args(o.scenario, seed, o.spec);
  common.security = security;
  // Probing fewer participant indices than the default is less discovery traffic, and faster.
  common.max_participants =
      std::min(kMaxParticipantsPerHost, 1 + r.group_agents + r.robot_agents + 8);
  int index = 0;  // mixed: processes alternate vendors
  auto add = [&](Role role, const node::ProcessArgs& a, std::string name, int id,
                 std::vector<int> groups_hosted, const std::string& log) {
    r.procs.push_back({.name = std::move(name),
                       .argv = node::to_argv(program(role), a, role),
                       .coordinator = role == Role::kCoordinator,
                       .log = log});
    r.secured.push_back(
        {{transport::identity_name(role, id), role, std::move(groups_hosted)}, a.dds});
  };
  auto args = [&] {
    node::ProcessArgs a = common;
    a.dds = vendor_of(o.spec.dds, index++);
    return a;
  };
  auto stats = [&](const std::string& name) { return (logs / (name + ".stats.json")).string(); };
  node::ProcessArgs c = args();
  c.out = dir.string();
  c.trajectory_every = checked_trajectory_every(o.trajectory_every);
  c.stats = stats("coordinator");
  add(Role::kCoordinator, c, "coordinator", 0, {}, "");
  for (const auto& hosted : group_agents) {
    node::ProcessArgs a = args();
    a.groups = format_id_ranges(hosted);
    const int g = hosted.front();
    a.stats = stats(fmt::format("group_agent_{}", g));
    add(Role::kGroupAgent, a, fmt::format("group_agent {} (groups {})", g, a.groups), g, hosted,
        (logs / fmt::format("group_agent_{}.log", g)).string());
  }
  for (int agent = 0; agent < r.robot_agents; ++agent) {
    node::ProcessArgs a = args();
    a.robots = format_id_ranges(layout[static_cast<std::size_t>(agent)]);
    a.agent = agent;
    a.stats = stats(fmt::format("robot_agent_{}", agent));
    add(Role::kRobotAgent, a, fmt::format("robot_agent {} (robots {})", agent, a.robots), agent, {},
        (logs / fmt::format("robot_agent_{}.log", agent)).string());
  }
  return r;
}

// The identities of `secured`, each once.
// and a watcher's (read-only, docs/watch.md).
std::vector<transport::IdentitySpec> identities_of(const std::vector<Secured>& secured) {
  std::vector<transport::IdentitySpec> ids;
  for (const auto& p : secured) ids.push_back(p.identity);
  ids.push_back({transport::identity_name(Role::kWatcher, 0), Role::kWatcher, {}});
  return ids;
}

// The watcher's DDS: the coordinator's (process 0), in a mixed run too, so that what it needs
// first (config, grouping, the end) comes within one vendor (watcher/main.cpp says why).
Vendor watcher_vendor(VendorMix dds) { return vendor_of(dds, 0); }

// The live view beside a run: started before the run's processes, so that it sees them come
// up, and waited for after them, so that the page can show the end. Returns its pid (0 if it
// could not start: the run goes on without it).
int start_watcher(const RunOptions& o, const Scenario& s, const std::string& security,
                  const fs::path& logs) {
  node::WatchArgs w;
  w.dds = watcher_vendor(o.spec.dds);
  w.domain = o.spec.domain;
  // The states topics from the start, unless a lock step's verdicts carry the states.
  w.groups = o.spec.clock == Clock::kLockstep && verdict_carries_states(s)
                 ? 0
                 : group_count(s, o.spec.method);
  w.port = o.watch_port;
  w.wait_s = 120;  // the run's processes start meanwhile (secure ones take long)
  w.linger_s = o.watch_linger_s;
  w.security = security;
  w.ready_file = (logs / "watcher.url").string();
  w.report = (logs / "watcher.report.json").string();
  fs::remove(w.ready_file);
  const std::string log = (logs / "watcher.log").string();
  const int pid = launch::start_beside(
      {.name = "watcher", .argv = node::to_argv(launch::own_folder() + "/watcher", w), .log = log});
  for (int waited = 0; waited < 300; ++waited) {  // 15 s
    std::ifstream ready(w.ready_file);
    std::string url;
    if (ready >> url) {
      fmt::print("live view: {}\n", url);
      return pid;
    }
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      std::ifstream text(log);
      const std::string why((std::istreambuf_iterator<char>(text)), {});
      if (WIFEXITED(status) && WEXITSTATUS(status) == kExitBadInput)
        throw InputError("command line", "--watch", "the live view cannot start: " + why);
      fmt::print(stderr, "run: the live view did not start (see {}); running without it\n", log);
      return 0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  fmt::print(stderr, "run: the live view did not start within 15 s (see {})\n", log);
  return pid;
}

// Every process's files in the key set, checked before any process starts (exit 2 naming the
// file), and the vendor mix it can run.
void check_key_set(const std::string& security, const std::vector<Secured>& secured, int domain) {
  for (const auto& p : secured)
    transport::check_identity(transport::identity_files(security, p.identity.name, p.vendor),
                              domain, transport::topics_published_by(p.identity));
}

}  // namespace

int run_distributed(const RunOptions& o) {
  if (o.secure && !o.security.empty())
    throw InputError("command line", "--secure",
                     "give --secure (a fresh key set) or --security DIR, not both");
  if ((o.secure || !o.security.empty()) && o.spec.dds == VendorMix::kMixed && !try_secure_mixed())
    throw InputError("command line", "--dds", kMixedUnsecurable);
  const std::string name = load_scenario(o.scenario).name;
  const fs::path dir = out_dir(o.out, name);
  const fs::path keys = dir / "keys";
  const std::string security = o.secure             ? fs::absolute(keys).string()
                               : o.security.empty() ? ""
                                                    : fs::absolute(o.security).string();
  const RunProcesses r = run_processes_of(o, dir, dir / "logs", security);  // checks first
  if (o.secure) {
    fs::remove_all(keys);  // fresh: never a key set of an earlier run
    transport::KeystoreOptions ko;
    ko.domain = o.spec.domain;
    transport::make_keystore(keys.string(), identities_of(r.secured), ko);
  }
  if (!security.empty()) check_key_set(security, r.secured, o.spec.domain);
  if (!security.empty() && o.watch)
    transport::check_identity(
        transport::identity_files(security, "watcher", watcher_vendor(o.spec.dds)), o.spec.domain);
  const fs::path logs = fresh_logs(dir);
  const int watcher = o.watch ? start_watcher(o, r.scenario, security, logs) : 0;
  fmt::print(
      "{}: starting {} processes on this host (1 coordinator, {} group agent(s), {} robot "
      "agent(s)), DDS {}, domain {}, clock {}{}\n",
      r.scenario.name, r.procs.size(), r.group_agents, r.robot_agents, to_string(o.spec.dds),
      o.spec.domain, to_string(o.spec.clock),
      security.empty() ? "" : ", DDS-Security (" + security + ")");
  const int code = launch_and_report(r.procs, logs, o.verbose);
  report_wire(dir, r.scenario.robots.count);
  if (watcher > 0) {
    fmt::print("  live view: shows the end for {:.0f} s more (Ctrl-C ends it)\n", o.watch_linger_s);
    std::fflush(stdout);
    launch::wait_beside(watcher);
  }
  return code;
}

std::vector<transport::IdentitySpec> run_identities(const RunOptions& o) {
  return identities_of(run_processes_of(o, "out", "out/logs", "(a key set)").secured);
}

void add_launch_options(CLI::App* cmd, LaunchOptions& o) {
  cmd->add_option("plan", o.plan, "launch plan (YAML, see deploy/README.md)")->required();
  cmd->add_option("--host", o.host, "start only this host's processes (run it on that host)");
  cmd->add_option("--out", o.out,
                  "the coordinator's output folder (default ./out/<scenario name>)");
  cmd->add_flag("--verbose", o.verbose, "say when each process ends");
}

namespace {

// The processes of a launch plan on `host` ("": every host), and every process's identity.
struct PlanProcesses {
  std::vector<launch::ProcessSpec> procs;  // those of `host`
  std::vector<Secured> secured, secured_here;
};

PlanProcesses plan_processes_of(const launch::LaunchPlan& plan, const LaunchOptions& o,
                                const fs::path& dir, const fs::path& logs) {
  const Scenario& s = plan.scenario;
  PlanProcesses r;
  std::vector<launch::ProcessSpec>& procs = r.procs;
  std::vector<std::string> peers;
  for (const auto& h : plan.hosts) peers.push_back(h.address);
  const std::uint64_t seed = plan.seed.value_or(s.robots.seed);
  const Points starts = make_starts(s, seed);
  bool shared = false;
  for (const auto& h : plan.hosts) shared = shared || h.robots_per_agent > 1;
  const std::vector<int> group_of = layout_groups(s, starts, seed, plan.spec.method, shared);
  int index = 0;
  for (const auto& h : plan.hosts) {
    const bool here = o.host.empty() || o.host == h.name;
    auto add = [&](Role role, node::ProcessArgs a, const std::string& name, const std::string& log,
                   int id, std::vector<int> groups) {
      a.dds = vendor_of(plan.spec.dds, index++);
      const Secured secured{{transport::identity_name(role, id), role, std::move(groups)}, a.dds};
      r.secured.push_back(secured);
      if (!here) return;
      r.secured_here.push_back(secured);
      std::vector<std::string> argv = node::to_argv(program(role), a, role);
      if (o.host.empty() && !h.netns.empty())
        argv.insert(argv.begin(), {"/usr/sbin/ip", "netns", "exec", h.netns});
      procs.push_back({.name = fmt::format("{} on {}", name, h.name),
                       .argv = std::move(argv),
                       .coordinator = role == Role::kCoordinator,
                       .log = log});
    };
    node::ProcessArgs common =
        common_args(plan.scenario_file, plan.seed.value_or(s.robots.seed), plan.spec);
    common.address = h.address;
    common.threads = h.threads;
    common.peers = peers;
    common.security = plan.security;
    common.twins = plan.twins;
    common.host_name = h.name;
    if (h.coordinator) {
      node::ProcessArgs a = common;
      a.out = dir.string();
      a.trajectory_every = plan.trajectory_every;
      a.stats = (logs / "coordinator.stats.json").string();
      add(Role::kCoordinator, a, "coordinator", "", 0, {});
    }
    std::vector<int> host_group_ids = h.groups;
    std::sort(host_group_ids.begin(), host_group_ids.end());
    const auto group_agents = launch::group_agent_layout(host_group_ids, h.groups_per_agent);
    for (const auto& hosted : group_agents) {
      node::ProcessArgs a = common;
      a.groups = format_id_ranges(hosted);
      a.stats = (logs / fmt::format("group_agent_{}.stats.json", hosted.front())).string();
      add(Role::kGroupAgent, a, fmt::format("group_agent {}", hosted.front()),
          (logs / fmt::format("group_agent_{}.log", hosted.front())).string(), hosted.front(),
          hosted);
    }
    // The host's robots laid out by group and place, as `swarmform run` does.
    Points host_starts;
    std::vector<int> host_groups;
    for (int id : h.robots) {
      host_starts.push_back(starts[static_cast<std::size_t>(id)]);
      host_groups.push_back(group_of[static_cast<std::size_t>(id)]);
    }
    const auto agents = launch::robot_agent_layout(host_starts, host_groups, h.robots_per_agent);
    const std::string field = fmt::format("hosts[{}].", &h - plan.hosts.data());
    check_participants(
        o.plan, h.name, agents.size() + group_agents.size() + (h.coordinator ? 1 : 0),
        group_agents.size(), agents.size(), field + "robots_per_agent", field + "groups_per_agent");
    for (const auto& agent : agents) {
      std::vector<int> ids;
      for (int k : agent) ids.push_back(h.robots[static_cast<std::size_t>(k)]);
      std::sort(ids.begin(), ids.end());
      node::ProcessArgs a = common;
      a.robots = format_id_ranges(ids);
      a.agent = ids.front();
      a.stats = (logs / fmt::format("robot_agent_{}.stats.json", ids.front())).string();
      add(Role::kRobotAgent, a, fmt::format("robot_agent {}", ids.front()),
          (logs / fmt::format("robot_agent_{}.log", ids.front())).string(), ids.front(), {});
    }
  }
  return r;
}

}  // namespace

std::vector<transport::IdentitySpec> plan_identities(const launch::LaunchPlan& plan) {
  return identities_of(plan_processes_of(plan, {}, "out", "out/logs").secured);
}

int run_launch_plan(const LaunchOptions& o) {
  const launch::LaunchPlan plan = launch::load_plan(o.plan);
  const Scenario& s = plan.scenario;
  bool found = o.host.empty();
  for (const auto& h : plan.hosts) found = found || h.name == o.host;
  if (!found)
    throw InputError(o.plan, "--host", fmt::format("no host named '{}' in the plan", o.host));
  const fs::path dir = out_dir(o.out, s.name);
  if (!plan.security.empty() && plan.spec.dds == VendorMix::kMixed && !try_secure_mixed())
    throw InputError(o.plan, "dds", kMixedUnsecurable);
  const PlanProcesses r = plan_processes_of(plan, o, dir, dir / "logs");
  // This host's identities only: a host holds the keys of its own processes.
  if (!plan.security.empty()) check_key_set(plan.security, r.secured_here, plan.spec.domain);
  const fs::path logs = fresh_logs(dir);
  fmt::print("{}: starting {} processes of {} ({}), DDS {}, domain {}{}\n", s.name, r.procs.size(),
             o.plan, o.host.empty() ? "every host" : "host " + o.host, to_string(plan.spec.dds),
             plan.spec.domain,
             plan.security.empty() ? "" : ", DDS-Security (" + plan.security + ")");
  const int code = launch_and_report(r.procs, logs, o.verbose);
  report_wire(dir, s.robots.count);  // this host's processes only, when run per host
  return code;
}

}  // namespace swarmform::cli
