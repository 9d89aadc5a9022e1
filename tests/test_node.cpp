// The command line of the three processes is written and parsed in one place: what
// `swarmform run` writes (to_argv) parses back (add_process_options) to the same arguments.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "swarmform/error.hpp"
#include "swarmform/node/options.hpp"
#include "swarmform/node/process.hpp"

namespace swarmform::node {
namespace {

using agents::Role;

ProcessArgs parse(const std::vector<std::string>& argv, Role role) {
  CLI::App app{"test", "test"};
  ProcessArgs a;
  add_process_options(app, a, role);
  std::vector<const char*> c;
  for (const auto& s : argv) c.push_back(s.c_str());
  app.parse(static_cast<int>(c.size()), c.data());
  return a;
}

void expect_same(const ProcessArgs& x, const ProcessArgs& y) {
  EXPECT_EQ(x.scenario, y.scenario);
  EXPECT_EQ(x.seed, y.seed);
  EXPECT_EQ(x.method, y.method);
  EXPECT_EQ(x.clock, y.clock);
  EXPECT_EQ(x.dds, y.dds);
  EXPECT_EQ(x.domain, y.domain);
  EXPECT_EQ(x.address, y.address);
  EXPECT_EQ(x.peers, y.peers);
  EXPECT_EQ(x.max_participants, y.max_participants);
  EXPECT_EQ(x.twins, y.twins);
  EXPECT_EQ(x.lost_after_s, y.lost_after_s);
  EXPECT_EQ(x.start_timeout_s, y.start_timeout_s);
  EXPECT_EQ(x.stats, y.stats);
  EXPECT_EQ(x.out, y.out);
  EXPECT_EQ(x.trajectory_every, y.trajectory_every);
  EXPECT_EQ(x.groups, y.groups);
  EXPECT_EQ(x.threads, y.threads);
  EXPECT_EQ(x.robots, y.robots);
  EXPECT_EQ(x.agent, y.agent);
}

TEST(Node, WrittenArgumentsParseBackForEveryRole) {
  ProcessArgs a;
  a.scenario = "/x/zzu.yaml";
  a.seed = 1234567890123ull;
  a.method = Method::kWhole;
  a.clock = Clock::kRealtime;
  a.dds = Vendor::kFastDds;
  a.domain = 17;
  a.address = "10.1.0.2";
  a.peers = {"10.1.0.1", "10.1.0.2"};
  a.max_participants = 40;
  a.twins = Twins::kOff;
  a.lost_after_s = 2.5;
  a.start_timeout_s = 12;
  a.stats = "/tmp/logs/x.stats.json";
  ProcessArgs c = a;
  c.out = "/tmp/out dir";
  c.trajectory_every = 16;
  expect_same(parse(to_argv("coordinator", c, Role::kCoordinator), Role::kCoordinator), c);
  ProcessArgs g = a;
  g.groups = "2-4,7";
  g.threads = 3;
  expect_same(parse(to_argv("group_agent", g, Role::kGroupAgent), Role::kGroupAgent), g);
  ProcessArgs r = a;
  r.robots = "0-3,8";
  r.threads = 2;
  r.agent = 5;
  expect_same(parse(to_argv("robot_agent", r, Role::kRobotAgent), Role::kRobotAgent), r);
  ProcessArgs defaults;
  defaults.scenario = "s.yaml";
  defaults.robots = "1";
  expect_same(parse(to_argv("robot_agent", defaults, Role::kRobotAgent), Role::kRobotAgent),
              defaults);
}

TEST(Node, BadChoiceNamesTheOption) {
  try {
    parse({"robot_agent", "--scenario", "s.yaml", "--robots", "1", "--dds", "rti"},
          Role::kRobotAgent);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--dds");
    EXPECT_EQ(e.problem(), "'rti': use fastdds or cyclonedds");
  }
}

// The "THPeligible" line of /proc/self/smaps for the mapping that holds `p` (-1: none).
[[maybe_unused]] int thp_eligible(const void* p) {  // unused under ASan
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t lo = 0, hi = 0;
    if (std::sscanf(line.c_str(), "%lx-%lx ", &lo, &hi) == 2 && line.find(':') > line.find('-')) {
      inside = lo <= at && at < hi;
      continue;
    }
    if (inside && line.rfind("THPeligible:", 0) == 0) return std::atoi(line.c_str() + 12);
  }
  return -1;
}

TEST(Node, TheHeapIsMarkedForHugePagesWhereTheKernelOffersThem) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "a no-op under ASan";
#else
  std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
  std::stringstream text;
  text << mode.rdbuf();
  if (!mode || text.str().find("[never]") != std::string::npos)
    GTEST_SKIP() << "no transparent huge pages here";
  use_huge_pages_for_heap();
  // Blocks below the mmap threshold come from the heap, in the marked range; each still works.
  std::vector<char*> blocks;
  for (int k = 0; k < 8; ++k) {
    auto* b = static_cast<char*>(std::malloc(std::size_t{8} << 20));
    ASSERT_NE(b, nullptr);
    std::memset(b, k, std::size_t{8} << 20);
    blocks.push_back(b);
  }
  for (char* b : blocks) EXPECT_EQ(thp_eligible(b + (std::size_t{4} << 20)), 1);
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    EXPECT_EQ(blocks[k][12345], static_cast<char>(k));
    std::free(blocks[k]);
  }
  void* large = std::malloc(std::size_t{64} << 20);  // above the threshold: its own mapping
  ASSERT_NE(large, nullptr);
  std::free(large);
#endif
}

}  // namespace
}  // namespace swarmform::node
