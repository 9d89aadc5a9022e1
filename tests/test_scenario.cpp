#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "swarmform/error.hpp"
#include "swarmform/scenario.hpp"

using namespace swarmform;
namespace fs = std::filesystem;

namespace {

const char* kGood = R"(name: ok
workspace: {min: [0, 0], max: [20, 20]}
robots:
  count: 5
  radius: 0.5
  start: {random: {seed: 3}}
obstacles:
  - {center: [10, 10], radius: 2}
patterns:
  - {glyph: L, robots: 3}
  - {points: [[0, 0], [1, 0]]}
)";

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// Parsing `text` fails with a message naming the field and containing `problem`.
void expect_error(const std::string& text, const std::string& field, const std::string& problem) {
  try {
    parse_scenario(text, "bad.yaml");
    ADD_FAILURE() << "no error for field " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Scenario, GoodOneLoads) {
  const Scenario s = parse_scenario(kGood, "good.yaml");
  EXPECT_EQ(s.name, "ok");
  EXPECT_EQ(s.robots.count, 5);
  EXPECT_EQ(s.patterns.size(), 2u);
  EXPECT_EQ(s.patterns[0].points.size(), 3u);
  EXPECT_EQ(s.patterns[0].label, "L");
  EXPECT_EQ(s.solver.obstacle_model.sides, 12);
  EXPECT_EQ(s.robots.seed, 3u);
}

TEST(Scenario, MalformedInputsNameFieldAndProblem) {
  const std::string g = kGood;
  expect_error("name: [", "", "not valid YAML");
  expect_error("", "", "empty");
  expect_error(g + "colour: red\n", "colour", "unknown key");
  expect_error(replace(g, "name: ok", "name: 'a b'"), "name", "non-empty word");
  expect_error(replace(g, "name: ok\n", ""), "name", "is required");
  expect_error(replace(g, "max: [20, 20]", "max: [20]"), "workspace.max", "pair [x, y]");
  expect_error(replace(g, "max: [20, 20]", "max: [-1, 20]"), "workspace.max", "greater than");
  expect_error(replace(g, "count: 5", "count: -5"), "robots.count", "between 1 and");
  expect_error(replace(g, "count: 5", "count: 2.5"), "robots.count", "must be an integer");
  expect_error(g + "controller: {synchronized_arrival: often}\n", "controller.synchronized_arrival",
               "");
  expect_error(replace(g, "count: 5", "count: 6"), "patterns",
               "need 5 robots in all, but robots.count is 6");
  expect_error(replace(g, "radius: 0.5", "radius: .nan"), "robots.radius", "finite");
  expect_error(replace(g, "radius: 0.5", "radius: 0"), "robots.radius", "greater than 0");
  expect_error(replace(g, "radius: 0.5", "radius: fat"), "robots.radius", "must be a number");
  expect_error(replace(g, "radius: 0.5", "radius: 30"), "robots.radius", "does not fit");
  expect_error(replace(g, "  radius: 0.5\n", "  radius: 0.5\n  speed: 3\n"), "robots.speed",
               "unknown key");
  expect_error(replace(g, "{random: {seed: 3}}", "{random: {seed: 3}, points: [[1, 1]]}"),
               "robots.start", "exactly one of");
  expect_error(replace(g, "{random: {seed: 3}}", "{random: {seed: -1}}"),
               "robots.start.random.seed", "between 0");
  expect_error(replace(g, "radius: 2}", "radius: -2}"), "obstacles[0].radius", "greater than 0");
  expect_error(replace(g, "center: [10, 10]", "centre: [10, 10]"), "obstacles[0].centre",
               "unknown key");
  expect_error(replace(g, "{glyph: L, robots: 3}", "{glyph: '#', robots: 3}"), "patterns[0].glyph",
               "not a glyph");
  expect_error(replace(g, "{glyph: L, robots: 3}", "{glyph: L}"), "patterns[0].robots",
               "required with 'glyph'");
  expect_error(replace(g, "{glyph: L, robots: 3}", "{glyph: L, points: [[0, 0]], robots: 3}"),
               "patterns[0]", "exactly one of");
  expect_error(replace(g, "[[0, 0], [1, 0]]", "[[0, 0], [0, 0]]"), "patterns[1].points",
               "the same point");
  expect_error(replace(g, "{points: [[0, 0], [1, 0]]}", "{points: [[0, 0], [1, 0]], robots: 3}"),
               "patterns[1].robots", "the pattern has 2 points");
  expect_error(replace(g, "patterns:\n  - {glyph: L, robots: 3}\n  - {points: [[0, 0], [1, 0]]}\n",
                       "patterns: []\n"),
               "patterns", "non-empty list");
  expect_error(g + "controller: {dt: 0}\n", "controller.dt", "greater than 0");
  expect_error(g + "controller: {allow_contacts: sometimes}\n", "controller.allow_contacts",
               "true or false");
  expect_error(g + "solver: {obstacle_sides: 3}\n", "solver.obstacle_sides", "between 4 and 64");
  expect_error(g + "solver: {max_nodes: 0}\n", "solver.max_nodes", "between 1");
}

TEST(Scenario, ExplicitStartsAreChecked) {
  const std::string g =
      replace(kGood, "{random: {seed: 3}}", "{points: [[1, 1], [3, 1], [5, 1], [7, 1], [9, 1]]}");
  EXPECT_NO_THROW(parse_scenario(g, "x.yaml"));
  expect_error(replace(g, "[9, 1]", "[7.5, 1]"), "robots.start", "starts 3 and 4 overlap");
  expect_error(replace(g, "[9, 1]", "[10, 9]"), "robots.start", "overlaps obstacles[0]");
  expect_error(replace(g, "[9, 1]", "[19.8, 1]"), "robots.start", "not inside the workspace");
  expect_error(replace(g, ", [9, 1]]", "]"), "robots.start", "gives 4 starts");
}

TEST(Scenario, RandomStartsAreReproducibleAndValid) {
  const Scenario s = parse_scenario(kGood, "good.yaml");
  const Points a = make_starts(s, 7), b = make_starts(s, 7), c = make_starts(s, 8);
  ASSERT_EQ(a.size(), 5u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_GE((a[i] - Vec2(10, 10)).norm(), 2.5);
    for (std::size_t j = i + 1; j < a.size(); ++j) EXPECT_GE((a[i] - a[j]).norm(), 1.0);
  }
}

TEST(Scenario, CrowdedRandomStartsFailInBoundedTime) {
  std::string g = replace(kGood, "count: 5", "count: 500");
  g = replace(g, "{glyph: L, robots: 3}", "{glyph: L, robots: 498}");
  const Scenario s = parse_scenario(g, "crowded.yaml");  // 500 disks of area 0.79 in 400
  try {
    make_starts(s, 1);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "robots.start.random");
    EXPECT_NE(std::string(e.what()).find("too crowded"), std::string::npos);
  }
}

TEST(Scenario, FilesAreRelativeToTheScenarioAndChecked) {
  const fs::path dir = fs::temp_directory_path() / "swarmform_test_scenario";
  fs::create_directories(dir);
  std::ofstream(dir / "goals.csv") << "x,y,letter\n0,0,1\n1,0,1\n5,5,2\n";
  std::ofstream(dir / "bad.csv") << "x,y\n0,zero\n";
  const std::string g =
      replace(kGood, "{points: [[0, 0], [1, 0]]}", "{file: goals.csv, column: letter, value: 1}");
  const Scenario s = parse_scenario(g, (dir / "s.yaml").string());
  EXPECT_EQ(s.patterns[1].points.size(), 2u);
  try {
    parse_scenario(replace(g, "goals.csv", "bad.csv"), (dir / "s.yaml").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir / "bad.csv").string());
    EXPECT_NE(std::string(e.what()).find("line 2, column 'y': 'zero' is not a finite number"),
              std::string::npos)
        << e.what();
  }
  try {
    parse_scenario(replace(g, "goals.csv", "missing.csv"), (dir / "s.yaml").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
  try {
    parse_scenario(replace(g, "value: 1", "value: 9"), (dir / "s.yaml").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no row has letter = 9"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(Scenario, ShippedScenariosLoad) {
  for (const char* name : {"zzu.yaml", "uncc600.yaml"}) {
    const Scenario s = load_scenario(std::string(SWARMFORM_SOURCE_DIR) + "/scenarios/" + name);
    EXPECT_EQ(static_cast<int>(make_starts(s, s.robots.seed).size()), s.robots.count);
  }
}
