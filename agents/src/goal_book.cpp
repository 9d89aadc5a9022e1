#include "swarmform/agents/goal_book.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>

namespace swarmform::agents {

namespace {
std::pair<std::uint64_t, std::uint64_t> bits(const Vec2& p) {
  return {std::bit_cast<std::uint64_t>(p.x()), std::bit_cast<std::uint64_t>(p.y())};
}
}  // namespace

GoalBook::GoalBook(const std::vector<int>& group_of, const Points& goals) : group_of_(group_of) {
  for (std::size_t i = 0; i < group_of.size() && i < goals.size(); ++i) {
    const int g = group_of[i];
    if (g < 0) continue;
    const auto k = static_cast<std::size_t>(g);
    if (k >= goals_.size()) goals_.resize(k + 1), index_.resize(k + 1);
    index_[k].try_emplace(bits(goals[i]), static_cast<int>(goals_[k].size()));
    goals_[k].push_back(goals[i]);
  }
}

void GoalBook::compact(States& s) const {
  if (s.goals.size() != s.robots.size() || s.goals.empty()) return;
  s.goal_index.clear();
  for (std::size_t i = 0; i < s.robots.size(); ++i)
    s.goal_index.push_back(index_of(s.robots[i], s.goals[i]));
  keep_one(s);
}

int GoalBook::index_of(int id, const Vec2& goal, int hint) const {
  const auto k = static_cast<std::size_t>(id);
  if (id < 0 || k >= group_of_.size() || group_of_[k] < 0) return -1;
  const auto g = static_cast<std::size_t>(group_of_[k]);
  const Bits b = bits(goal);
  if (hint >= 0 && static_cast<std::size_t>(hint) < goals_[g].size() &&
      bits(goals_[g][static_cast<std::size_t>(hint)]) == b)
    return hint;
  const auto it = index_[g].find(b);
  return it == index_[g].end() ? -1 : it->second;
}

void GoalBook::keep_one(States& s) {
  if (s.goals.empty()) return;
  if (s.goal_index.size() != s.goals.size() ||
      std::find(s.goal_index.begin(), s.goal_index.end(), -1) != s.goal_index.end())
    s.goal_index.clear();
  else
    s.goals.clear();
}

Points GoalBook::goals_of(const States& s) const {
  if (s.goal_index.empty()) return s.goals;
  if (s.goal_index.size() != s.robots.size())
    throw std::runtime_error("malformed States message: one goal per robot");
  Points goals;
  goals.reserve(s.goal_index.size());
  for (std::size_t i = 0; i < s.goal_index.size(); ++i) {
    const auto id = static_cast<std::size_t>(s.robots[i]);
    const int g = id < group_of_.size() ? group_of_[id] : -1;
    const int j = s.goal_index[i];
    if (g < 0 || j < 0 || static_cast<std::size_t>(j) >= goals_[static_cast<std::size_t>(g)].size())
      throw std::runtime_error("malformed States message: no such goal");
    goals.push_back(goals_[static_cast<std::size_t>(g)][static_cast<std::size_t>(j)]);
  }
  return goals;
}

}  // namespace swarmform::agents
