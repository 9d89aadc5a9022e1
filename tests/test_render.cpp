#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "swarmform/error.hpp"
#include "swarmform/render.hpp"
#include "swarmform/sim.hpp"

using namespace swarmform;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

struct Circle {
  double cx, cy, r;
};

// The circles of one class, read by plain string search (attributes in the writer's order).
std::vector<Circle> circles(const std::string& svg, const std::string& cls) {
  std::vector<Circle> out;
  const std::string tag = "<circle class=\"" + cls + "\"";
  auto attribute = [&](std::size_t from, const char* name) {
    const std::size_t at =
        svg.find(std::string(" ") + name + "=\"", from) + std::string(name).size() + 3;
    return std::stod(svg.substr(at, svg.find('"', at) - at));
  };
  for (std::size_t at = svg.find(tag); at != std::string::npos; at = svg.find(tag, at + 1))
    out.push_back({attribute(at, "cx"), attribute(at, "cy"), attribute(at, "r")});
  return out;
}

}  // namespace

TEST(Render, SnapshotsDrawEveryRobotAndObstacleInPlace) {
  const Scenario s =
      load_scenario(std::string(SWARMFORM_SOURCE_DIR) + "/scenarios/tests/tiny.yaml");
  const Plan plan = make_plan(s, 5, Method::kGrouped);
  const SimResult res = simulate(s, plan);
  const fs::path dir = fs::temp_directory_path() / "swarmform_test_render";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "report.json") << report_json(s, plan, res).dump();
  write_trajectory_csv((dir / "trajectory.csv").string(), res, s.controller.dt);
  const RunRecord run = read_run(dir.string());
  ASSERT_EQ(run.frames.size(), res.trajectory.size());
  const auto files = render_run(run, dir.string());
  EXPECT_EQ(files.size(), 9u);  // 5 snapshots, figure3, 2 error plots, the player

  // snapshot_start.svg: plot area x 60..500 over workspace 0..20, y flipped, 440 px high.
  const std::string start = slurp(dir / "snapshot_start.svg");
  const auto robots = circles(start, "robot");
  ASSERT_EQ(robots.size(), 8u);
  const double px = 440.0 / 20.0;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    EXPECT_NEAR(robots[i].cx, 60 + plan.starts[i].x() * px, 0.01);
    EXPECT_NEAR(robots[i].cy, 40 + 440 - plan.starts[i].y() * px, 0.01);
    EXPECT_NEAR(robots[i].r, s.robots.radius * px, 0.01);
  }
  const auto obstacles = circles(start, "obstacle");
  ASSERT_EQ(obstacles.size(), 1u);
  EXPECT_NEAR(obstacles[0].cx, 60 + 10 * px, 0.01);
  EXPECT_NEAR(obstacles[0].r, 2 * px, 0.01);
  EXPECT_TRUE(circles(start, "goal").empty());
  // The goals panel shows one goal per robot; the final one has robots at the final positions.
  EXPECT_EQ(circles(slurp(dir / "snapshot_goals.svg"), "goal").size(), 8u);
  const auto final_robots = circles(slurp(dir / "snapshot_final.svg"), "robot");
  ASSERT_EQ(final_robots.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i)
    EXPECT_NEAR(final_robots[i].cx, 60 + res.final_position[i].x() * px, 0.01);
  // The player embeds every frame.
  const std::string player = slurp(dir / "player.html");
  EXPECT_NE(player.find("\"every\":1"), std::string::npos);
  EXPECT_NE(player.find("\"steps\":[0,1,2,"), std::string::npos);
  EXPECT_EQ(player.find("http://"), std::string::npos);  // nothing fetched from anywhere
  EXPECT_EQ(player.find("https://"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Render, TrialsChartHasTwoBarsPerMetric) {
  nlohmann::json summary;
  for (const char* m : {"grouped", "whole"})
    for (const char* k : {"total_distance", "sim_time_s", "wall_time_s"})
      summary[m][k] = {{"mean", 2.0}, {"std", 0.5}};
  const fs::path dir = fs::temp_directory_path() / "swarmform_test_trials_chart";
  fs::create_directories(dir);
  const std::string svg = slurp(render_trials(summary, dir.string()));
  std::size_t bars = 0;
  for (std::size_t at = 0; (at = svg.find("class=\"bar\"", at)) != std::string::npos; ++at) ++bars;
  EXPECT_EQ(bars, 6u);
  fs::remove_all(dir);
}

TEST(Render, MissingOutputIsAClearError) {
  EXPECT_THROW(read_run("/nonexistent/swarmform"), InputError);
}

TEST(Render, AThinnedTrajectoryReadsBackWithItsStepsFromFileOrMemory) {
  const Scenario s = load_scenario(std::string(SWARMFORM_SOURCE_DIR) + "/scenarios/zzu.yaml");
  const Plan plan = make_plan(s, 2, Method::kGrouped);
  SimOptions o;
  o.trajectory.every = 5;
  const SimResult res = simulate(s, plan, o);
  const fs::path dir = fs::temp_directory_path() / "swarmform_test_render_thin";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "report.json") << report_json(s, plan, res).dump();
  write_trajectory_csv((dir / "trajectory.csv").string(), res, s.controller.dt);
  const RunRecord from_file = read_run(dir.string()), from_memory = read_run(dir.string(), &res);
  EXPECT_EQ(from_file.frame_steps, res.trajectory_steps);
  EXPECT_EQ(from_memory.frame_steps, res.trajectory_steps);
  ASSERT_EQ(from_file.frames.size(), res.trajectory.size());
  for (std::size_t f = 0; f < res.trajectory.size(); ++f)
    for (std::size_t i = 0; i < plan.starts.size(); ++i) {
      ASSERT_EQ(from_file.frames[f][i], res.trajectory[f][i].position);
      ASSERT_EQ(from_memory.frames[f][i], res.trajectory[f][i].position);
    }
  EXPECT_DOUBLE_EQ(from_file.time_of(1), 5 * s.controller.dt);
  render_run(from_memory, dir.string());
  const std::string player = slurp(dir / "player.html");
  EXPECT_NE(player.find("\"every\":5"), std::string::npos);
  EXPECT_NE(player.find("\"steps\":[0,5,10,"), std::string::npos);
  // Steps out of order in the file are an error naming the line.
  std::ofstream(dir / "trajectory.csv") << "step,time,robot,group,x,y,vx,vy\n5,0,0,0,1,1,0,0\n"
                                           "0,0,0,0,1,1,0,0\n";
  try {
    read_run(dir.string());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("step 0 after step 5"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}
