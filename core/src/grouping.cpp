// The transportation step is hand-written: it is the heart of the grouping and no Debian
// library solves min-cost flow for this shape. It is successive shortest paths in which the
// only nodes are the K groups: a path moves robots group to group, and the cheapest move from
// group g to group h is kept in a lazy heap per (g, h), so one augmentation costs
// O(K^2 + K log N) instead of a search over all N robots.
#include "swarmform/grouping.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <queue>
#include <stdexcept>

#include "swarmform/rng.hpp"

namespace swarmform {

namespace {

struct Move {
  double key;  // cost(r, to) - cost(r, from)
  int robot;
  unsigned stamp;
  bool operator>(const Move& o) const { return key > o.key || (key == o.key && robot > o.robot); }
};
using MoveHeap = std::priority_queue<Move, std::vector<Move>, std::greater<Move>>;

}  // namespace

std::vector<int> transport_assign(const Points& points, const Points& centroids,
                                  const std::vector<int>& sizes, std::vector<double>* prices) {
  const int n = static_cast<int>(points.size());
  const int k = static_cast<int>(centroids.size());
  if (static_cast<int>(sizes.size()) != k || std::accumulate(sizes.begin(), sizes.end(), 0) != n)
    throw std::invalid_argument("transport_assign: group sizes must add up to the point count");
  std::vector<double> cost(static_cast<std::size_t>(n) * k);
  auto c = [&](int r, int g) -> double& { return cost[static_cast<std::size_t>(r) * k + g]; };
  for (int r = 0; r < n; ++r)
    for (int g = 0; g < k; ++g) c(r, g) = (points[r] - centroids[g]).squaredNorm();

  std::vector<int> group(n, -1), load(k, 0);
  std::vector<unsigned> stamp(n, 0);
  // Robot r in g: c(r,g) + price[g] <= c(r,h) + price[h]. Before any robot is placed there is
  // no residual edge, so any prices are valid to start from.
  std::vector<double> price =
      prices && static_cast<int>(prices->size()) == k ? *prices : std::vector<double>(k, 0);
  std::vector<MoveHeap> heaps(static_cast<std::size_t>(k) * k);
  auto heap = [&](int from, int to) -> MoveHeap& {
    return heaps[static_cast<std::size_t>(from) * k + to];
  };
  // The heaps of group g are built only when a search first leaves g (most robots go straight
  // to a group with room, and then no heap is ever needed), and kept up to date after that.
  std::vector<char> built(k, 0);
  auto push_moves = [&](int r, int g) {
    for (int h = 0; h < k; ++h)
      if (h != g) heap(g, h).push(Move{c(r, h) - c(r, g), r, stamp[r]});
  };
  auto ensure_built = [&](int g) {
    if (built[g]) return;
    built[g] = 1;
    for (int r = 0; r < n; ++r)
      if (group[r] == g) push_moves(r, g);
  };
  auto place = [&](int r, int g) {
    if (group[r] >= 0) --load[group[r]];
    group[r] = g;
    ++load[g];
    ++stamp[r];
    if (built[g]) push_moves(r, g);
  };
  auto best_move = [&](int from, int to) -> const Move* {
    MoveHeap& hp = heap(from, to);
    while (!hp.empty() &&
           (group[hp.top().robot] != from || hp.top().stamp != stamp[hp.top().robot]))
      hp.pop();
    return hp.empty() ? nullptr : &hp.top();
  };

  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(k);
  std::vector<int> via_group(k), via_robot(k);
  std::vector<char> settled(k);
  for (int i = 0; i < n; ++i) {
    double base = inf;
    for (int g = 0; g < k; ++g) base = std::min(base, c(i, g) + price[g]);
    for (int g = 0; g < k; ++g) {
      dist[g] = c(i, g) + price[g] - base;
      via_group[g] = -1;
      via_robot[g] = i;
      settled[g] = 0;
    }
    int target = -1;
    std::vector<int> order;
    while (target < 0) {
      int g = -1;
      for (int h = 0; h < k; ++h)
        if (!settled[h] && (g < 0 || dist[h] < dist[g])) g = h;
      if (load[g] < sizes[g]) {
        target = g;
        break;
      }
      settled[g] = 1;
      order.push_back(g);
      ensure_built(g);
      for (int h = 0; h < k; ++h) {
        if (settled[h]) continue;
        const Move* m = best_move(g, h);
        if (!m) continue;
        const double d = dist[g] + m->key + price[h] - price[g];
        if (d < dist[h]) {
          dist[h] = d;
          via_group[h] = g;
          via_robot[h] = m->robot;
        }
      }
    }
    for (int g : order) price[g] += dist[target] - dist[g];
    // Walk the path back: each robot on it moves one group along.
    for (int h = target; h >= 0;) {
      const int from = via_group[h];
      place(via_robot[h], h);
      h = from;
    }
  }
  if (prices) *prices = price;
  return group;
}

namespace {

Points centroids_of(const Points& points, const std::vector<int>& group, int k) {
  Points sum(k, Vec2::Zero());
  std::vector<int> count(k, 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    sum[group[i]] += points[i];
    ++count[group[i]];
  }
  for (int g = 0; g < k; ++g) sum[g] /= count[g];
  return sum;
}

double objective_of(const Points& points, const std::vector<int>& group, const Points& centroids) {
  double sum = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
    sum += (points[i] - centroids[group[i]]).squaredNorm();
  return sum;
}

Points dispersed_start(const Points& points, int k, Rng& rng) {
  Points chosen{points[rng.below(points.size())]};
  std::vector<double> nearest(points.size(), std::numeric_limits<double>::infinity());
  while (static_cast<int>(chosen.size()) < k) {
    std::size_t far = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      nearest[i] = std::min(nearest[i], (points[i] - chosen.back()).squaredNorm());
      if (nearest[i] > nearest[far]) far = i;
    }
    chosen.push_back(points[far]);
  }
  return chosen;
}

struct Run {
  std::vector<int> group;
  Points centroids;
  double objective = std::numeric_limits<double>::infinity();
  int iterations = 0;
};

// Lloyd iterations with the exact transportation step, from the given centroids.
Run kmeans(const Points& starts, Points centroids, const std::vector<int>& sizes,
           int max_iterations) {
  const int k = static_cast<int>(sizes.size());
  Run run;
  run.centroids = std::move(centroids);
  std::vector<double> prices;  // carried from one step to the next
  while (run.iterations < max_iterations) {
    ++run.iterations;
    std::vector<int> next = transport_assign(starts, run.centroids, sizes, &prices);
    if (next == run.group) break;  // same groups, so the same centroids: a fixed point
    Points next_centroids = centroids_of(starts, next, k);
    const double next_objective = objective_of(starts, next, next_centroids);
    // Each step can only lower the objective; among ties (points on a grid) it could cycle
    // through equal-cost groupings, so a step that does not lower it ends the run.
    if (!run.group.empty() && !(next_objective < run.objective - 1e-12 * run.objective)) break;
    run.group = std::move(next);
    run.centroids = std::move(next_centroids);
    run.objective = next_objective;
  }
  return run;
}

}  // namespace

Grouping group_robots(const Points& starts, const std::vector<int>& sizes,
                      const GroupingOptions& options) {
  const int k = static_cast<int>(sizes.size());
  if (k == 0 || starts.empty()) throw std::invalid_argument("group_robots: nothing to group");
  Grouping best;
  best.objective = std::numeric_limits<double>::infinity();
  Rng rng(options.seed);
  for (int restart = 0; restart < std::max(1, options.restarts); ++restart) {
    Run run = kmeans(starts, dispersed_start(starts, k, rng), sizes, options.max_iterations);
    // Which cluster gets which size is fixed by the start, and Lloyd steps cannot undo a bad
    // pairing (a cluster of 11 robots labelled for 10). Swap the centroids of two groups of
    // different sizes and iterate again while that lowers the objective.
    for (bool improved = true; improved;) {
      improved = false;
      for (int a = 0; a < k; ++a) {
        for (int b = a + 1; b < k; ++b) {
          if (sizes[a] == sizes[b]) continue;
          Points swapped = run.centroids;
          std::swap(swapped[a], swapped[b]);
          Run other = kmeans(starts, std::move(swapped), sizes, options.max_iterations);
          if (other.objective < run.objective - 1e-12 * run.objective) {
            run = std::move(other);
            improved = true;
          }
        }
      }
    }
    if (run.objective < best.objective)
      best = Grouping{run.group, run.centroids, run.objective, run.iterations, restart};
  }
  // Among groups of equal size the labels are interchangeable: order them left to right.
  std::vector<int> relabel(k);
  std::iota(relabel.begin(), relabel.end(), 0);
  std::vector<char> done(k, 0);
  for (int g = 0; g < k; ++g) {
    if (done[g]) continue;
    std::vector<int> same;
    for (int h = g; h < k; ++h)
      if (sizes[h] == sizes[g]) same.push_back(h), done[h] = 1;
    std::vector<int> by_x = same;
    std::sort(by_x.begin(), by_x.end(), [&](int a, int b) {
      const Vec2 &ca = best.centroids[a], &cb = best.centroids[b];
      return ca.x() < cb.x() ||
             (ca.x() == cb.x() && (ca.y() < cb.y() || (ca.y() == cb.y() && a < b)));
    });
    for (std::size_t i = 0; i < same.size(); ++i) relabel[by_x[i]] = same[i];
  }
  Points centroids(k);
  for (int g = 0; g < k; ++g) centroids[relabel[g]] = best.centroids[g];
  best.centroids = centroids;
  for (int& g : best.group_of) g = relabel[g];
  return best;
}

}  // namespace swarmform
