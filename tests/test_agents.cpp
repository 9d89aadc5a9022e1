// The distributed protocol in one process: coordinator, group agents and robot agents as
// separate state machines over an in-memory bus must reproduce `swarmform sim` exactly.
#include <gtest/gtest.h>

#include <bit>
#include <deque>
#include <functional>
#include <map>

#include "swarmform/agents/coordinator.hpp"
#include "swarmform/agents/goal_book.hpp"
#include "swarmform/agents/group_agent.hpp"
#include "swarmform/agents/in_process.hpp"
#include "swarmform/agents/robot_agent.hpp"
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

// Every role of a run (role 0 the coordinator, then group agents of `groups_per_agent` groups,
// then robot agents of `per_agent` robots), each with its own inbox; `hold(from, to, m)` keeps a
// message from one recipient until release(), as discovery that has not yet found that path would;
// `twice` delivers every message again once the inboxes are empty (as a twin's copy or a replayed
// history may come). Every delivery is logged.
struct HeldRun {
  using Hold = std::function<bool(int, int, const agents::Message&)>;
  struct Sent {
    int from, to;
    agents::Message m;
  };
  HeldRun(const Scenario& s, Hold hold, int per_agent = 8, bool twice = false,
          int groups_per_agent = 1)
      : twice_(twice), hold_(std::move(hold)) {
    const Points starts = make_starts(s, 1);
    auto c = std::make_unique<agents::Coordinator>(s, 1, Method::kGrouped, Clock::kLockstep);
    coordinator = c.get();
    roles.push_back(std::move(c));
    const int groups = group_count(s, Method::kGrouped);
    for (int first = 0; first < groups; first += groups_per_agent) {
      std::vector<int> hosted;
      for (int g = first; g < std::min(groups, first + groups_per_agent); ++g) hosted.push_back(g);
      roles.push_back(std::make_unique<agents::GroupAgent>(s, hosted, Clock::kLockstep));
    }
    first_robot_agent = static_cast<int>(roles.size());
    for (int a = 0; a * per_agent < s.robots.count; ++a) {
      std::vector<int> ids;
      Points mine;
      for (int i = per_agent * a; i < std::min(s.robots.count, per_agent * a + per_agent); ++i) {
        ids.push_back(i);
        mine.push_back(starts[static_cast<std::size_t>(i)]);
      }
      roles.push_back(std::make_unique<agents::RobotAgent>(s, a, ids, mine, Clock::kLockstep));
    }
    inbox.resize(roles.size());
    for (std::size_t r = 0; r < roles.size(); ++r)
      for (auto& m : roles[r]->start()) publish(static_cast<int>(r), m);
  }
  void publish(int from, const agents::Message& m) {
    if (std::holds_alternative<agents::Interest>(m)) return;
    for (int to = 0; to < static_cast<int>(roles.size()); ++to) {
      if (to == from) continue;
      if (hold_ && hold_(from, to, m)) {
        held.push_back({from, to, m});
        continue;
      }
      log.push_back({from, to, m});
      inbox[static_cast<std::size_t>(to)].push_back(m);
      if (twice_) again_.push_back({from, to, m});
    }
  }
  // Delivers until nothing moves or the coordinator is done.
  void settle() {
    for (bool moved = true; moved && !coordinator->done();) {
      moved = false;
      for (std::size_t r = 0; r < roles.size(); ++r) {
        for (; !inbox[r].empty(); inbox[r].pop_front(), moved = true)
          for (auto& out : roles[r]->handle(inbox[r].front())) publish(static_cast<int>(r), out);
        for (auto& out : roles[r]->flush()) publish(static_cast<int>(r), out);
      }
      if (!moved && !again_.empty()) {
        for (auto& a : std::exchange(again_, {}))
          inbox[static_cast<std::size_t>(a.to)].push_back(std::move(a.m));
        moved = true;
      }
    }
  }
  void release() {
    hold_ = nullptr;
    for (auto& h : std::exchange(held, {})) {
      log.push_back(h);
      inbox[static_cast<std::size_t>(h.to)].push_back(h.m);
    }
  }
  std::vector<std::unique_ptr<agents::Agent>> roles;
  agents::Coordinator* coordinator = nullptr;
  int first_robot_agent = 0;  // the role of robot agent 0; robot agent a is role this + a
  std::vector<std::deque<agents::Message>> inbox;
  std::vector<Sent> log, held;

 private:
  bool twice_;
  std::vector<Sent> again_;
  Hold hold_;
};

bool is_states0(const agents::Message& m, int agent) {
  const auto* st = std::get_if<agents::States>(&m);
  return st && st->step == 0 && st->agent == agent;
}

// Nothing of step 1 or later went out: no command, state or go.
void expect_not_begun(const HeldRun& run) {
  for (const auto& sent : run.log) {
    if (const auto* c = std::get_if<agents::Command>(&sent.m)) {
      EXPECT_EQ(c->step, 0) << "group " << c->group << " commanded a step before all connected";
      EXPECT_TRUE(c->goal_index.empty());
    }
    if (const auto* st = std::get_if<agents::States>(&sent.m)) {
      EXPECT_EQ(st->step, 0) << "robot agent " << st->agent << " stepped";
    }
    if (const auto* c = std::get_if<agents::Control>(&sent.m)) {
      EXPECT_EQ(c->step, 0) << "the coordinator began before all connected";
    }
  }
  EXPECT_FALSE(run.coordinator->started_at().has_value());
}

}  // namespace

TEST(Agents, TheStepsBeginOnlyOnceEveryPathHasCarriedAStepZeroSample) {
  // One path of step 0 held back at a time. Until it comes, no group agent (not only the one
  // on that path) commands step 1 and the coordinator has not begun; then the run is sim's,
  // bit for bit.
  const Scenario s = scenario("zzu.yaml");
  const SimResult sim = simulate(s, make_plan(s, 1, Method::kGrouped));
  const std::vector<std::pair<const char*, HeldRun::Hold>> paths = {
      {"robot agent 3 -> group agent 0",
       [](int, int to, const agents::Message& m) { return to == 1 && is_states0(m, 3); }},
      {"robot agent 3 -> the coordinator",
       [](int, int to, const agents::Message& m) { return to == 0 && is_states0(m, 3); }},
      {"group agent 1 -> robot agent 2 (the probe on group 1's topic)",
       [](int from, int to, const agents::Message& m) {
         const auto* c = std::get_if<agents::Command>(&m);
         return from == 2 && to == 6 && c && c->agent < 0;
       }},
      {"the coordinator -> robot agent 1 (its verdict)",
       [](int, int to, const agents::Message& m) {
         return to == 5 && std::holds_alternative<agents::Verdict>(m);
       }},
      {"the coordinator -> group agent 2 (its control)",
       [](int, int to, const agents::Message& m) {
         return to == 3 && std::holds_alternative<agents::Control>(m);
       }},
  };
  // One group agent hosting all three groups, two robot agents of 16 robots in several of
  // them: its commands go on its topics to each robot agent (roles: the coordinator, the group
  // agent, robot agents 0 and 1).
  const std::vector<std::pair<const char*, HeldRun::Hold>> direct = {
      {"the group agent -> robot agent 0 (the probe on group 2's topic)",
       [](int, int to, const agents::Message& m) {
         const auto* c = std::get_if<agents::Command>(&m);
         return to == 2 && c && c->agent < 0 && c->group == 2;
       }},
      {"the group agent -> robot agent 1 (the probe on the topic to it)",
       [](int, int to, const agents::Message& m) {
         const auto* c = std::get_if<agents::Command>(&m);
         return to == 3 && c && c->agent == 1;
       }},
  };
  auto held_back = [&](const char* name, const HeldRun::Hold& hold, int per_agent,
                       int groups_per_agent) {
    SCOPED_TRACE(name);
    HeldRun run(s, hold, per_agent, false, groups_per_agent);
    run.settle();
    ASSERT_FALSE(run.coordinator->done());
    ASSERT_FALSE(run.held.empty()) << "nothing went on that path";
    expect_not_begun(run);
    run.release();
    run.settle();
    ASSERT_TRUE(run.coordinator->done());
    EXPECT_TRUE(run.coordinator->started_at().has_value());
    expect_same(run.coordinator->result(), sim);
  };
  for (const auto& [name, hold] : paths) held_back(name, hold, 8, 1);
  for (const auto& [name, hold] : direct) held_back(name, hold, 16, 3);
}

TEST(Agents, ARobotAgentIsSentOneCommandAStepByEachGroupAgent) {
  // ZZU's three groups on one group agent, robot agents of 16 robots in several groups each:
  // every step each robot agent is sent one command, with the goals of exactly its robots, on
  // the topic to it (none on a group's); and the run is sim's.
  const Scenario s = scenario("zzu.yaml");
  const SimResult sim = simulate(s, make_plan(s, 1, Method::kGrouped));
  HeldRun run(s, nullptr, 16, false, 4);
  run.settle();
  ASSERT_TRUE(run.coordinator->done());
  expect_same(run.coordinator->result(), sim);
  std::map<std::pair<int, int>, int> samples, goals;  // by (step, robot agent)
  std::size_t most_groups = 0;
  for (const auto& sent : run.log) {
    const auto* c = std::get_if<agents::Command>(&sent.m);
    if (!c || c->step == 0) continue;
    ASSERT_GE(c->agent, 0) << "step " << c->step << ": group " << c->group << "'s topic";
    if (sent.to != run.first_robot_agent + c->agent) continue;  // the others drop it
    ++samples[{c->step, c->agent}];
    goals[{c->step, c->agent}] += static_cast<int>(c->goal_index.size());
    most_groups = std::max(most_groups, c->groups.size());
  }
  EXPECT_GT(most_groups, 1u) << "no robot agent has robots of two groups: the test tests nothing";
  for (int step = 1; step <= sim.steps; ++step)
    for (int agent = 0; agent < 2; ++agent) {
      const std::pair<int, int> key{step, agent};
      EXPECT_EQ(samples[key], 1) << "step " << step << ", robot agent " << agent;
      EXPECT_EQ(goals[key], 16) << "step " << step << ", robot agent " << agent;
    }
}

TEST(Agents, ARobotAgentTakesGoalsOnlyFromTheGroupAgentHostingTheGroup) {
  // Robot agent 0 hosts robots 0 (group 0, on group agent 0) and 1 (group 1, on group agent 1).
  const Scenario s = scenario("zzu.yaml");
  const auto n = static_cast<std::size_t>(s.robots.count);
  const Points starts = make_starts(s, 1);
  agents::GroupingMsg g{{}, starts, starts, 0, std::vector<int>(n, 0)};
  for (std::size_t i = 0; i < n; ++i) g.group_of.push_back(static_cast<int>(i % 4));
  auto agent = [&] {
    auto a = std::make_unique<agents::RobotAgent>(s, 0, std::vector<int>{0, 1},
                                                  Points{starts[0], starts[1]}, Clock::kLockstep);
    a->handle(g);
    for (int group : {0, 1}) {
      const auto out = a->handle(agents::Command{0, group, {}, group, -1, {group}});
      // The group is direct: it reads that group agent's topic to it from now on.
      EXPECT_EQ(out.size(), 1u);
      if (!out.empty()) {
        EXPECT_EQ(std::get<agents::Interest>(out[0]).hosts, std::vector<int>{group});
      }
    }
    return a;
  };
  auto a = agent();
  EXPECT_NO_THROW(a->handle(agents::Command{1, 0, {3}, 0, 0, {0}}));
  EXPECT_NO_THROW(a->handle(agents::Command{1, 0, {3}, 0, 7, {2}})) << "to another agent";
  try {
    a->handle(agents::Command{1, 0, {3}, 0, 0, {1}});
    ADD_FAILURE() << "group agent 0 commanded group 1";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("group agent 0 sends goals for group 1"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(agent()->handle(agents::Command{1, 1, {3, 0}, 1, 0, {1}}), std::runtime_error)
      << "two goals for one robot";
  EXPECT_THROW(agent()->handle(agents::Command{1, 1, {8}, 1, 0, {1}}), std::runtime_error)
      << "group 1 has 8 goals";
  EXPECT_THROW(agent()->handle(agents::Command{0, 1, {}, 3, -1, {}}), std::runtime_error)
      << "a second host for group 1";
}

TEST(GoalBook, StatesNameGoalsByIndexAndGetTheSamePointsBack) {
  // Robots 0-5 in groups 0 and 1 (0, 2, 4 and 1, 3, 5); -0.0 and 0.0 are different goals.
  const std::vector<int> group_of = {0, 1, 0, 1, 0, 1};
  const Points goals = {{1, 2}, {-0.0, 7}, {3, 4}, {0.0, 7}, {5.5, 1e-300}, {9, 9}};
  const agents::GoalBook book(group_of, goals);
  agents::States s{3, 1, {4, 1, 0}, std::vector<MovingDisk>(3), {goals[2], goals[3], goals[4]}};
  const Points sent = s.goals;
  book.compact(s);
  EXPECT_TRUE(s.goals.empty());
  // Robot 4 heads for group 0's second goal (robot 2's), 1 for group 1's second, 0 for the third.
  EXPECT_EQ(s.goal_index, (std::vector<int>{1, 1, 2}));
  const Points back = book.goals_of(s);
  ASSERT_EQ(back.size(), sent.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back[i].x()), std::bit_cast<std::uint64_t>(sent[i].x()));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back[i].y()), std::bit_cast<std::uint64_t>(sent[i].y()));
  }
  // A goal that is none of its group's (robot 1 heading for group 0's): the points stay.
  agents::States other{3, 1, {1}, std::vector<MovingDisk>(1), {goals[0]}};
  book.compact(other);
  EXPECT_TRUE(other.goal_index.empty());
  EXPECT_EQ(book.goals_of(other), Points{goals[0]});
  // A hint is tried first and checked bit for bit: a wrong one finds the goal all the same.
  EXPECT_EQ(book.index_of(4, goals[2], 1), 1);
  EXPECT_EQ(book.index_of(4, goals[2], 0), 1);
  EXPECT_EQ(book.index_of(4, goals[2], 99), 1);
  EXPECT_EQ(book.index_of(3, goals[3], 0), 1) << "hint 0 is -0.0, the goal 0.0";
  EXPECT_EQ(book.index_of(1, goals[0], 0), -1) << "not one of group 1's goals";
  EXPECT_EQ(book.index_of(6, goals[0]), -1) << "no such robot";
  // keep_one: the indices alone if every goal has one, else the points alone.
  agents::States mixed{3, 1, {4, 1}, std::vector<MovingDisk>(2), {goals[2], goals[0]}};
  mixed.goal_index = {1, -1};
  agents::GoalBook::keep_one(mixed);
  EXPECT_TRUE(mixed.goal_index.empty());
  EXPECT_EQ(mixed.goals, (Points{goals[2], goals[0]}));
  mixed.goal_index = {1, 0};
  agents::GoalBook::keep_one(mixed);
  EXPECT_TRUE(mixed.goals.empty());
  EXPECT_EQ(mixed.goal_index, (std::vector<int>{1, 0}));
  agents::GoalBook::keep_one(mixed);  // no points to choose against: left as it is
  EXPECT_EQ(mixed.goal_index, (std::vector<int>{1, 0}));
  // An index past its group's goals is refused, not read.
  agents::States bad{3, 1, {1}, std::vector<MovingDisk>(1), {}};
  bad.goal_index = {3};
  EXPECT_THROW(book.goals_of(bad), std::runtime_error);
}

TEST(Agents, WithCellsTheNeighboursPathsConnectToo) {
  // 600 robots in cells, 4 robot agents of 150: robot agent 3's step-0 cell copies held back
  // from the other robot agents. Until they come nobody begins; then sim's run. Every message is
  // then delivered twice too, the second copy late: still sim's run.
  Scenario s = scenario("tests/uncc600_short.yaml");
  s.controller.max_steps = 25;
  ASSERT_GT(CellGrid(s, step_reach(ControllerParams::from(s))).count(), 1);
  const SimResult sim = simulate(s, make_plan(s, 1, Method::kGrouped));
  const int groups = group_count(s, Method::kGrouped);
  const int agent3 = groups + 4;
  HeldRun run(
      s,
      [&](int from, int to, const agents::Message& m) {
        const auto* st = std::get_if<agents::States>(&m);
        return from == agent3 && to > groups && st && st->step == 0 && st->cell >= 0;
      },
      150);
  run.settle();
  ASSERT_FALSE(run.held.empty()) << "robot agent 3 sent no cell copy";
  ASSERT_FALSE(run.coordinator->done()) << run.held.size() << " held; roles " << run.roles.size();
  expect_not_begun(run);
  run.release();
  run.settle();
  ASSERT_TRUE(run.coordinator->done());
  expect_same(run.coordinator->result(), sim);
  // From step 1 on the robot agents name every goal by its index, in group and cell copies.
  int group_copies = 0, cell_copies = 0;
  for (const auto& sent : run.log) {
    const auto* st = std::get_if<agents::States>(&sent.m);
    if (!st || st->step < 1 || sent.from < run.first_robot_agent) continue;
    ++(st->cell >= 0 ? cell_copies : group_copies);
    EXPECT_TRUE(st->goals.empty()) << "step " << st->step << " from " << sent.from;
    EXPECT_EQ(st->goal_index.size(), st->robots.size());
  }
  EXPECT_GT(group_copies, 0);
  EXPECT_GT(cell_copies, 0);
  HeldRun twice(s, nullptr, 150, true);
  twice.settle();
  ASSERT_TRUE(twice.coordinator->done());
  expect_same(twice.coordinator->result(), sim);
}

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
