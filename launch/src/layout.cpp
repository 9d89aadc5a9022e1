#include "swarmform/launch/layout.hpp"

#include <algorithm>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

namespace swarmform::launch {

namespace {

// The index of cell (x, y) along a Hilbert curve through a 2^16 x 2^16 grid: cells close on
// the curve are close in the plane.
std::uint64_t hilbert(std::uint32_t x, std::uint32_t y) {
  std::uint64_t d = 0;
  for (std::uint32_t s = 1u << 15; s > 0; s /= 2) {
    const std::uint32_t rx = (x & s) ? 1 : 0, ry = (y & s) ? 1 : 0;
    d += std::uint64_t{s} * s * ((3 * rx) ^ ry);
    if (ry == 0) {  // rotate the quadrant
      if (rx == 1) {
        x = s - 1 - x;
        y = s - 1 - y;
      }
      std::swap(x, y);
    }
  }
  return d;
}

// Where p lies along the Hilbert curve through the box [lo, lo + size].
std::uint64_t curve_index(const Vec2& p, const Vec2& lo, const Vec2& size) {
  const Vec2 u =
      (p - lo).cwiseQuotient(size).cwiseMax(Vec2::Zero()).cwiseMin(Vec2::Ones()) * 65535.0;
  return hilbert(static_cast<std::uint32_t>(u.x()), static_cast<std::uint32_t>(u.y()));
}

// The box of the starts (never of zero size).
std::pair<Vec2, Vec2> bounds(const Points& starts) {
  Vec2 lo = starts.empty() ? Vec2::Zero() : starts[0], hi = lo;
  for (const auto& p : starts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, (hi - lo).cwiseMax(Vec2(1e-9, 1e-9))};
}

}  // namespace

std::vector<std::vector<int>> robot_host_layout(const Points& starts,
                                                const std::vector<int>& group_of, int hosts) {
  std::map<int, std::vector<int>> by_group;
  for (std::size_t i = 0; i < starts.size() && i < group_of.size(); ++i)
    by_group[group_of[i]].push_back(static_cast<int>(i));
  if (hosts < 1 || static_cast<std::size_t>(hosts) > by_group.size())
    throw std::invalid_argument("robot hosts: between 1 and the number of groups (" +
                                std::to_string(by_group.size()) + "), not " +
                                std::to_string(hosts));
  const auto [lo, size] = bounds(starts);
  std::vector<std::pair<std::uint64_t, const std::vector<int>*>> order;
  for (const auto& [group, robots] : by_group) {
    Vec2 sum = Vec2::Zero();
    for (int r : robots) sum += starts[static_cast<std::size_t>(r)];
    order.push_back({curve_index(sum / static_cast<double>(robots.size()), lo, size), &robots});
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  const auto h_count = static_cast<std::size_t>(hosts);
  std::vector<std::vector<int>> out(h_count);
  std::size_t total = 0, h = 0, done = 0;
  for (const auto& [key, robots] : order) total += robots->size();
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto& robots = *order[k].second;
    // On to the next host when this group would take this one further past its share than it
    // now is short of it, or when each host left needs one of the groups left.
    const std::size_t hosts_after = h_count - h - 1, groups_from_here = order.size() - k;
    if (!out[h].empty() && hosts_after > 0 &&
        (groups_from_here == hosts_after ||
         (2 * done + robots.size()) * h_count > 2 * (h + 1) * total))
      ++h;
    out[h].insert(out[h].end(), robots.begin(), robots.end());
    done += robots.size();
  }
  for (auto& ids : out) std::sort(ids.begin(), ids.end());
  return out;
}

std::vector<std::vector<int>> robot_agent_layout(const Points& starts,
                                                 const std::vector<int>& group_of, int per_agent) {
  const std::size_t n = starts.size();
  std::vector<std::vector<int>> agents;
  if (per_agent <= 1) {
    for (std::size_t i = 0; i < n; ++i) agents.push_back({static_cast<int>(i)});
    return agents;
  }
  const auto [lo, size] = bounds(starts);
  std::map<int, std::vector<std::pair<std::uint64_t, int>>> by_group;
  for (std::size_t i = 0; i < n; ++i)
    by_group[group_of[i]].push_back({curve_index(starts[i], lo, size), static_cast<int>(i)});
  // Groups in the Hilbert order of their median robot along the curve, so that whole groups
  // packed into one agent lie close together.
  std::vector<std::vector<std::pair<std::uint64_t, int>>> groups;
  for (auto& [group, robots] : by_group) {
    std::sort(robots.begin(), robots.end());
    groups.push_back(std::move(robots));
  }
  std::sort(groups.begin(), groups.end(),
            [](const auto& a, const auto& b) { return a[a.size() / 2] < b[b.size() / 2]; });
  std::vector<int> open;  // whole small groups packed together
  auto flush = [&] {
    if (open.empty()) return;
    std::sort(open.begin(), open.end());
    agents.push_back(std::move(open));
    open.clear();
  };
  for (const auto& robots : groups) {
    const std::size_t count = robots.size(), cap = static_cast<std::size_t>(per_agent);
    if (count <= cap) {  // a whole group: with the last ones while they fit
      if (open.size() + count > cap) flush();
      for (const auto& r : robots) open.push_back(r.second);
      continue;
    }
    flush();
    const std::size_t chunks = (count + cap - 1) / cap;
    for (std::size_t c = 0; c < chunks; ++c) {
      std::vector<int> ids;
      for (std::size_t k = c * count / chunks; k < (c + 1) * count / chunks; ++k)
        ids.push_back(robots[k].second);
      std::sort(ids.begin(), ids.end());
      agents.push_back(std::move(ids));
    }
  }
  flush();
  return agents;
}

std::vector<std::vector<int>> group_agent_layout(const std::vector<int>& groups, int per_agent) {
  std::vector<std::vector<int>> agents;
  if (groups.empty()) return agents;
  const std::size_t cap = static_cast<std::size_t>(std::max(1, per_agent));
  const std::size_t count = (groups.size() + cap - 1) / cap;
  for (std::size_t a = 0, first = 0; a < count; ++a) {
    const std::size_t size = (groups.size() - first) / (count - a);  // the rest, spread evenly
    agents.emplace_back(groups.begin() + static_cast<std::ptrdiff_t>(first),
                        groups.begin() + static_cast<std::ptrdiff_t>(first + size));
    first += size;
  }
  return agents;
}

}  // namespace swarmform::launch
