// The distributed protocol in one process: coordinator, group agents and robot agents as
// separate state machines over an in-memory bus must reproduce `swarmform sim` exactly.
#include <gtest/gtest.h>

#include "swarmform/agents/group_agent.hpp"
#include "swarmform/agents/in_process.hpp"
#include "swarmform/cells.hpp"

using namespace swarmform;

namespace {

Scenario scenario(const std::string& name) {
  return load_scenario(std::string(SWARMFORM_SOURCE_DIR) + "/scenarios/" + name);
}

void expect_same(const SimResult& a, const SimResult& b) {
  ASSERT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.formed, b.formed);
  EXPECT_EQ(a.stalls, b.stalls);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t k = 0; k < a.trajectory.size(); ++k)
    for (std::size_t i = 0; i < a.trajectory[k].size(); ++i) {
      ASSERT_EQ(a.trajectory[k][i].position, b.trajectory[k][i].position)
          << "step " << k << " robot " << i;
      ASSERT_EQ(a.trajectory[k][i].velocity, b.trajectory[k][i].velocity)
          << "step " << k << " robot " << i;
    }
  EXPECT_EQ(a.total_distance, b.total_distance);
  EXPECT_EQ(a.goal, b.goal);
}

}  // namespace

TEST(Agents, InProcessProtocolReproducesSimBitForBit) {
  const Scenario s = scenario("zzu.yaml");
  for (std::uint64_t seed : {1, 3}) {
    for (int per_agent : {1, 8, 32}) {
      SCOPED_TRACE(testing::Message()
                   << "seed " << seed << ", " << per_agent << " robots per agent");
      const auto run = agents::run_in_process(s, seed, Method::kGrouped, per_agent);
      const SimResult sim = simulate(s, make_plan(s, seed, Method::kGrouped));
      expect_same(run.result, sim);
      EXPECT_TRUE(run.result.formed);
    }
  }
}

TEST(Agents, WholeMethodAndFixedGoalsToo) {
  const Scenario zzu = scenario("zzu.yaml");
  expect_same(agents::run_in_process(zzu, 2, Method::kWhole, 4).result,
              simulate(zzu, make_plan(zzu, 2, Method::kWhole)));
  const Scenario swap = scenario("tests/crossing4.yaml");
  expect_same(agents::run_in_process(swap, 1, Method::kGrouped, 1).result,
              simulate(swap, make_plan(swap, 1, Method::kGrouped)));
}

TEST(Agents, StepLimitEndsTheRun) {
  const Scenario s = scenario("tests/stuck.yaml");
  const auto run = agents::run_in_process(s, 1, Method::kGrouped, 1);
  EXPECT_FALSE(run.result.formed);
  EXPECT_EQ(run.result.steps, 10);
  EXPECT_NE(run.result.reason.find("step limit 10"), std::string::npos);
}

TEST(Agents, ManyCellsStillReproduceSimBitForBit) {
  // 600 robots: the robot agents hear each other by cell, not through the coordinator. UNCC-600
  // as a whole (re-assigning every step, synchronized arrival, settling radii), then the test
  // variant whose short stall windows make the stall breaking (which looks at neighbours'
  // goals) run too.
  for (const char* name : {"uncc600.yaml", "tests/uncc600_short.yaml"}) {
    SCOPED_TRACE(name);
    const Scenario s = scenario(name);
    const CellGrid cells(s, step_reach(ControllerParams::from(s)));
    ASSERT_GT(cells.count(), 1);
    const SimResult sim = simulate(s, make_plan(s, 1, Method::kGrouped));
    if (std::string(name) == "uncc600.yaml")
      EXPECT_TRUE(sim.formed) << sim.reason;
    else
      ASSERT_GT(sim.stalls, 0) << "the test must cover the stall breaking";
    for (int per_agent : {75, 600}) {
      SCOPED_TRACE(testing::Message() << per_agent << " robots per agent");
      expect_same(agents::run_in_process(s, 1, Method::kGrouped, per_agent).result, sim);
    }
  }
}

TEST(Agents, GroupAgentsHostingSeveralGroupsReproduceSim) {
  // UNCC's 4 groups in agents of 2 and of all 4, ZZU's 3 in agents of 2 (one agent of 2, one
  // of 1): the hosting changes the messages' senders, never the steps.
  Scenario uncc = scenario("uncc600.yaml");
  uncc.controller.max_steps = 150;
  const SimResult uncc_sim = simulate(uncc, make_plan(uncc, 1, Method::kGrouped));
  for (int per_agent : {2, 4}) {
    SCOPED_TRACE(testing::Message() << per_agent << " groups per agent");
    expect_same(agents::run_in_process(uncc, 1, Method::kGrouped, 150, per_agent).result, uncc_sim);
  }
  // Agents stepping and assigning on thread pools: the same steps.
  expect_same(agents::run_in_process(uncc, 1, Method::kGrouped, 300, 4, 3).result, uncc_sim);
  const Scenario zzu = scenario("zzu.yaml");
  const auto run = agents::run_in_process(zzu, 3, Method::kGrouped, 8, 2);
  expect_same(run.result, simulate(zzu, make_plan(zzu, 3, Method::kGrouped)));
  EXPECT_TRUE(run.result.formed);
}

TEST(Agents, AGroupAgentRefusesNoGroups) {
  const Scenario zzu = scenario("zzu.yaml");
  EXPECT_THROW(agents::GroupAgent(zzu, {}, Clock::kLockstep), std::invalid_argument);
}
