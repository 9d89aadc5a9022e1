// Every group's goals, from the grouping. A States sample names each robot's goal by its index
// into its group's goals (4 bytes, as commands do) instead of the point (16): about a quarter
// of the bytes of every step. The points come back bit for bit, and a sample whose goals are
// not all its groups' keeps the points, so the run is exact either way.
#pragma once

#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "swarmform/agents/messages.hpp"

namespace swarmform::agents {

class GoalBook {
 public:
  GoalBook() = default;
  // `group_of` and `goals` by robot id, as the grouping gives them; a group's goals are those
  // of its robots in ascending id order.
  GoalBook(const std::vector<int>& group_of, const Points& goals);
  bool empty() const { return group_of_.empty(); }
  // Group `group`'s goals, which indices name (a group of the grouping).
  const Points& goals(int group) const { return goals_.at(static_cast<std::size_t>(group)); }
  // s.goals as s.goal_index, if every goal is one of its robot's group's; else s as it is (a
  // whole sample at once; a robot agent indexes each robot once for all its copies instead).
  void compact(States& s) const;
  // The index of `goal` among robot `id`'s group's goals, or -1 if it is none of them. `hint`
  // (the index it had last step, say) is tried first: a robot's goal rarely changes.
  int index_of(int id, const Vec2& goal, int hint = -1) const;
  // s with both its goals and their indices (-1 for none): the indices alone if every goal has
  // one, else the points alone. A sample without points is left as it is.
  static void keep_one(States& s);
  // The goal of each robot of `s`, from its points or its indices; throws std::runtime_error
  // if an index names no goal of the robot's group (the ids are check_states's).
  Points goals_of(const States& s) const;

 private:
  using Bits = std::pair<std::uint64_t, std::uint64_t>;
  std::vector<int> group_of_;
  std::vector<Points> goals_;               // by group
  std::vector<std::map<Bits, int>> index_;  // by group: a goal's bits -> its index
};

}  // namespace swarmform::agents
