// The watcher of a distributed run: a read-only DDS participant that serves the live view
// on 127.0.0.1 (docs/watch.md). It writes nothing to DDS, reads the robots' states best
// effort, and runs at a lower CPU priority than the run: a watcher that falls behind loses
// frames, never steps. Exit codes: 0 (the run seen to its end, or Ctrl-C), 1 (no run heard
// within --wait), 2 (bad options: a port in use, a bad key set).
#include <fmt/format.h>
#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "swarmform/cells.hpp"
#include "swarmform/error.hpp"
#include "swarmform/launch/plan.hpp"
#include "swarmform/node/options.hpp"
#include "swarmform/node/process.hpp"
#include "swarmform/transport/dds_bus.hpp"
#include "swarmform/watch/live_view.hpp"
#include "swarmform/watch/server.hpp"

using namespace swarmform;

namespace {

std::atomic<bool> g_interrupted{false};
constexpr auto kBeat = std::chrono::milliseconds(5);
extern "C" void watcher_on_signal(int) { g_interrupted.store(true); }

// The bus options: the command line's, or a launch plan's network as one of its hosts.
transport::BusOptions bus_options(node::WatchArgs& a) {
  int groups = a.groups;
  NetworkSpec network;
  network.address = a.address;
  network.peers = a.peers;
  network.max_participants_per_host = a.max_participants;
  if (!a.plan.empty()) {
    const launch::LaunchPlan plan = launch::load_plan(a.plan);
    const launch::HostPlan* host = nullptr;
    for (const auto& h : plan.hosts)
      if (h.name == a.host) host = &h;
    if (!host)
      throw InputError(a.plan, "--host",
                       a.host.empty() ? "a plan needs the host this watcher runs on"
                                      : fmt::format("no host named '{}' in the plan", a.host));
    a.domain = plan.spec.domain;
    groups = plan.spec.clock == Clock::kLockstep && verdict_carries_states(plan.scenario)
                 ? 0  // the verdicts carry the states
                 : group_count(plan.scenario, plan.spec.method);
    // Mixed: the coordinator's vendor (process 0), so that the config, the grouping, the end
    // and the coordinator's heartbeat reach it within one vendor. A Cyclone DDS watcher of a
    // mixed plan across namespaces missed the (Fast DDS) coordinator for a whole run in 4 of 10.
    a.dds = vendor_of(plan.spec.dds, 0);
    network.address = host->address;
    network.peers.clear();
    for (const auto& h : plan.hosts) network.peers.push_back(h.address);
    if (a.security.empty()) a.security = plan.security;
  } else if (!a.host.empty()) {
    throw InputError("command line", "--host", "names a host of a launch plan: give --plan too");
  }
  if (a.groups < 0 || a.groups > transport::kMaxWatchedGroups)
    throw InputError("command line", "--groups",
                     fmt::format("{}: must be 0..{}", a.groups, transport::kMaxWatchedGroups));
  if (network.peers.empty()) network.peers = {network.address};
  if (auto why = domain_problem(a.domain); !why.empty())
    throw InputError("command line", "--domain", why);
  if (auto why = network_problem(network); !why.empty())
    throw InputError("command line", "--address, --peers or --max-participants", why);
  if (!(a.wait_s >= 1 && a.wait_s <= 3600))
    throw InputError("command line", "--wait", "must be 1..3600 seconds");
  if (!(a.lost_after_s >= 0.5 && a.lost_after_s <= 600))
    throw InputError("command line", "--lost-after", "must be 0.5..600 seconds");
  auto o =
      transport::BusOptions::for_role(agents::Role::kWatcher, "watcher", a.dds, a.domain, network);
  // Its states readers made with the participant, before it matches anyone: secured Fast
  // DDS 2.9 across hosts never matched them when made later, once the config had come.
  o.groups = groups;
  if (!a.security.empty())
    o.security = {a.security, a.identity.empty() ? std::string("watcher") : a.identity};
  return o;
}

// Nice 10 for every thread of this process, the DDS stack's receive threads among them (on
// Linux a nice value is a thread's own, and they were made before). SCHED_IDLE cost the run
// no less (docs/results.md) and made the page's latency at 10,000 robots worse.
void lower_priority() {
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task"))
    setpriority(PRIO_PROCESS, static_cast<id_t>(std::stoi(task.path().filename().string())), 10);
}

void write_report(const std::string& path, const watch::LiveView& view,
                  const watch::LiveServer& server) {
  const nlohmann::json j{{"status", view.summary()},
                         {"procs", view.procs(watch::Clock::now())["procs"]},
                         {"frames_sent", server.frames_sent()},
                         {"page", server.page_report()}};
  std::ofstream f(path);
  f << j.dump(1) << "\n";
  if (!f) throw InputError(path, "--report", "cannot write the file");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarmform watcher: a live view of a run in the browser (reads, never writes)",
               "watcher"};
  node::WatchArgs args;
  node::add_watch_options(app, args);
  node::exit_now(node::guarded_main(app, argc, argv, [&]() -> int {
    transport::BusOptions options = bus_options(args);
    transport::validate(options);  // the key set, before the port is taken
    watch::LiveView view({std::string(to_string(args.dds)), args.domain,
                          std::chrono::milliseconds(static_cast<int>(args.lost_after_s * 1000))});
    watch::LiveServer server(view, {args.port, args.fps});
    std::signal(SIGINT, watcher_on_signal);
    std::signal(SIGTERM, watcher_on_signal);
    auto bus = transport::open_bus(options);
    fmt::print("live view: {} (domain {}, {})\n", server.url(), args.domain, to_string(args.dds));
    std::fflush(stdout);
    if (!args.ready_file.empty()) std::ofstream(args.ready_file) << server.url() << "\n";

    const auto start = watch::Clock::now();
    std::optional<watch::Clock::time_point> ended;
    bool reniced = false;
    std::map<std::size_t, watch::Clock::duration> first_heard;  // by message kind
    bool following = false;
    while (!g_interrupted.load()) {
      // A fixed beat, not a wake-up per sample: a lock step delivers thousands of states a
      // second, and waking for each cost the run a tenth of its rate on two cores.
      std::this_thread::sleep_for(kBeat);
      const auto now = watch::Clock::now();
      const auto messages = bus->receive();
      for (const auto& m : messages) first_heard.try_emplace(m.index(), now - start);
      view.take(messages, now);
      if (!following)
        if (const auto groups = view.groups(); !groups.empty()) {
          for (int g : groups) bus->follow_group(g);
          following = true;
        }
      view.tick(now);
      server.pump(now);
      // Once the run steps, the run's processes go first on a busy host: a watcher behind
      // loses frames. Not before: secured, its handshakes (CPU-bound crypto) would come last
      // and it would miss the run's start.
      if (!reniced && view.last_frame()) {
        lower_priority();
        reniced = true;
      }
      if (!view.heard_run() && now - start > std::chrono::duration<double>(args.wait_s)) {
        fmt::print(stderr,
                   "watcher: no run on domain {} ({}): nothing heard from a coordinator for "
                   "{:.0f} s; is a run on this domain, DDS vendor, network and key set?\n",
                   args.domain, to_string(args.dds), args.wait_s);
        node::exit_now(kExitNotFormed);
      }
      if (!ended && view.state() == watch::RunState::kEnded) {
        ended = now;
        const auto s = view.status();
        fmt::print("watcher: the run ended at step {}: {}\n", s["end_step"].get<int>(),
                   s["formed"].get<bool>() ? "formed" : s["reason"].get<std::string>());
        std::fflush(stdout);
      }
      if (ended && args.linger_s >= 0 &&
          now - *ended >= std::chrono::duration<double>(args.linger_s))
        break;
    }
    server.pump(watch::Clock::now() + std::chrono::hours(1));  // the last states, as a frame
    // When each kind of message first came: a watcher that joins late says so here.
    const char* kinds[] = {"config",  "hello",  "grouping",  "plan",    "control",
                           "command", "states", "heartbeat", "verdict", "interest"};
    std::string heard;
    for (const auto& [kind, after] : first_heard)
      heard += fmt::format("{}{} {:.2f} s", heard.empty() ? "" : ", ", kinds[kind],
                           std::chrono::duration<double>(after).count());
    fmt::print("watcher: first heard (after its start): {}\n", heard.empty() ? "nothing" : heard);
    rusage use{};
    getrusage(RUSAGE_SELF, &use);
    fmt::print("watcher: {:.2f} s of CPU ({:.2f} s user) in {:.1f} s\n",
               use.ru_utime.tv_sec + use.ru_stime.tv_sec +
                   (use.ru_utime.tv_usec + use.ru_stime.tv_usec) / 1e6,
               use.ru_utime.tv_sec + use.ru_utime.tv_usec / 1e6,
               std::chrono::duration<double>(watch::Clock::now() - start).count());
    if (const auto page = server.page_report(); !page.is_null())
      fmt::print("watcher: the page drew {} fps ({} ms a frame), latency p95 {} ms\n",
                 page.value("fps", 0.0), page.value("draw_ms", 0.0),
                 page.contains("latency_ms") ? page["latency_ms"].value("p95", 0.0) : 0.0);
    if (!args.report.empty()) write_report(args.report, view, server);
    return kExitDone;
  }));
}
