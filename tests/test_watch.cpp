// The live view (watch/, watcher/): what it makes of a run's messages, checked against sums
// made here; the page and the event stream as a browser gets them; and the watcher program's
// exits and its run beside `swarmform run` (which it must not change).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "domains.hpp"
#include "process_helpers.hpp"
#include "swarmform/error.hpp"
#include "swarmform/scenario.hpp"
#include "swarmform/watch/live_view.hpp"
#include "swarmform/watch/server.hpp"

// After Eigen: glibc's resolv.h, which httplib includes, defines _res, a name Eigen uses.
#include <httplib.h>

namespace swarmform {
namespace {

namespace a = agents;
using watch::Clock;
using watch::LiveView;
using namespace std::chrono_literals;

std::vector<float> decode_floats(const std::string& b64) {
  static const std::string digits =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string bytes;
  int bits = 0;
  unsigned value = 0;  // only the low bits not yet taken matter
  for (char c : b64) {
    if (c == '=') break;
    value = ((value << 6) | static_cast<unsigned>(digits.find(c))) & 0xffffu;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes.push_back(static_cast<char>((value >> bits) & 0xff));
    }
  }
  std::vector<float> out(bytes.size() / sizeof(float));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(float));
  return out;
}

// A frame's JSON as a page gets it (the body, its goals, the closing brace).
nlohmann::json frame_json(const watch::Frame& f) {
  return nlohmann::json::parse(f.body + ",\"goals\":\"" + f.goals + "\"}");
}

struct RunMessages {
  a::Config config;
  a::GroupingMsg grouping;
  int robots = 0, groups = 0;
};

RunMessages zzu() {
  RunMessages r;
  r.config.scenario_name = "zzu";
  r.config.scenario_yaml = test::read(test::scenario("zzu.yaml"));
  const Scenario s = parse_scenario(r.config.scenario_yaml, test::scenario("zzu.yaml"));
  r.robots = s.robots.count;
  r.groups = static_cast<int>(s.patterns.size());
  for (int id = 0; id < r.robots; ++id) {
    r.grouping.group_of.push_back(id % r.groups);
    r.grouping.starts.emplace_back(id, 0);
    r.grouping.goals.emplace_back(id, 10);
  }
  return r;
}

// The states of `ids` after `step`, robot id at (id + dx, step), heading for (id, 10 + dg).
a::States states(int step, std::vector<int> ids, double dx, double dg, std::int64_t time_ns) {
  a::States s;
  s.step = step;
  s.group = 0;
  s.time_ns = time_ns;
  for (int id : ids) {
    s.robots.push_back(id);
    s.states.push_back(MovingDisk{{id + dx, static_cast<double>(step)}, {0, 0}});
    s.goals.emplace_back(id, 10 + dg);
  }
  return s;
}

std::vector<int> range(int from, int to) {
  std::vector<int> v;
  for (int i = from; i < to; ++i) v.push_back(i);
  return v;
}

TEST(LiveView, AFrameHoldsEveryRobotsLatestStateAndTheErrorOfEachGroup) {
  RunMessages run = zzu();
  run.config.clock = swarmform::Clock::kRealtime;  // the states come from the groups' copies
  LiveView view({"cyclonedds", 0, 2000ms});
  const auto t = Clock::now();
  view.take({run.config, run.grouping}, t);
  EXPECT_EQ(view.groups().size(), static_cast<std::size_t>(run.groups));
  const int half = run.robots / 2;
  // Two copies (two group agents' readers), then a late sample of an older step for robot 0.
  view.take({states(7, range(0, half), 0.5, 0, 1'000'000'000),
             states(7, range(half, run.robots), 0.5, 0, 1'200'000'000),
             states(6, {0}, 100, 0, 900'000'000)},
            t);
  const auto frame = view.make_frame(t + 1s);
  ASSERT_TRUE(frame);
  const nlohmann::json j = frame_json(*frame);
  EXPECT_EQ(j["step"], 7);
  EXPECT_EQ(j["seen"], run.robots);
  EXPECT_DOUBLE_EQ(j["published_ms"].get<double>(), 1000.0);  // the oldest new state
  const auto xy = decode_floats(j["positions"]);
  ASSERT_EQ(xy.size(), static_cast<std::size_t>(2 * run.robots));
  std::vector<double> errors(static_cast<std::size_t>(run.groups), 0.0);
  for (int id = 0; id < run.robots; ++id) {
    EXPECT_FLOAT_EQ(xy[2 * id], id + 0.5f) << id;  // robot 0's step-6 sample came too late
    EXPECT_FLOAT_EQ(xy[2 * id + 1], 7.0f);
    errors[static_cast<std::size_t>(id % run.groups)] += std::hypot(0.5, 3.0);
  }
  for (int g = 0; g < run.groups; ++g)
    EXPECT_NEAR(j["errors"][g].get<double>(), errors[static_cast<std::size_t>(g)], 1e-4);
  EXPECT_EQ(j["at_goal"], 0);
  EXPECT_EQ(view.make_frame(t + 2s), frame) << "no new state: no new frame";

  // Everyone at its goal but robot 3, 0.04 off (inside zzu's tolerance 0.05) and robot 4, 0.2.
  a::States at = states(8, range(0, run.robots), 0, 0, 2'000'000'000);
  for (auto& d : at.states) d.position = {d.position.x(), 10};
  at.states[3].position = {3.04, 10};
  at.states[4].position = {4, 10.2};
  view.take({at}, t);
  const nlohmann::json k = frame_json(*view.make_frame(t + 3s));
  EXPECT_EQ(k["at_goal"], run.robots - 1);
  EXPECT_NEAR(k["errors"][4 % run.groups].get<double>(), 0.2, 1e-4);
}

TEST(LiveView, ASingleCellLockStepIsWatchedFromTheVerdicts) {
  RunMessages run = zzu();
  LiveView view({"cyclonedds", 0, 2000ms});
  const auto t = Clock::now();
  view.take({run.config}, t);
  EXPECT_TRUE(view.groups().empty()) << "zzu has one cell: the verdicts carry every state";
  a::Verdict v;
  v.step = 4;
  v.time_ns = 3'000'000'000;
  const a::States s = states(4, range(0, run.robots), 0.25, 0, 0);
  v.robots = s.robots;
  v.states = s.states;
  v.goals = s.goals;
  // The lock step's connecting samples (States{0}, Verdict{0}) are not steps: nothing seen yet.
  a::Verdict v0;
  view.take({run.grouping, states(0, range(0, run.robots), 0.25, 0, 1), v0}, t);
  EXPECT_EQ(view.make_frame(t), nullptr) << "no step yet, so no frame";
  view.take({v}, t);
  const nlohmann::json j = frame_json(*view.make_frame(t));
  EXPECT_EQ(j["step"], 4);
  EXPECT_EQ(j["seen"], run.robots);
  EXPECT_DOUBLE_EQ(j["published_ms"].get<double>(), 3000.0);
  EXPECT_FLOAT_EQ(decode_floats(j["positions"])[2 * 5], 5.25f);
  run.config.clock =
      swarmform::Clock::kRealtime;  // realtime verdicts carry no states: read the groups'
  LiveView realtime({"cyclonedds", 0, 2000ms});
  realtime.take({run.config}, t);
  EXPECT_EQ(realtime.groups().size(), 3u);
}

TEST(LiveView, GoalsChangeTheirVersionOnlyWhenAGoalMoves) {
  const RunMessages run = zzu();
  LiveView view({"fastdds", 3, 2000ms});
  const auto t = Clock::now();
  view.take({run.config, run.grouping, states(1, range(0, run.robots), 0, 0, 1)}, t);
  const auto first = view.make_frame(t);
  view.take({states(2, range(0, run.robots), 0, 0, 2)}, t);
  const auto same = view.make_frame(t);
  EXPECT_NE(first->seq, same->seq);
  EXPECT_EQ(first->goals_version, same->goals_version);
  view.take({states(3, {5}, 0, 1, 3)}, t);  // robot 5 is sent elsewhere
  const auto moved = view.make_frame(t);
  EXPECT_NE(moved->goals_version, same->goals_version);
  EXPECT_FLOAT_EQ(decode_floats(moved->goals)[11], 11.0f);
}

TEST(LiveView, AFrameIsDueForAWholeStepAndItsLagCountsOnlyTheStatesItShows) {
  const RunMessages run = zzu();
  LiveView view({"cyclonedds", 0, 2000ms});
  const auto t = Clock::now();
  const int half = run.robots / 2;
  view.take({run.config, run.grouping, states(1, range(0, half), 0, 0, 1'000'000'000)}, t);
  EXPECT_FALSE(view.frame_due(t + 10ms, 33ms)) << "half a step, just come: wait for the rest";
  EXPECT_TRUE(view.frame_due(t + 40ms, 33ms)) << "half a step that waited: show it";
  view.take({states(1, range(half, run.robots), 0, 0, 1'100'000'000)}, t + 5ms);
  EXPECT_TRUE(view.frame_due(t + 5ms, 33ms)) << "the whole step is in";
  EXPECT_DOUBLE_EQ(frame_json(*view.make_frame(t + 5ms))["published_ms"].get<double>(), 1000.0);
  EXPECT_FALSE(view.frame_due(t + 1s, 33ms)) << "nothing new";

  // Step 2's first half, then the whole of step 3 before a frame: step 2 is never shown, so
  // the frame's publication time is step 3's.
  view.take({states(2, range(0, half), 0, 0, 2'000'000'000)}, t + 10ms);
  view.take({states(3, range(0, run.robots), 0, 0, 3'000'000'000)}, t + 20ms);
  EXPECT_DOUBLE_EQ(frame_json(*view.make_frame(t + 20ms))["published_ms"].get<double>(), 3000.0);
  // Only robot 0 new: the frame's time is its state's, not that of robots shown before.
  view.take({states(4, {0}, 0, 0, 4'000'000'000)}, t + 30ms);
  EXPECT_FALSE(view.frame_due(t + 30ms, 33ms)) << "one robot of step 4";
  EXPECT_DOUBLE_EQ(frame_json(*view.make_frame(t + 70ms))["published_ms"].get<double>(), 4000.0);
}

TEST(LiveView, TheStatusSaysHowTheRunEnded) {
  const RunMessages run = zzu();
  const auto t = Clock::now();
  auto ended = [&](a::Control c) {
    LiveView view({"cyclonedds", 0, 2000ms});
    EXPECT_EQ(view.status()["state"], "waiting");
    view.take({run.config}, t);
    EXPECT_EQ(view.status()["state"], "running");
    c.stop = true;
    view.take({c}, t);
    return view.status();
  };
  const auto formed = ended({.step = 175, .formed = true, .failure = ""});
  EXPECT_EQ(formed["state"], "ended");
  EXPECT_TRUE(formed["formed"]);
  EXPECT_EQ(formed["end_step"], 174);
  EXPECT_EQ(ended({.step = 0, .failure = "robot agent 3 lost: silent for 2.0 s"})["reason"],
            "robot agent 3 lost: silent for 2.0 s");
  EXPECT_NE(ended({.step = 901, .failure = ""})["reason"].get<std::string>().find("step limit"),
            std::string::npos);

  // The coordinator heard, then silent past lost_after: the run is over for the watcher.
  LiveView view({"cyclonedds", 0, 2000ms});
  view.take({a::Heartbeat{a::Role::kCoordinator, 0, 12, 1, a::Liveness::kRunning, "h"}}, t);
  view.tick(t + 1500ms);
  EXPECT_EQ(view.status()["state"], "running");
  view.tick(t + 2500ms);
  EXPECT_EQ(view.status()["state"], "ended");
  EXPECT_NE(view.status()["reason"].get<std::string>().find("coordinator fell silent"),
            std::string::npos);
}

TEST(LiveView, TheProcessTableListsRoleIdHostAndFreshness) {
  LiveView view({"cyclonedds", 0, 2000ms});
  const auto t = Clock::now();
  view.take({a::Heartbeat{a::Role::kRobotAgent, 4, 9, 3, a::Liveness::kRunning, "b"},
             a::Heartbeat{a::Role::kCoordinator, 0, 10, 3, a::Liveness::kRunning, "a"}},
            t);
  view.take({a::Heartbeat{a::Role::kRobotAgent, 4, 11, 4, a::Liveness::kFinished, "b"}},
            t + 1000ms);
  const auto rows = view.procs(t + 2500ms)["procs"];
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["role"], "coordinator");
  EXPECT_EQ(rows[0]["host"], "a");
  EXPECT_FALSE(rows[0]["fresh"]);  // heard 2.5 s ago
  EXPECT_EQ(rows[1]["role"], "robot agent");
  EXPECT_EQ(rows[1]["id"], 4);
  EXPECT_EQ(rows[1]["step"], 11);
  EXPECT_EQ(rows[1]["state"], "finished");
  EXPECT_TRUE(rows[1]["fresh"]);
}

// Reads the event stream until `until` is in it (or 5 s pass).
std::string read_events(int port, const std::string& until) {
  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(5, 0);
  std::string text;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  client.Get("/events", [&](const char* data, std::size_t n) {
    text.append(data, n);
    return text.find(until) == std::string::npos && std::chrono::steady_clock::now() < deadline;
  });
  return text;
}

TEST(LiveServer, ServesThePageTheStatusAndTheEventStream) {
  const RunMessages run = zzu();
  LiveView view({"cyclonedds", 0, 2000ms});
  watch::LiveServer server(view, {0, 30});
  ASSERT_GT(server.port(), 0);
  httplib::Client client("127.0.0.1", server.port());
  const auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<canvas"), std::string::npos);
  EXPECT_NE(page->body.find("swarmformLive"), std::string::npos);
  const auto status = client.Get("/api/status");
  ASSERT_TRUE(status);
  EXPECT_EQ(nlohmann::json::parse(status->body)["state"], "waiting");

  view.take({run.config, run.grouping, states(3, range(0, run.robots), 0, 0, 5)}, Clock::now());
  server.pump(Clock::now());
  const std::string events = read_events(server.port(), "event: frame");
  const auto setup = events.find("event: setup"), frame = events.find("event: frame");
  ASSERT_NE(setup, std::string::npos) << events.substr(0, 300);
  ASSERT_NE(frame, std::string::npos) << events.substr(0, 300);
  EXPECT_LT(setup, frame) << "the page learns the room before the robots";
  const auto line = events.find("data: ", frame) + 6;
  const auto j = nlohmann::json::parse(events.substr(line, events.find('\n', line) - line));
  EXPECT_EQ(j["step"], 3);
  EXPECT_EQ(decode_floats(j["goals"]).size(), static_cast<std::size_t>(2 * run.robots));

  EXPECT_EQ(client.Post("/api/page", R"({"fps": 58.5})", "application/json")->status, 204);
  EXPECT_DOUBLE_EQ(server.page_report()["fps"].get<double>(), 58.5);
  EXPECT_EQ(client.Post("/api/page", "not json", "application/json")->status, 400);
}

TEST(LiveServer, FramesFollowWholeStepsAtMostFpsOnAverage) {
  const RunMessages run = zzu();
  LiveView view({"cyclonedds", 0, 2000ms});
  watch::LiveServer server(view, {0, 30});
  const auto t = Clock::now();
  view.take({run.config, run.grouping}, t);
  // A whole step every 2 ms for a second: at most 30 frames and the 2 saved at the start.
  int frames = 0;
  std::uint64_t seq = 0;
  for (int k = 1; k <= 500; ++k) {
    const auto now = t + k * 2ms;
    view.take({states(k, range(0, run.robots), 0, 0, k)}, now);
    server.pump(now);
    if (const auto f = view.last_frame(); f && f->seq != seq) {
      seq = f->seq;
      ++frames;
    }
  }
  EXPECT_GE(frames, 29);
  EXPECT_LE(frames, 32);
  // A step every 50 ms (slower than 30 fps): each gets its frame at once.
  for (int k = 501; k <= 520; ++k) {
    const auto now = t + 1s + (k - 500) * 50ms;
    view.take({states(k, range(0, run.robots), 0, 0, k)}, now);
    server.pump(now);
    ASSERT_EQ(frame_json(*view.last_frame())["step"], k) << "a whole step waits for nothing";
  }
}

TEST(LiveServer, APortInUseIsBadInputNamingThePort) {
  LiveView view({"cyclonedds", 0, 2000ms});
  watch::LiveServer first(view, {0, 30});
  try {
    watch::LiveServer second(view, {first.port(), 30});
    FAIL() << "two servers on port " << first.port();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--port"), std::string::npos) << e.what();
  }
  EXPECT_THROW(watch::LiveServer(view, {0, 0}), InputError);
}

// ------------------------------------------------------------------ the watcher program

TEST(Watcher, NoRunOnTheDomainIsExit1NamingIt) {
  const auto r = test::shell(test::cli() + " watch --domain " +
                             std::to_string(test_domain::kWatchNoRun) + " --wait 2");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("no run on domain " + std::to_string(test_domain::kWatchNoRun)),
            std::string::npos)
      << r.output;
}

TEST(Watcher, BadOptionsAreExit2NamingTheOption) {
  LiveView view({"cyclonedds", 0, 2000ms});
  watch::LiveServer taken(view, {0, 30});
  const std::string domain = " --domain " + std::to_string(test_domain::kWatchNoRun) + " ";
  for (const auto& [args, option] : std::vector<std::pair<std::string, std::string>>{
           {"--port " + std::to_string(taken.port()), "--port"},
           {"--fps 500", "--fps"},
           {"--host a", "--host"},
           {"--wait 0", "--wait"},
           {"--plan /nonexistent/plan.yaml --host a", "plan.yaml"},
           {"--security /nonexistent/keys", "/nonexistent/keys"}}) {
    const auto r = test::shell(test::cli() + " watch" + domain + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(option), std::string::npos) << args << ": " << r.output;
  }
}

// `swarmform run --watch` with DDS `dds` (and more options): the watcher's report, after
// checking that the run was the simulator's, step for step (a watcher only reads).
// `run --watch` of ZZU with `options`; a lock step's trajectory must be sim's.
nlohmann::json watched_run(const std::string& name, const std::string& options, int domain,
                           bool lockstep = true) {
  const test::fs::path dir = test::temp_dir("watch_" + name), sim_dir = test::temp_dir("watch_sim");
  const auto r = test::shell(test::cli() + " run " + test::scenario("zzu.yaml") +
                             " --watch --watch-linger 1 --domain " + std::to_string(domain) +
                             " --out " + dir.string() + " " + options);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.rfind("live view: http://127.0.0.1:", 0), 0u) << "the address first:\n"
                                                                   << r.output;
  if (lockstep) {
    EXPECT_EQ(test::shell(test::cli() + " sim " + test::scenario("zzu.yaml") + " --out " +
                          sim_dir.string())
                  .code,
              0);
    EXPECT_EQ(test::read(dir / "trajectory.csv"), test::read(sim_dir / "trajectory.csv"));
  }
  auto report = nlohmann::json::parse(test::read(dir / "logs/watcher.report.json"), nullptr, false);
  report["run"] = nlohmann::json::parse(test::read(dir / "report.json"), nullptr, false);
  report["dir"] = dir.string();
  const auto at = r.output.find("starting ");  // "zzu: starting 13 processes on this host"
  report["started"] = at == std::string::npos ? -1 : std::stoi(r.output.substr(at + 9));
  return report;
}

void expect_whole_run_seen(const nlohmann::json& report) {
  EXPECT_EQ(report["status"]["state"], "ended");
  EXPECT_TRUE(report["status"]["formed"]);
  EXPECT_EQ(report["status"]["end_step"], report["run"]["steps"]);
  EXPECT_EQ(report["status"]["seen"], 32);
  EXPECT_EQ(report["status"]["processes"], report["started"]) << "every process in the table";
  EXPECT_GT(report["status"]["lag_ms"]["frames"], 0) << "frames made for the page";
}

TEST(Watcher, BesideARunOfEachVendorItSeesTheEndAndChangesNothing) {
  const auto cyclone = watched_run("cyclonedds", "--dds cyclonedds", test_domain::kWatchRun);
  expect_whole_run_seen(cyclone);
  EXPECT_EQ(cyclone["started"], 36);
  // 36 processes each: a run of fewer, faster ones is over in half a second, before a watcher
  // has matched every process (docs/watch.md, "Limits").
  expect_whole_run_seen(watched_run("fastdds", "--dds fastdds", test_domain::kWatchRun));
  expect_whole_run_seen(watched_run("mixed", "--dds mixed", test_domain::kWatchRun));
}

TEST(Watcher, JoinsASecuredRunWithItsOwnReadOnlyIdentity) {
  const auto report = watched_run("secure", "--secure", test_domain::kWatchSecure);
  expect_whole_run_seen(report);
  // Its grant lets it subscribe and publish nothing.
  const std::string permissions =
      test::read(test::fs::path(report["dir"].get<std::string>()) / "keys/watcher/permissions.xml");
  EXPECT_EQ(permissions.find("<publish>"), std::string::npos) << permissions;
  EXPECT_NE(permissions.find("<topic>swarmform_states_*</topic>"), std::string::npos);
  // Fast DDS, secured: a realtime run (9 s) is seen whole, process table and all. (A lock step
  // over in a second can end before its handshakes with every process: docs/watch.md.)
  expect_whole_run_seen(watched_run("secure_fastdds", "--secure --dds fastdds --clock realtime",
                                    test_domain::kWatchSecure, false));
}

}  // namespace
}  // namespace swarmform
