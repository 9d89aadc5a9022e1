// The realtime clock as a user runs it, over DDS: every process acts each dt of wall time on
// what it has heard. Whatever the age of its data, no two robots touch; the recorded
// trajectory is what the robots did (it passes sim's kinematic checks); the report gives the
// age of the data each role acted on and how far the run fell behind the wall clock.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <vector>

#include "domains.hpp"
#include "process_helpers.hpp"

using namespace swarmform::test;
namespace td = swarmform::test_domain;

namespace {

struct Limits {
  double max_speed, max_accel, dt, radius;
};
constexpr Limits kRadius1{2.0, 4.0, 0.05, 1.0};  // zzu.yaml, realtime500.yaml
constexpr Limits kUncc{1.0, 2.0, 0.05, 0.25};    // uncc600.yaml

struct Row {
  double x, y, vx, vy;
};

// trajectory.csv by step, then by robot.
std::map<int, std::vector<Row>> read_trajectory(const fs::path& file) {
  std::map<int, std::vector<Row>> steps;
  std::ifstream f(file);
  std::string line;
  std::getline(f, line);  // step,time,robot,group,x,y,vx,vy
  while (std::getline(f, line)) {
    int step = 0, robot = 0, group = 0;
    double time = 0;
    Row r{};
    if (std::sscanf(line.c_str(), "%d,%lf,%d,%d,%lf,%lf,%lf,%lf", &step, &time, &robot, &group,
                    &r.x, &r.y, &r.vx, &r.vy) != 8)
      continue;
    auto& rows = steps[step];
    if (rows.size() <= static_cast<std::size_t>(robot)) rows.resize(robot + 1);
    rows[static_cast<std::size_t>(robot)] = r;
  }
  return steps;
}

// The least distance between a + t u and b + t w for t in [0, 1].
double closest_approach(double ax, double ay, double ux, double uy, double bx, double by, double wx,
                        double wy) {
  const double dx = bx - ax, dy = by - ay, rx = wx - ux, ry = wy - uy;
  const double rr = rx * rx + ry * ry;
  const double t = rr > 0 ? std::clamp(-(dx * rx + dy * ry) / rr, 0.0, 1.0) : 0.0;
  return std::hypot(dx + t * rx, dy + t * ry);
}

// What `swarmform sim` guarantees, checked on every pair of consecutive recorded steps: speed
// and acceleration limits, p(k) - p(k-1) = v(k) dt, and no two robots closer than 2r at any
// time of the step. Returns the number of steps checked.
int expect_physical(const fs::path& dir, const Limits& l) {
  const auto steps = read_trajectory(dir / "trajectory.csv");
  int checked = 0;
  for (auto it = steps.begin(); std::next(it) != steps.end(); ++it) {
    const auto next = std::next(it);
    if (next->first != it->first + 1) continue;
    const auto& a = it->second;
    const auto& b = next->second;
    EXPECT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < b.size(); ++i) {
      const double speed = std::hypot(b[i].vx, b[i].vy);
      const double dv = std::hypot(b[i].vx - a[i].vx, b[i].vy - a[i].vy);
      const double slip =
          std::hypot(b[i].x - a[i].x - b[i].vx * l.dt, b[i].y - a[i].y - b[i].vy * l.dt);
      EXPECT_LE(speed, l.max_speed * (1 + 1e-9)) << "robot " << i << " step " << next->first;
      EXPECT_LE(dv, l.max_accel * l.dt * (1 + 1e-9)) << "robot " << i << " step " << next->first;
      EXPECT_LE(slip, 1e-9) << "robot " << i << " step " << next->first
                            << ": p(k) - p(k-1) != v(k) dt";
      if (speed > l.max_speed * (1 + 1e-9) || dv > l.max_accel * l.dt * (1 + 1e-9) || slip > 1e-9)
        return checked;
    }
    const double near = 2 * l.radius + 2 * l.max_speed * l.dt;
    for (std::size_t i = 0; i < b.size(); ++i)
      for (std::size_t j = i + 1; j < b.size(); ++j) {
        if (std::abs(a[i].x - a[j].x) > near || std::abs(a[i].y - a[j].y) > near) continue;
        const double d = closest_approach(a[i].x, a[i].y, b[i].x - a[i].x, b[i].y - a[i].y, a[j].x,
                                          a[j].y, b[j].x - a[j].x, b[j].y - a[j].y);
        if (d < 2 * l.radius) {
          ADD_FAILURE() << "robots " << i << " and " << j << " came within " << d << " during step "
                        << next->first;
          return checked;
        }
      }
    ++checked;
  }
  return checked;
}

// A copy of scenarios/`name` in `dir` with each (from, to) replaced once, its data files named by
// absolute path (they stay where they are).
fs::path edited_scenario(const std::string& name, const fs::path& dir,
                         const std::vector<std::pair<std::string, std::string>>& edits) {
  fs::create_directories(dir);
  std::string yaml = read(scenario(name));
  for (const auto& [from, to] : edits) {
    const auto at = yaml.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) yaml.replace(at, from.size(), to);
  }
  const fs::path data = fs::path(scenario(name)).parent_path();
  for (auto at = yaml.find("file: "); at != std::string::npos; at = yaml.find("file: ", at + 1))
    if (yaml[at + 6] != '/') yaml.insert(at + 6, data.string() + "/");
  const fs::path file = dir / fs::path(name).filename();
  std::ofstream(file) << yaml;
  return file;
}

nlohmann::json report_of(const fs::path& dir) {
  return nlohmann::json::parse(read(dir / "report.json"));
}

}  // namespace

TEST(Realtime, ZzuFormsWithoutContactAndRecordsWhatTheRobotsDid) {
  const fs::path dir = temp_dir("realtime");
  const Result r = shell(cli() + " run " + scenario("zzu.yaml") +
                         " --clock realtime --dds mixed --robots-per-agent 4 --groups-per-agent 2" +
                         " --domain " + std::to_string(td::kRealtime) + " --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto report = report_of(dir);
  EXPECT_TRUE(report["formed"].get<bool>());
  EXPECT_EQ(report["clock"], "realtime");
  EXPECT_EQ(report["contacts"], 0);
  EXPECT_GE(report["min_robot_distance"].get<double>(), 2.0);
  const int steps = report["steps"];
  EXPECT_EQ(expect_physical(dir, kRadius1), steps) << "every step is recorded and checked";
  // The age of what each role acted on, in steps and ms.
  for (const char* role : {"coordinator", "group agent", "robot agent"}) {
    ASSERT_TRUE(report["data_age"].contains(role)) << report["data_age"];
    EXPECT_LE(report["data_age"][role]["steps"]["median"].get<int>(), 3) << role;
    EXPECT_GT(report["data_age"][role]["ms"]["max"].get<int>(), 0) << role;
  }
  EXPECT_NE(r.output.find("data age (p50/p95/max)"), std::string::npos) << r.output;
  EXPECT_EQ(processes_on_domain(td::kRealtime), 0);
}

// The dense letters of UNCC-600 on the wall clock: they form as in the lock step (the
// synchronized arrival and the settling radii need nothing but the grouping and the heard
// states), and where they stall (the test variant, which keeps the plan's assignment) the
// coordinator's stall breaking reaches the robot agents while they step on their own clocks.
TEST(Realtime, DenseLettersFormAndStallsAreBroken) {
  const fs::path dir = temp_dir("realtime_dense");
  const std::string domain = " --domain " + std::to_string(td::kRealtimeDense);
  Result r = shell(cli() + " run " + scenario("uncc600.yaml") + " --clock realtime" + domain +
                   " --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  auto report = report_of(dir);
  EXPECT_TRUE(report["formed"].get<bool>());
  EXPECT_EQ(report["contacts"], 0);
  EXPECT_LE(report["sim_time_s"].get<double>(), 12.0);
  EXPECT_EQ(expect_physical(dir, kUncc), report["steps"].get<int>());
  // The stalling variant, cut at step 300 (its first stalls come after step 250).
  const fs::path short_dir = temp_dir("realtime_stalls");
  const fs::path copy = edited_scenario("tests/uncc600_short.yaml", short_dir,
                                        {{"max_steps: 450", "max_steps: 300"}});
  r = shell(cli() + " run " + copy.string() + " --clock realtime" + domain + " --out " +
            short_dir.string());
  EXPECT_EQ(r.code, 1) << r.output;  // the step limit, by design
  report = report_of(short_dir);
  EXPECT_GT(report["stalls"].get<int>(), 0) << r.output;
  EXPECT_EQ(report["contacts"], 0);
  EXPECT_EQ(processes_on_domain(td::kRealtimeDense), 0);
}

// Ten robot agents of 50 robots: robots of different agents meet at every border, each acting
// on the other's state as last heard.
TEST(Realtime, FiveHundredRobotsOverDdsNeverTouch) {
  const fs::path dir = temp_dir("realtime500");
  const Result r = shell(cli() + " run " + scenario("tests/realtime500.yaml") +
                         " --clock realtime --robots-per-agent 50 --domain " +
                         std::to_string(td::kRealtime500) + " --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto report = report_of(dir);
  EXPECT_TRUE(report["formed"].get<bool>());
  EXPECT_EQ(report["contacts"], 0);
  const int steps = report["steps"];
  EXPECT_EQ(expect_physical(dir, kRadius1), steps);
#ifndef __SANITIZE_ADDRESS__  // the sanitizers slow every process several times
  EXPECT_LE(report["data_age"]["robot agent"]["steps"]["p95"].get<int>(), 3);
#endif
  EXPECT_EQ(processes_on_domain(td::kRealtime500), 0);
}

// A robot agent stopped (SIGSTOP) for 1 s, below --lost-after, while its neighbours move: they
// see its robots' states age and keep clear of everywhere they could be; it then catches up.
TEST(Realtime, NeighboursOfAStoppedRobotAgentNeverTouchIt) {
  const int domain = td::kRealtimeStopped;
  const fs::path dir = temp_dir("realtime_stopped");
  Background run("run " + scenario("zzu.yaml") +
                     " --clock realtime --robots-per-agent 4 --domain " + std::to_string(domain) +
                     " --out " + dir.string(),
                 dir);
  const auto start = std::chrono::steady_clock::now();
  while (!run.says("robots at their goals") && std::chrono::steady_clock::now() - start < 60s)
    std::this_thread::sleep_for(20ms);
  ASSERT_TRUE(run.says("robots at their goals")) << read(run.log);
  const std::string agent = "'robot_agent.*--domai[n] " + std::to_string(domain) + " .*--agent 2$'";
  ASSERT_EQ(shell("pkill -STOP -f -- " + agent).code, 0) << "no such process";
  std::this_thread::sleep_for(1s);
  ASSERT_EQ(shell("pkill -CONT -f -- " + agent).code, 0);
  ASSERT_EQ(run.wait_exit(60s), 0) << read(run.log);
  const auto report = report_of(dir);
  EXPECT_TRUE(report["formed"].get<bool>());
  EXPECT_EQ(report["contacts"], 0);
  EXPECT_EQ(expect_physical(dir, kRadius1), report["steps"].get<int>());
  // The stop shows: its robots' states were up to a second old, and it fell behind.
  EXPECT_GE(report["data_age"]["robot agent"]["steps"]["max"].get<int>(), 15) << report["data_age"];
  EXPECT_GE(report["behind"]["robot agent"]["max"].get<int>(), 15) << report["behind"];
  EXPECT_EQ(processes_on_domain(domain), 0);
}

// A time step far shorter than this machine can step 36 processes in: the run falls behind
// the wall clock and says so, and still no robot touches another.
TEST(Realtime, OverloadedRunReportsItsLag) {
  const fs::path dir = temp_dir("realtime_overload");
  const fs::path file =
      edited_scenario("zzu.yaml", dir,
                      {{"  dt: 0.05", "  dt: 0.001"}, {"  max_steps: 20000", "  max_steps: 1500"}});
  const Result r =
      shell(cli() + " run " + file.string() + " --clock realtime --domain " +
            std::to_string(td::kRealtimeOverload) + " --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 1) << r.output;  // the step limit: 1.5 s of simulated time cannot form it
  EXPECT_NE(r.output.find("behind the wall clock"), std::string::npos) << r.output;
  const auto report = report_of(dir / "out");
  EXPECT_GT(report["behind"]["robot agent"]["p95"].get<int>(), 3) << report["behind"];
  EXPECT_EQ(report["contacts"], 0);
  EXPECT_EQ(expect_physical(dir / "out", Limits{2.0, 4.0, 0.001, 1.0}), report["steps"].get<int>());
  EXPECT_EQ(processes_on_domain(td::kRealtimeOverload), 0);
}
