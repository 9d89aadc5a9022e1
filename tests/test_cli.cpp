// The `swarmform` program as a user runs it: exit codes, messages and plan.json.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

struct Result {
  int code;
  std::string output;  // stdout and stderr
};

Result run(const std::string& args) {
  const std::string cmd = std::string(SWARMFORM_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string scenario(const std::string& name) {
  return std::string(SWARMFORM_SOURCE_DIR) + "/scenarios/" + name;
}

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("swarmform_cli_" + name);
  fs::remove_all(dir);
  return dir;
}

}  // namespace

TEST(Cli, PlanWritesPlanJson) {
  const fs::path out = temp_dir("plan");
  const Result r = run("plan " + scenario("zzu.yaml") + " --seed 3 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("group 2 -> U"), std::string::npos) << r.output;
  std::ifstream f(out / "plan.json");
  const auto j = nlohmann::json::parse(f);
  EXPECT_EQ(j["scenario"], "zzu");
  EXPECT_EQ(j["method"], "grouped");
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["starts"].size(), 32u);
  ASSERT_EQ(j["groups"].size(), 3u);
  for (const char* key : {"grouping_time_s", "pattern_time_s"}) EXPECT_GE(j[key].get<double>(), 0);
  std::size_t robots = 0;
  for (const auto& g : j["groups"]) {
    for (const char* key :
         {"id", "pattern", "robots", "goals", "pattern_points", "alpha", "offset", "cost"})
      EXPECT_TRUE(g.contains(key)) << key;
    EXPECT_EQ(g["robots"].size(), g["goals"].size());
    robots += g["robots"].size();
  }
  EXPECT_EQ(robots, 32u);
  fs::remove_all(out);
}

TEST(Cli, PlanDealsTheRobotsOutToRobotHostsAsWholeGroups) {
  const fs::path out = temp_dir("robot_hosts");
  const Result r = run("plan " + scenario("zzu.yaml") + " --robot-hosts 2 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("robot host 1:"), std::string::npos) << r.output;
  std::ifstream f(out / "plan.json");
  const auto j = nlohmann::json::parse(f);
  ASSERT_EQ(j["robot_hosts"].size(), 2u);
  std::map<int, int> host_of;
  for (int h = 0; h < 2; ++h) {
    EXPECT_FALSE(j["robot_hosts"][h].empty());
    for (int id : j["robot_hosts"][h]) EXPECT_TRUE(host_of.emplace(id, h).second) << id;
  }
  EXPECT_EQ(host_of.size(), 32u);
  for (const auto& g : j["groups"])  // each group on one host
    for (int id : g["robots"]) EXPECT_EQ(host_of[id], host_of[g["robots"][0].get<int>()]);
  for (const char* n : {"0", "4", "-1"}) {
    const Result bad =
        run("plan " + scenario("zzu.yaml") + " --robot-hosts " + n + " --out " + out.string());
    EXPECT_EQ(bad.code, 2) << n;
    EXPECT_NE(bad.output.find("--robot-hosts: " + std::string(n) + " robot hosts for 3 group(s)"),
              std::string::npos)
        << bad.output;
  }
  fs::remove_all(out);
}

TEST(Cli, WholeMethodHasOneGroup) {
  const fs::path out = temp_dir("whole");
  const Result r = run("plan " + scenario("zzu.yaml") + " --method whole --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream f(out / "plan.json");
  const auto j = nlohmann::json::parse(f);
  EXPECT_EQ(j["method"], "whole");
  ASSERT_EQ(j["groups"].size(), 1u);
  EXPECT_EQ(j["groups"][0]["robots"].size(), 32u);
  fs::remove_all(out);
}

TEST(Cli, BadInputExitsTwoWithAMessage) {
  const fs::path dir = temp_dir("bad");
  fs::create_directories(dir);
  std::ofstream(dir / "bad.yaml") << "name: bad\nworkspace: {min: [0, 0], max: [10, 10]}\n"
                                     "robots: {count: 2, radius: -1, start: {random: {}}}\n"
                                     "patterns: [{glyph: I, robots: 2}]\n";
  Result r = run("plan " + (dir / "bad.yaml").string() + " --out " + dir.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("bad.yaml: robots.radius: must be greater than 0"), std::string::npos)
      << r.output;

  r = run("plan " + (dir / "missing.yaml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("cannot open the scenario file"), std::string::npos) << r.output;

  r = run("plan " + scenario("tests/too_big.yaml") + " --out " + dir.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("pattern W cannot fit"), std::string::npos) << r.output;

  r = run("plan " + scenario("zzu.yaml") + " --method sideways");
  EXPECT_EQ(r.code, 2);
  r = run("plan");
  EXPECT_EQ(r.code, 2);
  r = run("frobnicate");
  EXPECT_EQ(r.code, 2);
  r = run("--help");
  EXPECT_EQ(r.code, 0);
  fs::remove_all(dir);
}

TEST(Cli, SimWritesReportAndTrajectory) {
  const fs::path out = temp_dir("sim");
  const Result r = run("sim " + scenario("tests/tiny.yaml") + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("formed yes"), std::string::npos) << r.output;
  std::ifstream f(out / "report.json");
  const auto j = nlohmann::json::parse(f);
  for (const char* key :
       {"formed", "steps", "sim_time_s", "wall_time_s", "total_distance", "min_robot_distance",
        "min_obstacle_clearance", "robots", "groups", "starts"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["formed"].get<bool>());
  ASSERT_EQ(j["robots"].size(), 8u);
  for (const char* key : {"id", "group", "start", "goal", "final", "distance"})
    EXPECT_TRUE(j["robots"][0].contains(key));
  std::ifstream csv(out / "trajectory.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "step,time,robot,group,x,y,vx,vy");
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 8 * (j["steps"].get<int>() + 1));  // every robot at every step, step 0 included
  fs::remove_all(out);
}

TEST(Cli, SimThatCannotFinishExitsOne) {
  const fs::path out = temp_dir("stuck");
  const Result r = run("sim " + scenario("tests/stuck.yaml") + " --out " + out.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("not formed: step limit 10 reached"), std::string::npos) << r.output;
  fs::remove_all(out);
}

TEST(Cli, TrialsWriteSummaryAndCsv) {
  const fs::path out = temp_dir("trials");
  const Result r =
      run("trials " + scenario("tests/tiny.yaml") + " --trials 3 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("total distance L"), std::string::npos) << r.output;
  std::ifstream f(out / "summary.json");
  const auto j = nlohmann::json::parse(f);
  for (const char* m : {"grouped", "whole"}) {
    EXPECT_EQ(j[m]["formed"], 3);
    for (const char* key : {"total_distance", "sim_time_s", "wall_time_s"}) {
      EXPECT_TRUE(j[m][key].contains("mean"));
      EXPECT_TRUE(j[m][key].contains("std"));
    }
  }
  std::ifstream csv(out / "trials.csv");
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 6);                                               // 3 seeds x 2 methods
  EXPECT_EQ(run("trials " + scenario("tests/tiny.yaml")).code, 2);  // --trials is required
  fs::remove_all(out);
}

TEST(Cli, DegenerateInputsGiveCleanErrorsNotNan) {
  const fs::path dir = temp_dir("degenerate");
  fs::create_directories(dir);
  // Two patterns of no width: the whole layout must still keep them apart (finite goals).
  std::ofstream(dir / "lines.yaml")
      << "name: lines\nworkspace: {min: [0, 0], max: [30, 30]}\n"
         "robots: {count: 4, radius: 0.5, start: {random: {seed: 2}}}\n"
         "patterns: [{points: [[0, 0], [0, 1]]}, {points: [[0, 0], [0, 1]]}]\n";
  Result r = run("plan " + (dir / "lines.yaml").string() + " --method whole --out " + dir.string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("nan"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("inf"), std::string::npos) << r.output;
  // A letter gap below what the robots need is bad input.
  std::ofstream(dir / "gap.yaml") << "name: gap\nworkspace: {min: [0, 0], max: [30, 30]}\n"
                                     "robots: {count: 4, radius: 0.5, start: {random: {seed: 2}}}\n"
                                     "patterns: [{glyph: I, robots: 2}, {glyph: I, robots: 2}]\n"
                                     "solver: {letter_gap: 0.5}\n";
  r = run("plan " + (dir / "gap.yaml").string() + " --out " + dir.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("solver.letter_gap: must be at least"), std::string::npos) << r.output;
  // So is a time limit that is not a positive number of seconds.
  for (const char* limit : {"0", "-1", "soon", "100000"}) {
    std::ofstream(dir / "limit.yaml")
        << "name: limit\nworkspace: {min: [0, 0], max: [30, 30]}\n"
           "robots: {count: 4, radius: 0.5, start: {random: {seed: 2}}}\n"
           "patterns: [{glyph: I, robots: 2}, {glyph: I, robots: 2}]\n"
           "solver: {time_limit: "
        << limit << "}\n";
    r = run("plan " + (dir / "limit.yaml").string() + " --out " + dir.string());
    EXPECT_EQ(r.code, 2) << limit;
    EXPECT_NE(r.output.find("solver.time_limit"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("limit.yaml"), std::string::npos) << r.output;
  }
  // Trials where starts cannot be placed: every run reports it, nothing aborts.
  std::ofstream(dir / "crowded.yaml")
      << "name: crowded\nworkspace: {min: [0, 0], max: [9, 9]}\n"
         "robots: {count: 30, radius: 0.8, start: {random: {seed: 1}}}\n"
         "patterns: [{glyph: O, robots: 30}]\n";
  r = run("trials " + (dir / "crowded.yaml").string() + " --trials 2 --threads 2 --out " +
          dir.string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("0/2"), std::string::npos) << r.output;
  fs::remove_all(dir);
}
