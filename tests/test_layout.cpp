// Which robots and groups each agent of `swarmform run` and `swarmform launch` hosts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>
#include <vector>

#include "swarmform/launch/layout.hpp"

using namespace swarmform;

TEST(Layout, GroupAgentsTakeEveryGroupOnceInOrderAndEvenly) {
  for (int groups : {1, 3, 7, 20, 100})
    for (int per_agent : {1, 2, 3, 8, 13, 100}) {
      SCOPED_TRACE(testing::Message() << groups << " groups, " << per_agent << " per agent");
      std::vector<int> ids(static_cast<std::size_t>(groups));
      std::iota(ids.begin(), ids.end(), 0);
      const auto agents = launch::group_agent_layout(ids, per_agent);
      EXPECT_EQ(agents.size(), static_cast<std::size_t>((groups + per_agent - 1) / per_agent));
      std::vector<int> seen;
      std::size_t least = ids.size(), most = 0;
      for (const auto& a : agents) {
        ASSERT_FALSE(a.empty());
        EXPECT_LE(a.size(), static_cast<std::size_t>(per_agent));
        least = std::min(least, a.size());
        most = std::max(most, a.size());
        seen.insert(seen.end(), a.begin(), a.end());
      }
      EXPECT_EQ(seen, ids);         // each once, in order: each agent a contiguous run
      EXPECT_LE(most - least, 1u);  // near-equal
    }
  EXPECT_TRUE(launch::group_agent_layout({}, 4).empty());
  EXPECT_EQ(launch::group_agent_layout({2, 5, 9}, 2), (std::vector<std::vector<int>>{{2}, {5, 9}}));
}

TEST(Layout, RobotAgentsHostEveryRobotOnceAndKeepGroupsTogether) {
  // Four groups of 25 robots on a line, in blocks: an agent of 25 hosts exactly one group.
  Points starts;
  std::vector<int> group_of;
  for (int i = 0; i < 100; ++i) {
    starts.emplace_back(static_cast<double>(i), 0.0);
    group_of.push_back(i / 25);
  }
  for (int per_agent : {1, 7, 25, 50, 100}) {
    SCOPED_TRACE(testing::Message() << per_agent << " robots per agent");
    const auto agents = launch::robot_agent_layout(starts, group_of, per_agent);
    std::set<int> seen;
    for (const auto& a : agents) {
      EXPECT_LE(a.size(), static_cast<std::size_t>(per_agent));
      for (int id : a) EXPECT_TRUE(seen.insert(id).second) << "robot " << id << " twice";
      if (per_agent <= 25) {
        std::set<int> groups;
        for (int id : a) groups.insert(group_of[static_cast<std::size_t>(id)]);
        EXPECT_EQ(groups.size(), 1u) << "an agent no larger than a group spans one group";
      }
    }
    EXPECT_EQ(seen.size(), 100u);
    if (per_agent == 1) {
      for (std::size_t i = 0; i < agents.size(); ++i)
        EXPECT_EQ(agents[i], std::vector<int>{static_cast<int>(i)});
    }
  }
}

TEST(Layout, RobotHostsTakeWholeGroupsThatLieTogether) {
  // Four far-apart blobs at the corners of a square, three groups of 10 robots in each; the
  // group ids are dealt so that consecutive ids lie in different blobs.
  Points starts;
  std::vector<int> group_of;
  const Vec2 corners[4] = {{0, 0}, {1000, 0}, {0, 1000}, {1000, 1000}};
  auto blob_of = [](int group) { return group % 4; };
  for (int g = 0; g < 12; ++g)
    for (int k = 0; k < 10; ++k) {
      starts.push_back(corners[blob_of(g)] + Vec2(g * 3.0 + k * 0.1, k * 0.2));
      group_of.push_back(g);
    }
  for (int hosts = 1; hosts <= 12; ++hosts) {
    SCOPED_TRACE(testing::Message() << hosts << " hosts");
    const auto out = launch::robot_host_layout(starts, group_of, hosts);
    ASSERT_EQ(out.size(), static_cast<std::size_t>(hosts));
    std::map<int, int> host_of_group;
    std::set<int> seen;
    std::size_t least = starts.size(), most = 0;
    for (std::size_t h = 0; h < out.size(); ++h) {
      ASSERT_FALSE(out[h].empty());
      EXPECT_TRUE(std::is_sorted(out[h].begin(), out[h].end()));
      least = std::min(least, out[h].size());
      most = std::max(most, out[h].size());
      for (int id : out[h]) {
        EXPECT_TRUE(seen.insert(id).second) << "robot " << id << " twice";
        const auto [it, fresh] =
            host_of_group.try_emplace(group_of[static_cast<std::size_t>(id)], static_cast<int>(h));
        EXPECT_EQ(it->second, static_cast<int>(h)) << "group " << it->first << " split";
      }
    }
    EXPECT_EQ(seen.size(), starts.size());
    if (12 % hosts == 0) {
      EXPECT_EQ(most, least) << "groups of one size deal out evenly";
    }
    // With 1, 2 or 4 hosts no blob is split: its three groups are on one host.
    if (4 % hosts == 0) {
      for (int g = 0; g < 12; ++g)
        EXPECT_EQ(host_of_group[g], host_of_group[blob_of(g)]) << "group " << g;
    }
    if (hosts == 4) {
      std::set<int> blob_hosts;
      for (int b = 0; b < 4; ++b) blob_hosts.insert(host_of_group[b]);
      EXPECT_EQ(blob_hosts.size(), 4u) << "a blob per host";
    }
  }
  // Groups of unequal sizes (1 to 30 robots, scattered): each host within one group's size of
  // its share.
  Points scattered;
  std::vector<int> sized;
  std::size_t largest = 0;
  for (int g = 0; g < 20; ++g) {
    const int size = 1 + (g * 7919) % 30;
    largest = std::max(largest, static_cast<std::size_t>(size));
    for (int k = 0; k < size; ++k) {
      scattered.emplace_back((g * 37) % 11 * 100.0 + k, (g * 53) % 7 * 100.0);
      sized.push_back(g);
    }
  }
  for (int hosts = 1; hosts <= 8; ++hosts) {
    const auto out = launch::robot_host_layout(scattered, sized, hosts);
    const double share = static_cast<double>(scattered.size()) / hosts;
    for (const auto& ids : out)
      EXPECT_LE(std::abs(static_cast<double>(ids.size()) - share), static_cast<double>(largest))
          << hosts << " hosts: " << ids.size() << " robots for a share of " << share;
  }
  EXPECT_THROW(launch::robot_host_layout(starts, group_of, 0), std::invalid_argument);
  EXPECT_THROW(launch::robot_host_layout(starts, group_of, 13), std::invalid_argument);
}
