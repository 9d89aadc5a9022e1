// The transportation step is hand-written: it is the heart of the grouping and no Debian
// library solves min-cost flow for this shape. It is successive shortest paths in which the
// only nodes are the K groups: a path moves robots group to group, and the cheapest move from
// group g to group h (over g's robots) is kept per (g, h), computed when a search first needs
// it and kept up to date as robots move, so one augmentation costs O(K^2) plus, now and then,
// a rescan of a group. In groups of 400 robots or more each pair keeps its kTop cheapest moves
// and a floor under every move it does not keep, so a rescan is needed only once those kept
// have left (at 16,000 robots in 16 groups, rescans after each departure were two thirds of
// the grouping's time); smaller groups keep the cheapest move only. Between
// K-means steps the previous grouping and prices are kept: only the robots that are no longer
// in a cheapest group are re-inserted.
#include "swarmform/grouping.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <thread>

#include "swarmform/parallel.hpp"
#include "swarmform/rng.hpp"

namespace swarmform {

namespace {

// The state of one transportation solve: robots in groups, and the cheapest move per pair.
class Transport {
 public:
  // Buffers for `points` and `k` groups, kept from one K-means step to the next.
  Transport(const Points& points, int k)
      : points_(points),
        n_(static_cast<int>(points.size())),
        k_(k),
        box_(k_),
        cost_(static_cast<std::size_t>(n_) * k_),
        group_(n_, -1),
        slot_(n_, -1),
        members_(k_),
        fresh_(static_cast<std::size_t>(k_) * k_, 0),
        lazy_(n_ >= kLazyGroupSize * k_) {
    if (lazy_)
      top_.resize(fresh_.size());
    else
      best_.resize(fresh_.size());
  }

  // No robot placed; the costs to `centroids` (k of them).
  void reset(const Points& centroids) {
    centroids_ = &centroids;
    double reach = 0;  // the largest coordinate, for the rounding margin of lower_bound
    for (int r = 0; r < n_; ++r) {
      const Vec2 p = points_[r];
      reach = std::max(reach, p.cwiseAbs().maxCoeff());
      double* row = &cost_[static_cast<std::size_t>(r) * k_];
      for (int g = 0; g < k_; ++g) row[g] = (p - centroids[g]).squaredNorm();
    }
    for (const auto& c : centroids) reach = std::max(reach, c.cwiseAbs().maxCoeff());
    margin_ = 1e-9 * (1 + 16 * reach * reach);
    std::fill(group_.begin(), group_.end(), -1);
    for (auto& m : members_) m.clear();
    std::fill(box_.begin(), box_.end(), Box{});
    std::fill(fresh_.begin(), fresh_.end(), 0);
  }

  double c(int r, int g) const { return cost_[static_cast<std::size_t>(r) * k_ + g]; }
  int robots() const { return n_; }
  int load(int g) const { return static_cast<int>(members_[g].size()); }
  const std::vector<int>& groups() const { return group_; }

  void place(int r, int g) {
    if (const int old = group_[r]; old >= 0) {
      auto& m = members_[old];
      const int last = m.back();
      m[slot_[r]] = last;
      slot_[last] = slot_[r];
      m.pop_back();
      // Large groups: its kept moves out of `old` are dropped when they come first. Small
      // ones keep only the cheapest move, rescanned when its robot leaves (cheaper for them).
      if (!lazy_)
        for (int h = 0; h < k_; ++h) {
          const std::size_t e = pair(old, h);
          if (fresh_[e] && best_[e].robot == r) fresh_[e] = 0;
        }
    }
    group_[r] = g;
    slot_[r] = static_cast<int>(members_[g].size());
    members_[g].push_back(r);
    box_[g].extend(points_[r]);
    for (int h = 0; h < k_; ++h) {
      const std::size_t e = pair(g, h);
      if (h == g || !fresh_[e]) continue;
      const Move x{c(r, h) - c(r, g), r};
      if (lazy_)
        top_[e].offer(x);
      else if (x.before(best_[e]))
        best_[e] = x;
    }
  }

  // The cheapest move of a robot from `from` to `to`: key c(r, to) - c(r, from), ties to the
  // lower robot; robot -1 if `from` is empty.
  struct Move {
    double key = std::numeric_limits<double>::infinity();
    int robot = -1;
    bool before(const Move& o) const { return key < o.key || (key == o.key && robot < o.robot); }
  };
  Move best_move(int from, int to) {
    const std::size_t e = pair(from, to);
    if (!lazy_) {
      if (!fresh_[e]) rescan(from, to);
      return best_[e];
    }
    if (fresh_[e]) {
      Top& t = top_[e];
      while (t.size > 0 && group_[t.m[0].robot] != from) t.drop_first();  // it left `from`
      if (t.size > 0) return t.m[0];  // every move kept comes before the floor, the rest after
    }
    rescan(from, to);
    return top_[e].size > 0 ? top_[e].m[0] : Move{};
  }
  bool known(int from, int to) const { return fresh_[pair(from, to)]; }

  // At most the key of best_move(from, to), in O(1): the key c(r, to) - c(r, from) is linear
  // in the robot's position, so its least value over a box around the group's robots bounds
  // it. (The box may be larger than the group: robots that left are not taken out.)
  double lower_bound(int from, int to) const {
    const Box& b = box_[from];
    if (b.empty()) return std::numeric_limits<double>::infinity();
    const Points& c = *centroids_;
    const Vec2 u = 2 * (c[from] - c[to]);
    const double x = u.x() > 0 ? u.x() * b.lo.x() : u.x() * b.hi.x();
    const double y = u.y() > 0 ? u.y() * b.lo.y() : u.y() * b.hi.y();
    return x + y + c[to].squaredNorm() - c[from].squaredNorm() - margin_;
  }

 private:
  std::size_t pair(int g, int h) const { return static_cast<std::size_t>(g) * k_ + h; }
  // The kTop cheapest moves of a pair in order, and a floor: every kept move comes before it
  // and every move of the group's robots not kept does not, so the first kept move of a robot
  // still in the group is the pair's cheapest. A move is kept only if it comes before the
  // floor; one pushed out becomes the floor.
  static constexpr int kTop = 8;
  static constexpr int kLazyGroupSize = 400;  // robots per group from which moves are kept
  struct Top {
    std::array<Move, kTop> m;
    int size = 0;
    Move floor;  // infinite: every move is kept
    void offer(const Move& x) {
      if (!x.before(floor)) return;
      int at = size;
      while (at > 0 && x.before(m[at - 1])) --at;
      if (size == kTop) {
        if (at == kTop) {  // after every kept one: it is the floor now
          floor = x;
          return;
        }
        if (m[kTop - 1].before(floor)) floor = m[kTop - 1];
        --size;
      }
      for (int i = size; i > at; --i) m[i] = m[i - 1];
      m[at] = x;
      ++size;
    }
    void drop_first() {
      for (int i = 1; i < size; ++i) m[i - 1] = m[i];
      --size;
    }
  };
  void rescan(int from, int to) {
    fresh_[pair(from, to)] = 1;
    if (!lazy_) {
      Move best;
      for (int r : members_[from])
        if (const Move x{c(r, to) - c(r, from), r}; x.before(best)) best = x;
      best_[pair(from, to)] = best;
      return;
    }
    Top& t = top_[pair(from, to)];
    t = Top{};
    for (int r : members_[from]) t.offer({c(r, to) - c(r, from), r});
  }
  struct Box {
    Vec2 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    Vec2 hi = -lo;
    bool empty() const { return lo.x() > hi.x(); }
    void extend(const Vec2& p) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  };
  const Points& points_;
  const Points* centroids_ = nullptr;
  int n_, k_;
  std::vector<Box> box_;      // around each group's robots
  std::vector<double> cost_;  // robot-major
  std::vector<int> group_, slot_;
  std::vector<std::vector<int>> members_;
  std::vector<Move> best_;  // per pair: its cheapest move (small groups)
  std::vector<Top> top_;    // per pair: its kTop cheapest and a floor (large groups)
  std::vector<char> fresh_;
  bool lazy_;
  double margin_ = 0;
};

// transport_assign on t's buffers.
std::vector<int> solve(Transport& t, const Points& centroids, const std::vector<int>& sizes,
                       std::vector<double>* prices, const std::vector<int>* warm) {
  const int n = t.robots();
  const int k = static_cast<int>(centroids.size());
  if (static_cast<int>(sizes.size()) != k || std::accumulate(sizes.begin(), sizes.end(), 0) != n)
    throw std::invalid_argument("transport_assign: group sizes must add up to the point count");
  t.reset(centroids);
  // Robot r in g: c(r,g) + price[g] <= c(r,h) + price[h]. Before any robot is placed there is
  // no residual edge, so any prices are valid to start from.
  std::vector<double> price =
      prices && static_cast<int>(prices->size()) == k ? *prices : std::vector<double>(k, 0);
  auto cheapest = [&](int r) {
    double base = std::numeric_limits<double>::infinity();
    for (int g = 0; g < k; ++g) base = std::min(base, t.c(r, g) + price[g]);
    return base;
  };
  // A warm start keeps every robot that sits in a cheapest group under the prices (so the
  // invariant holds); the others are inserted as if new.
  std::vector<int> pending;
  bool warm_ok = warm && static_cast<int>(warm->size()) == n;
  if (warm_ok) {
    std::vector<int> load(k, 0);
    for (int g : *warm) warm_ok = warm_ok && g >= 0 && g < k && ++load[g] <= sizes[g];
  }
  for (int r = 0; r < n; ++r) {
    if (warm_ok) {
      const int g = (*warm)[r];
      if (t.c(r, g) + price[g] <= cheapest(r)) {
        t.place(r, g);
        continue;
      }
    }
    pending.push_back(r);
  }

  std::vector<double> dist(k);
  std::vector<int> via_group(k), via_robot(k), order;
  std::vector<char> settled(k);
  for (int i : pending) {
    const double base = cheapest(i);
    for (int g = 0; g < k; ++g) {
      dist[g] = t.c(i, g) + price[g] - base;
      via_group[g] = -1;
      via_robot[g] = i;
      settled[g] = 0;
    }
    int target = -1;
    order.clear();
    while (target < 0) {
      int g = -1;
      for (int h = 0; h < k; ++h)
        if (!settled[h] && (g < 0 || dist[h] < dist[g])) g = h;
      if (t.load(g) < sizes[g]) {
        target = g;
        break;
      }
      settled[g] = 1;
      order.push_back(g);
      for (int h = 0; h < k; ++h) {
        if (settled[h]) continue;
        // Most pairs are far apart: the bound shows that no move of theirs can shorten a path.
        if (!t.known(g, h) && dist[g] + t.lower_bound(g, h) + price[h] - price[g] >= dist[h])
          continue;
        const auto& m = t.best_move(g, h);
        if (m.robot < 0) continue;
        const double d = dist[g] + m.key + price[h] - price[g];
        if (d < dist[h]) {
          dist[h] = d;
          via_group[h] = g;
          via_robot[h] = m.robot;
        }
      }
    }
    for (int g : order) price[g] += dist[target] - dist[g];
    // Walk the path back: each robot on it moves one group along.
    for (int h = target; h >= 0;) {
      const int from = via_group[h];
      t.place(via_robot[h], h);
      h = from;
    }
  }
  if (prices) *prices = price;
  return t.groups();
}

}  // namespace

std::vector<int> transport_assign(const Points& points, const Points& centroids,
                                  const std::vector<int>& sizes, std::vector<double>* prices,
                                  const std::vector<int>* warm) {
  Transport t(points, static_cast<int>(centroids.size()));
  return solve(t, centroids, sizes, prices, warm);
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
  std::vector<double> prices;  // carried from one step to the next, with the grouping
  Transport transport(starts, k);
  while (run.iterations < max_iterations) {
    ++run.iterations;
    std::vector<int> next =
        solve(transport, run.centroids, sizes, &prices, run.group.empty() ? nullptr : &run.group);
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

int grouping_restarts_for(int robots, int groups) {
  const double work = static_cast<double>(robots) * groups;
  if (work <= 250'000) return 8;
  return std::max(2, static_cast<int>(8 * 250'000 / work));
}

namespace {

// One restart: K-means from `centroids`, then swaps of the centroids of groups of different
// sizes while that lowers the objective (which cluster gets which size is fixed by the start,
// and Lloyd steps cannot undo a bad pairing, such as a cluster of 11 robots labelled for 10).
Run restart(const Points& starts, Points centroids, const std::vector<int>& sizes,
            int max_iterations) {
  const int k = static_cast<int>(sizes.size());
  Run run = kmeans(starts, std::move(centroids), sizes, max_iterations);
  for (bool improved = true; improved;) {
    improved = false;
    for (int a = 0; a < k; ++a) {
      for (int b = a + 1; b < k; ++b) {
        if (sizes[a] == sizes[b]) continue;
        Points swapped = run.centroids;
        std::swap(swapped[a], swapped[b]);
        Run other = kmeans(starts, std::move(swapped), sizes, max_iterations);
        if (other.objective < run.objective - 1e-12 * run.objective) {
          run = std::move(other);
          improved = true;
        }
      }
    }
  }
  return run;
}

}  // namespace

Grouping group_robots(const Points& starts, const std::vector<int>& sizes,
                      const GroupingOptions& options) {
  const int k = static_cast<int>(sizes.size());
  if (k == 0 || starts.empty()) throw std::invalid_argument("group_robots: nothing to group");
  const int n = static_cast<int>(starts.size());
  // Checked here, not in the restarts: an exception must not leave a pool's worker thread.
  if (std::accumulate(sizes.begin(), sizes.end(), 0) != n ||
      std::any_of(sizes.begin(), sizes.end(), [](int z) { return z < 0; }))
    throw std::invalid_argument("group_robots: group sizes must add up to the robot count");
  const int restarts = options.restarts > 0 ? options.restarts : grouping_restarts_for(n, k);
  // The starts are drawn in order from one seed, so each restart is the same on any thread.
  Rng rng(options.seed);
  std::vector<Points> first;
  for (int r = 0; r < restarts; ++r) first.push_back(dispersed_start(starts, k, rng));
  const int threads = options.threads > 0 ? options.threads
                      : static_cast<double>(n) * k >= 100'000
                          ? static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))
                          : 1;
  std::vector<Run> runs(static_cast<std::size_t>(restarts));
  auto one = [&](std::size_t r) {
    runs[r] = restart(starts, std::move(first[r]), sizes, options.max_iterations);
  };
  if (threads > 1 && restarts > 1) {
    ThreadPool pool(std::min(threads, restarts));
    pool.parallel_for(runs.size(), one);
  } else {
    for (std::size_t r = 0; r < runs.size(); ++r) one(r);
  }
  Grouping best;
  best.objective = std::numeric_limits<double>::infinity();
  for (int r = 0; r < restarts; ++r) {
    Run& run = runs[static_cast<std::size_t>(r)];
    if (run.objective < best.objective)
      best = Grouping{std::move(run.group), std::move(run.centroids), run.objective, run.iterations,
                      r};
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
