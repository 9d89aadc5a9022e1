#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "swarmform/error.hpp"
#include "swarmform/launch/plan.hpp"

using namespace swarmform;
using namespace swarmform::launch;
namespace fs = std::filesystem;

namespace {

// 5 robots in 2 patterns: groups 0-1 (grouped) or 0 (whole), robots 0-4.
const char* kScenario = R"(name: small
workspace: {min: [0, 0], max: [20, 20]}
robots: {count: 5, radius: 0.5, start: {random: {seed: 3}}}
patterns:
  - {glyph: L, robots: 3}
  - {points: [[0, 0], [1, 0]]}
)";

const std::string kBase = "  - {name: base, address: 10.0.0.1, coordinator: true, groups: 0-1}";
const std::string kRack = "  - {name: rack, address: 10.0.0.2, robots: 0-4}";

class LaunchPlanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("swarmform_launch_plan_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "scene.yaml") << kScenario;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& text, const std::string& name = "plan.yaml") {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  // "scenario" on line 1, `top` (one line or none), then "hosts:" and one line per host.
  static std::string plan(const std::string& top, const std::string& base = kBase,
                          const std::string& rack = kRack) {
    return "scenario: scene.yaml\n" + top + (top.empty() ? "" : "\n") + "hosts:\n" + base + "\n" +
           rack + "\n";
  }

  fs::path dir_;
};

TEST_F(LaunchPlanTest, GoodPlanLoadsTypedWithItsScenario) {
  const std::string path = write(
      "scenario: scene.yaml\nseed: 4\nmethod: grouped\ndds: mixed\nclock: realtime\ndomain: 9\n"
      "hosts:\n" +
      kBase.substr(0, kBase.size() - 1) + ", groups_per_agent: 2, threads: 3}" +
      "\n  - {name: rack, address: 10.0.0.2, robots: [0, 1, \"2-4\"], " +
      "robots_per_agent: 2, netns: ns1}\n");
  const LaunchPlan p = load_plan(path);
  EXPECT_EQ(p.file, path);
  EXPECT_EQ(p.scenario_file, (dir_ / "scene.yaml").lexically_normal().string());
  EXPECT_EQ(p.scenario.name, "small");
  EXPECT_EQ(p.scenario.robots.count, 5);
  EXPECT_EQ(p.scenario.patterns.size(), 2u);
  EXPECT_EQ(p.seed, 4u);
  EXPECT_EQ(p.spec.method, Method::kGrouped);
  EXPECT_EQ(p.spec.dds, VendorMix::kMixed);
  EXPECT_EQ(p.spec.clock, Clock::kRealtime);
  EXPECT_EQ(p.spec.domain, 9);
  EXPECT_EQ(p.twins, Twins::kAuto);  // not given
  ASSERT_EQ(p.hosts.size(), 2u);
  EXPECT_EQ(p.hosts[0].name, "base");
  EXPECT_TRUE(p.hosts[0].coordinator);
  EXPECT_EQ(p.hosts[0].groups, (std::vector<int>{0, 1}));
  EXPECT_EQ(p.hosts[0].groups_per_agent, 2);
  EXPECT_EQ(p.hosts[0].threads, 3);
  EXPECT_TRUE(p.hosts[0].robots.empty());
  EXPECT_EQ(p.hosts[1].address, "10.0.0.2");
  EXPECT_EQ(p.hosts[1].netns, "ns1");
  EXPECT_FALSE(p.hosts[1].coordinator);
  EXPECT_EQ(p.hosts[1].robots, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(p.hosts[1].robots_per_agent, 2);
}

TEST_F(LaunchPlanTest, DefaultsScalarIdsAndWhole) {
  const LaunchPlan p = load_plan(write(
      plan("method: whole", "  - {name: base, address: 10.0.0.1, coordinator: true, groups: 0}",
           "  - {name: rack, address: 10.0.0.2, robots: \"0-1, 3,2\"}\n"
           "  - {name: rack2, address: 10.0.0.3, robots: 4}")));
  EXPECT_FALSE(p.seed);
  EXPECT_EQ(p.spec.method, Method::kWhole);
  EXPECT_EQ(p.spec.dds, VendorMix::kCycloneDds);
  EXPECT_EQ(p.spec.clock, Clock::kLockstep);
  EXPECT_EQ(p.spec.domain, 0);
  ASSERT_EQ(p.hosts.size(), 3u);
  EXPECT_EQ(p.hosts[0].groups, (std::vector<int>{0}));
  EXPECT_EQ(p.hosts[0].groups_per_agent, 1);
  EXPECT_EQ(p.hosts[1].robots, (std::vector<int>{0, 1, 3, 2}));
  EXPECT_EQ(p.hosts[2].robots, (std::vector<int>{4}));
}

TEST_F(LaunchPlanTest, BadPlansNameFileFieldAndLine) {
  struct Case {
    std::string text, field, problem;
    int line;  // 0: no line
  };
  const std::string rack = "  - {name: rack, address: ";
  const std::vector<Case> cases = {
      {plan("colour: red"), "colour", "unknown key", 2},
      {plan("dds: foo"), "dds", "'foo': use cyclonedds, fastdds or mixed", 2},
      {plan("method: best"), "method", "'best': use grouped or whole", 2},
      {plan("clock: wall"), "clock", "'wall': use lockstep or realtime", 2},
      {plan("twins: maybe"), "twins", "'maybe': use auto, on or off", 2},
      {plan("twins: on\nsecurity: ."), "twins", "a secured run has no twins", 2},
      {plan("domain: 300"), "domain", "domain 300: must be 0..232", 2},
      {plan("seed: -1"), "seed", "must be between 0 and", 2},
      {plan("", kBase, rack + "10.0.0.256, robots: 0-4}"), "hosts[1].address",
       "'10.0.0.256' is not an IPv4 address", 4},
      {plan("", kBase, rack + "10.0.0.1, robots: 0-4}"), "hosts[1].address",
       "10.0.0.1 is used twice", 4},
      {plan("", kBase, rack + "10.0.0.2, robots: [0-4, 2]}"), "hosts[1].robots",
       "robot 2 is placed twice", 4},
      {plan("", kBase, rack + "10.0.0.2, robots: 0-3}"), "hosts", "robot 4 runs nowhere", 3},
      {plan("", "  - {name: base, address: 10.0.0.1, coordinator: true, groups: 0-2}"),
       "hosts[0].groups", "'0-2': ids must be in 0..1", 3},
      {plan("", "  - {name: base, address: 10.0.0.1, coordinator: true, groups: 0}"), "hosts",
       "group 1 runs nowhere", 3},
      {plan("", kBase, rack + "10.0.0.2, robots: 0-4, coordinator: true}"), "hosts",
       "exactly one host runs the coordinator, not 2", 3},
      {plan("", kBase, rack + "10.0.0.2, robots: 0-x}"), "hosts[1].robots",
       "'0-x': expected numbers or ranges", 4},
      {plan("", kBase, rack + "10.0.0.2, robots: [0, a, 1-4]}"), "hosts[1].robots[1]",
       "'a': expected numbers or ranges", 4},
      {plan("", kBase, rack + "10.0.0.2, robots: 0-4, robots_per_agent: 0}"),
       "hosts[1].robots_per_agent", "must be between 1 and", 4},
      {plan("",
            "  - {name: base, address: 10.0.0.1, coordinator: true, groups: 0-1, "
            "groups_per_agent: -3}"),
       "hosts[0].groups_per_agent", "must be between 1 and", 3},
      {plan("", kBase, "  - {address: 10.0.0.2, robots: 0-4}"), "hosts[1].name", "is required", 4},
      {"scenario: nothere.yaml\nhosts: []\n", "scenario", "nothere.yaml' is not a file", 1},
      {"scenario: scene.yaml\nhosts: []\n", "hosts", "must be a non-empty list", 2},
      {"scenario: scene.yaml\n", "hosts", "is required", 1},
      {"scenario: [scene.yaml\n", "", "not valid YAML", 2},
      {"", "", "the file is empty", 0},
  };
  for (const auto& c : cases) {
    const std::string path = write(c.text);
    try {
      load_plan(path);
      ADD_FAILURE() << "no error for\n" << c.text;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.file(), path) << what;
      EXPECT_EQ(e.field(), c.field) << what;
      EXPECT_NE(what.find(c.problem), std::string::npos) << what;
      if (c.line > 0)
        EXPECT_NE(what.find("(line " + std::to_string(c.line) + ")"), std::string::npos) << what;
      else
        EXPECT_EQ(what.find("(line "), std::string::npos) << what;
    }
  }
}

TEST_F(LaunchPlanTest, TheMessageReadsFileFieldProblemLine) {
  const std::string path = write(plan("\ndds: foo"));  // dds on line 3
  try {
    load_plan(path);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": dds: 'foo': use cyclonedds, fastdds or mixed (line 3)");
  }
}

TEST(LaunchPlan, ShippedPlansLoad) {
  for (const auto& e : fs::directory_iterator(fs::path(SWARMFORM_SOURCE_DIR) / "deploy/plans")) {
    const LaunchPlan p = load_plan(e.path().string());
    EXPECT_FALSE(p.hosts.empty()) << e.path();
    EXPECT_EQ(p.scenario.file, p.scenario_file);
  }
}

TEST_F(LaunchPlanTest, AMissingFileIsAnInputError) {
  EXPECT_THROW(load_plan((dir_ / "absent.yaml").string()), InputError);
}

}  // namespace
