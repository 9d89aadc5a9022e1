// Which robots each robot agent of `swarmform run` hosts. Traffic follows the layout: a robot
// agent hears the groups of its robots and the cells near them, so each agent gets robots of
// one group (K-means groups are spatial clusters of the starts) that start close together.
#pragma once

#include <vector>

#include "swarmform/geometry.hpp"

namespace swarmform::launch {

// The robots of each agent, at most `per_agent` each. The robots of each group (group_of[i]
// is robot i's) are ordered along a Hilbert curve through their starts; a group larger than
// `per_agent` is cut into chunks of near-equal size, smaller ones are packed whole, groups
// close on the curve together. With one robot per agent, agent i hosts robot i.
std::vector<std::vector<int>> robot_agent_layout(const Points& starts,
                                                 const std::vector<int>& group_of, int per_agent);

// Which robots each of `hosts` robot hosts runs (a launch plan's `robots`, deploy/README.md):
// whole groups, in the Hilbert order of the centroids of their starts, cut into `hosts` runs of
// near-equal robot count. Each host's robots then lie together, and the robot agents of two
// hosts share only the cells at their border. Needs 1 <= hosts <= the number of groups
// (std::invalid_argument otherwise); the ids of each host ascend.
std::vector<std::vector<int>> robot_host_layout(const Points& starts,
                                                const std::vector<int>& group_of, int hosts);

// Which groups each group agent hosts: `groups` (ascending ids) cut in order into as few
// agents as hold at most `per_agent` each, of near-equal size.
std::vector<std::vector<int>> group_agent_layout(const std::vector<int>& groups, int per_agent);

}  // namespace swarmform::launch
