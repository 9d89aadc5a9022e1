// Hand-written on purpose: the MIQP of Algorithm 1 is the heart of the project, and its QPs are
// tiny (3 variables per group), so a dedicated exact dual active-set method (Goldfarb-Idnani
// on the least-distance form) beats any general solver, with no dependency. The dual method
// also suits branch and bound: a child adds one constraint to its parent, so it starts from
// the parent's optimum, which stays dual feasible, and usually needs one or two steps.
#include "swarmform/qp.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <span>
#include <stdexcept>

namespace swarmform {

SparseRow::SparseRow(const Eigen::VectorXd& dense) {
  for (Eigen::Index i = 0; i < dense.size(); ++i)
    if (dense(i) != 0) add(i, dense(i));
}

SparseRow::SparseRow(const Eigen::SparseVector<double>& sparse) {
  for (Eigen::SparseVector<double>::InnerIterator it(sparse); it; ++it)
    if (it.value() != 0) add(it.index(), it.value());
}

SparseRow::SparseRow(const SparseRow& other)
    : size_(other.size_), heap_(other.heap_ ? std::make_unique<Heap>(*other.heap_) : nullptr) {
  std::copy(other.index_, other.index_ + kInline, index_);
  std::copy(other.value_, other.value_ + kInline, value_);
}

SparseRow& SparseRow::operator=(const SparseRow& other) {
  if (this != &other) *this = SparseRow(other);
  return *this;
}

void SparseRow::add(Eigen::Index i, double v) {
  if (i < 0 || i > std::numeric_limits<int>::max())
    throw std::invalid_argument("a constraint's variable index is out of range");
  const int at = static_cast<int>(i);
  std::size_t e = 0;
  while (e < size_ && index(e) < at) ++e;
  if (e < size_ && index(e) == at) {
    (size_ <= kInline ? value_[e] : heap_->value[e]) += v;
    return;
  }
  if (size_ == kInline) {  // to the heap
    heap_ = std::make_unique<Heap>();
    heap_->index.assign(index_, index_ + kInline);
    heap_->value.assign(value_, value_ + kInline);
  }
  if (size_ >= kInline) {
    heap_->index.insert(heap_->index.begin() + static_cast<std::ptrdiff_t>(e), at);
    heap_->value.insert(heap_->value.begin() + static_cast<std::ptrdiff_t>(e), v);
  } else {
    for (std::size_t k = size_; k > e; --k) {
      index_[k] = index_[k - 1];
      value_[k] = value_[k - 1];
    }
    index_[e] = at;
    value_[e] = v;
  }
  ++size_;
}

double SparseRow::dot(const Eigen::VectorXd& x) const {
  double sum = 0;
  for (std::size_t e = 0; e < size_; ++e) sum += value(e) * x(index(e));
  return sum;
}

double SparseRow::norm() const {
  double sum = 0;
  for (std::size_t e = 0; e < size_; ++e) sum += value(e) * value(e);
  return std::sqrt(sum);
}

Eigen::VectorXd SparseRow::dense(Eigen::Index n) const {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(n);
  for (std::size_t e = 0; e < size_; ++e) out(index(e)) += value(e);
  return out;
}

double DiagonalQp::objective(const Eigen::VectorXd& x) const {
  return (weight.array() * (x - target).array().square()).sum() + constant;
}

namespace {

// Every constraint in least-distance form: minimise |y|^2 subject to g_k . y >= h_k with
// |g_k| = 1, where y = sqrt(weight) * (x - target). Slacks are then distances.
class ConstraintPool {
 public:
  explicit ConstraintPool(const DiagonalQp& qp)
      : qp_(qp), inv_sqrt_w_(qp.weight.array().sqrt().inverse()) {
    start_.push_back(0);
  }
  // Room for `rows` more constraints of `entries` coefficients in all (growing the arrays
  // 300,000 rows at a time cost a tenth of a large search in copies and page faults).
  void reserve(std::size_t rows, std::size_t entries) {
    start_.reserve(start_.size() + rows);
    h_.reserve(h_.size() + rows);
    index_.reserve(index_.size() + entries);
    value_.reserve(value_.size() + entries);
  }

  // Index of the added constraint, or kAlwaysTrue / kNeverTrue for a zero row.
  static constexpr int kAlwaysTrue = -1, kNeverTrue = -2;
  int add(const LinearConstraint& c) {
    double norm = 0;
    for (std::size_t e = 0; e < c.a.nonZeros(); ++e) {
      const double scaled = c.a.value(e) * inv_sqrt_w_(c.a.index(e));
      norm += scaled * scaled;
    }
    norm = std::sqrt(norm);
    const double rhs = c.b - c.a.dot(qp_.target);
    if (!std::isfinite(rhs) || !std::isfinite(norm))
      throw std::invalid_argument("QP constraint is not finite");
    if (norm == 0) return rhs > kFeasibilityTolerance ? kNeverTrue : kAlwaysTrue;
    // Kept sparse: the search evaluates options of every disjunction at every node, and each
    // touches a few of many variables. (The indices of a sparse vector ascend.)
    for (std::size_t e = 0; e < c.a.nonZeros(); ++e)
      if (const double scaled = c.a.value(e) * inv_sqrt_w_(c.a.index(e)); scaled != 0) {
        index_.push_back(c.a.index(e));
        value_.push_back(scaled / norm);
      }
    start_.push_back(index_.size());
    h_.push_back(rhs / norm);
    return static_cast<int>(h_.size()) - 1;
  }
  double slack(int k, const Eigen::VectorXd& y) const {
    const auto i = static_cast<std::size_t>(k);
    double sum = -h_[i];
    for (std::size_t e = start_[i]; e < start_[i + 1]; ++e) sum += value_[e] * y(index_[e]);
    return sum;
  }
  // out -= scale * g_k
  void subtract(int k, double scale, Eigen::VectorXd& out) const {
    const auto i = static_cast<std::size_t>(k);
    for (std::size_t e = start_[i]; e < start_[i + 1]; ++e) out(index_[e]) -= scale * value_[e];
  }

  // g_j . g_k, from the sparse rows (their indices ascend).
  double dot(int j, int k) const {
    std::size_t a = start_[static_cast<std::size_t>(j)], b = start_[static_cast<std::size_t>(k)];
    const std::size_t a_end = start_[static_cast<std::size_t>(j) + 1],
                      b_end = start_[static_cast<std::size_t>(k) + 1];
    double sum = 0;
    while (a < a_end && b < b_end) {
      if (index_[a] < index_[b]) {
        ++a;
      } else if (index_[b] < index_[a]) {
        ++b;
      } else {
        sum += value_[a++] * value_[b++];
      }
    }
    return sum;
  }
  Eigen::VectorXd to_x(const Eigen::VectorXd& y) const {
    return qp_.target + (y.array() * inv_sqrt_w_).matrix();
  }
  Eigen::Index dim() const { return qp_.weight.size(); }

 private:
  const DiagonalQp& qp_;
  Eigen::ArrayXd inv_sqrt_w_;
  // Constraint k: the sum over e in [start_[k], start_[k+1]) of value_[e] y[index_[e]] is at
  // least h_[k].
  std::vector<std::size_t> start_;
  std::vector<int> index_;
  std::vector<double> value_;
  std::vector<double> h_;
};

// The Cholesky factor L (lower triangular, G = L L^T) of the Gram matrix G of the active
// constraints' normals, updated as they enter and leave: O(k^2) a step instead of O(k^3).
class GramFactor {
 public:
  explicit GramFactor(Eigen::Index n) : l_(n, n) {}
  void clear() { k_ = 0; }
  // This becomes `other` (of the same dimension), copying only its triangle's columns in use.
  void copy_from(const GramFactor& other) {
    k_ = other.k_;
    if (l_.rows() < k_) l_.resize(other.l_.rows(), other.l_.cols());
    for (Eigen::Index c = 0; c < k_; ++c)
      l_.col(c).segment(c, k_ - c) = other.l_.col(c).segment(c, k_ - c);
  }
  // b becomes L^-1 b, or L^-T b.
  void forward(Eigen::Ref<Eigen::VectorXd> b) const {
    l_.topLeftCorner(k_, k_).triangularView<Eigen::Lower>().solveInPlace(b);
  }
  void backward(Eigen::Ref<Eigen::VectorXd> b) const {
    l_.topLeftCorner(k_, k_).transpose().triangularView<Eigen::Upper>().solveInPlace(b);
  }
  // A new last normal g with L^-1 (N^T g) = l and |g - N G^-1 N^T g| = d.
  void add(const Eigen::Ref<const Eigen::VectorXd>& l, double d) {
    if (k_ == l_.rows()) l_.conservativeResize(k_ + 1, k_ + 1);
    l_.row(k_).head(k_) = l.transpose();
    l_(k_, k_) = d;
    ++k_;
  }
  // Without normal j: its row goes, and Givens rotations of the columns restore the triangle.
  void drop(Eigen::Index j) {
    const Eigen::Index below = k_ - j - 1;
    for (Eigen::Index i = j; i < j + below; ++i)  // up one row, in place (no temporary)
      l_.row(i).head(k_) = l_.row(i + 1).head(k_);
    for (Eigen::Index c = j; c + 1 < k_; ++c) {
      const double a = l_(c, c), b = l_(c, c + 1), rho = std::hypot(a, b);
      if (rho == 0) continue;
      const double cs = a / rho, sn = b / rho;
      for (Eigen::Index i = c; i + 1 < k_; ++i) {
        const double x = l_(i, c), y = l_(i, c + 1);
        l_(i, c) = cs * x + sn * y;
        l_(i, c + 1) = -sn * x + cs * y;
      }
    }
    --k_;
  }

 private:
  Eigen::MatrixXd l_;
  Eigen::Index k_ = 0;
};

// The dive's budget in nodes (an eighth of solver.max_nodes if less): enough for the first
// solution of every benchmark that has one near the root (100 to 300 nodes), and no more, as
// where it needs more it rarely finds one (20 letters among 12 obstacles: none in 25,000).
constexpr long kDiveNodes = 1000;
// Open nodes checked for a solution when a limit stops the best-first search.
constexpr long kLimitScan = 5000;
// Disjunctions tried for each branching of the best-first search (the most violated ones): two
// halved the nodes of the 12-obstacle benchmark (7,900 -> 4,500) and took 30 % off its time;
// three or more saved few nodes more, at more child QPs each.
constexpr std::size_t kBranchCandidates = 2;

// A dual feasible point: y with the active constraints and their multipliers.
struct DualState {
  Eigen::VectorXd y;
  std::vector<int> active;
  std::vector<double> u;
};

// `factor` becomes that of the active set of `s`, from scratch (in its own storage).
void factor_of(const ConstraintPool& pool, const DualState& s, GramFactor& factor) {
  factor.clear();
  thread_local Eigen::VectorXd l;
  if (l.size() < static_cast<Eigen::Index>(s.active.size())) l.resize(s.active.size());
  for (std::size_t j = 0; j < s.active.size(); ++j) {
    const auto k = static_cast<Eigen::Index>(j);
    for (std::size_t i = 0; i < j; ++i)
      l(static_cast<Eigen::Index>(i)) = pool.dot(s.active[i], s.active[j]);
    factor.forward(l.head(k));
    const double rest = pool.dot(s.active[j], s.active[j]) - l.head(k).squaredNorm();
    factor.add(l.head(k), std::sqrt(std::max(rest, 1e-300)));
  }
}

// Goldfarb-Idnani with the identity Hessian: from a dual feasible state, add the most violated
// constraint of `base` and `chosen` at a time, dropping active ones whose multiplier would
// turn negative.
// Infeasibility shows up as a direction in which the dual grows without bound.
// With a deadline that passes it gives up and returns false.
// `known`, if given, is the factor of s.active, and is updated with it (the children of a node
// start from copies of their parent's, in storage reused from child to child).
bool solve_ldp(const ConstraintPool& pool, const std::vector<int>& base,
               const std::vector<int>& chosen, DualState& s,
               std::optional<std::chrono::steady_clock::time_point> deadline = std::nullopt,
               GramFactor* known = nullptr) {
  const Eigen::Index n = pool.dim();
  const long max_iterations = 50 * static_cast<long>(base.size() + chosen.size() + n) + 100;
  long iterations = 0;
  // The Cholesky factor of the active normals' Gram matrix, kept in step with s.active, and
  // every product with the normals from their sparse rows (forming and factoring the matrix
  // densely at each step was most of the search's time).
  GramFactor own(known ? 0 : n);
  if (!known) factor_of(pool, s, own);
  GramFactor& factor = known ? *known : own;
  while (true) {
    if (deadline && std::chrono::steady_clock::now() >= *deadline) return false;
    int p = -1;
    double worst = -kFeasibilityTolerance;
    for (const auto* set : {&base, &chosen})
      for (int k : *set) {
        const double slack = pool.slack(k, s.y);
        if (slack < worst && std::find(s.active.begin(), s.active.end(), k) == s.active.end()) {
          worst = slack;
          p = k;
        }
      }
    if (p < 0) return true;
    // Scratch vectors of n + 1 (the active normals are independent, so at most n), used by
    // their heads: no allocation per pivot.
    thread_local Eigen::VectorXd np_dots, l, r, z;
    for (Eigen::VectorXd* v : {&np_dots, &l, &r, &z})
      if (v->size() < n + 1) v->resize(n + 1);
    for (std::size_t j = 0; j < s.active.size(); ++j)  // N^T g_p
      np_dots(static_cast<Eigen::Index>(j)) = pool.dot(s.active[j], p);
    double up = 0;
    while (true) {
      if (++iterations > max_iterations) throw std::runtime_error("QP solver did not converge");
      const auto k = static_cast<Eigen::Index>(s.active.size());
      l.head(k) = np_dots.head(k);
      factor.forward(l.head(k));
      r.head(k) = l.head(k);
      factor.backward(r.head(k));  // the Gram matrix's solve of N^T g_p
      z.head(n).setZero();
      pool.subtract(p, -1, z);  // z = g_p - N r
      for (Eigen::Index j = 0; j < k; ++j)
        pool.subtract(s.active[static_cast<std::size_t>(j)], r(j), z);
      double t1 = std::numeric_limits<double>::infinity();
      Eigen::Index drop = -1;
      for (Eigen::Index j = 0; j < k; ++j) {
        if (r(j) > 1e-12 && s.u[j] / r(j) < t1) {
          t1 = s.u[j] / r(j);
          drop = j;
        }
      }
      const double zz = z.head(n).squaredNorm();
      const bool primal_step = zz > 1e-20;
      if (!primal_step && drop < 0) return false;
      const double t2 =
          primal_step ? -pool.slack(p, s.y) / zz : std::numeric_limits<double>::infinity();
      const double t = std::min(t1, t2);
      if (primal_step) s.y += t * z.head(n);
      for (Eigen::Index j = 0; j < k; ++j) s.u[j] = std::max(0.0, s.u[j] - t * r(j));
      up += t;
      if (t2 <= t1) {
        s.active.push_back(p);
        s.u.push_back(up);
        factor.add(l.head(k), std::sqrt(zz));  // |z|^2 = |g_p|^2 - |l|^2, no cancellation
        break;
      }
      s.active.erase(s.active.begin() + drop);
      s.u.erase(s.u.begin() + drop);
      factor.drop(drop);
      for (Eigen::Index j = drop; j + 1 < k; ++j) np_dots(j) = np_dots(j + 1);
    }
  }
}

// The base constraints of a QP in a pool; nullopt if one is a zero row that can never hold.
std::optional<std::vector<int>> add_all(ConstraintPool& pool,
                                        const std::vector<LinearConstraint>& cs) {
  std::vector<int> set;
  for (const auto& c : cs) {
    const int k = pool.add(c);
    if (k == ConstraintPool::kNeverTrue) return std::nullopt;
    if (k >= 0) set.push_back(k);
  }
  return set;
}

}  // namespace

std::optional<QpSolution> solve_qp(const DiagonalQp& qp,
                                   const std::vector<const LinearConstraint*>& extra,
                                   std::optional<std::chrono::steady_clock::time_point> deadline) {
  if ((qp.weight.array() <= 0).any()) throw std::invalid_argument("QP weights must be positive");
  ConstraintPool pool(qp);
  auto set = add_all(pool, qp.constraints);
  if (!set) return std::nullopt;
  for (const auto* c : extra) {
    const int k = pool.add(*c);
    if (k == ConstraintPool::kNeverTrue) return std::nullopt;
    if (k >= 0) set->push_back(k);
  }
  DualState s{Eigen::VectorXd::Zero(qp.weight.size()), {}, {}};
  if (!solve_ldp(pool, *set, {}, s, deadline)) return std::nullopt;
  QpSolution out;
  out.x = pool.to_x(s.y);
  out.objective = qp.objective(out.x);
  return out;
}

namespace {

struct Node {
  double bound;
  long id;
  std::vector<int> chosen;  // pool indices of the options in force (with the QP's own)
  DualState state;
};

struct WorseBound {
  bool operator()(const Node& a, const Node& b) const {
    return a.bound > b.bound || (a.bound == b.bound && a.id > b.id);
  }
};

// Options of every disjunction in the pool. An option that always holds satisfies its
// disjunction for good; one that never holds is left out.
struct PooledDisjunction {
  std::span<const int> options;  // into one array for all (one allocation, not one each)
  bool always = false;
};

// Blocks of disjunctions in the pool, ordered by first disjunction and the wider first (so
// that an outer block is tried before the blocks inside it). A block is skipped when one of
// its guard options holds with a margin, so that rounding cannot skip a violated disjunction.
struct PooledBlocks {
  std::vector<std::size_t> first, last;
  std::vector<std::vector<int>> guard;
  bool holds(const ConstraintPool& pool, std::size_t b, const Eigen::VectorXd& y) const {
    for (int k : guard[b])
      if (pool.slack(k, y) >= 1e3 * kFeasibilityTolerance) return true;
    return false;
  }
};

// The up to `m` disjunctions y violates most, most violated first (ties: the first in order);
// none if y satisfies them all.
void most_violated(const ConstraintPool& pool, const std::vector<PooledDisjunction>& ds,
                   const PooledBlocks& blocks, const Eigen::VectorXd& y, std::size_t m,
                   std::vector<long>* top) {
  thread_local std::vector<double> by;  // their violations, in step with *top
  top->clear();
  by.clear();
  std::size_t b = 0;  // the next block to consider
  for (std::size_t d = 0; d < ds.size(); ++d) {
    bool skip = false;
    for (; b < blocks.first.size() && blocks.first[b] <= d; ++b)
      if (blocks.first[b] == d && blocks.holds(pool, b, y)) {
        d = blocks.last[b] - 1;
        skip = true;
        break;
      }
    if (skip) {
      while (b < blocks.first.size() && blocks.first[b] <= d) ++b;  // inside the skipped one
      continue;
    }
    if (ds[d].always) continue;
    const double worst = by.size() < m ? 10 * kFeasibilityTolerance : by.back();
    double least = std::numeric_limits<double>::infinity();
    for (int k : ds[d].options) {
      least = std::min(least, -pool.slack(k, y));
      if (least <= worst) break;
    }
    if (least > worst) {
      if (by.size() == m) {
        by.pop_back();
        top->pop_back();
      }
      std::size_t at = by.size();
      while (at > 0 && by[at - 1] < least) --at;
      by.insert(by.begin() + static_cast<std::ptrdiff_t>(at), least);
      top->insert(top->begin() + static_cast<std::ptrdiff_t>(at), static_cast<long>(d));
    }
  }
}

}  // namespace

MiqpResult solve_miqp(const DiagonalQp& qp, const std::vector<Disjunction>& disjunctions,
                      const MiqpLimits& limits, const std::vector<DisjunctionBlock>& blocks) {
  if ((qp.weight.array() <= 0).any()) throw std::invalid_argument("QP weights must be positive");
  MiqpResult result;
  ConstraintPool pool(qp);
  std::size_t option_rows = 0;
  {
    std::size_t rows = qp.constraints.size(), entries = 0;
    for (const auto& c : qp.constraints) entries += static_cast<std::size_t>(c.a.nonZeros());
    for (const auto& d : disjunctions)
      for (const auto& o : d.options) {
        ++rows;
        ++option_rows;
        entries += static_cast<std::size_t>(o.a.nonZeros());
      }
    pool.reserve(rows, entries);
  }
  auto base = add_all(pool, qp.constraints);
  if (!base) return result;
  std::vector<PooledDisjunction> pooled(disjunctions.size());
  std::vector<int> option_index;
  option_index.reserve(option_rows);
  std::vector<std::size_t> option_start{0};
  option_start.reserve(disjunctions.size() + 1);
  for (std::size_t d = 0; d < disjunctions.size(); ++d) {
    for (const auto& option : disjunctions[d].options) {
      const int k = pool.add(option);
      if (k == ConstraintPool::kAlwaysTrue) pooled[d].always = true;
      if (k >= 0) option_index.push_back(k);
    }
    option_start.push_back(option_index.size());
    const bool none = option_start[d + 1] == option_start[d];
    if (!pooled[d].always && none) return result;  // nothing can hold
  }
  for (std::size_t d = 0; d < disjunctions.size(); ++d)
    pooled[d].options = std::span<const int>(option_index.data() + option_start[d],
                                             option_start[d + 1] - option_start[d]);
  std::vector<const DisjunctionBlock*> sorted;
  for (const DisjunctionBlock& b : blocks) {
    if (b.first >= b.last || b.last > disjunctions.size())
      throw std::invalid_argument("a disjunction block must be non-empty and in range");
    sorted.push_back(&b);
  }
  std::stable_sort(sorted.begin(), sorted.end(), [](const auto* a, const auto* b) {
    return a->first < b->first || (a->first == b->first && a->last > b->last);
  });
  PooledBlocks guarded;
  for (const DisjunctionBlock* b : sorted) {
    std::vector<int> guard;
    for (const auto& option : b->guard)
      if (const int k = pool.add(option); k >= 0) guard.push_back(k);
    guarded.first.push_back(b->first);
    guarded.last.push_back(b->last);
    guarded.guard.push_back(std::move(guard));
  }
  std::vector<long> candidates;
  auto violated = [&](const Eigen::VectorXd& y, std::size_t m = 1) {
    most_violated(pool, pooled, guarded, y, m, &candidates);
    return candidates.empty() ? -1L : candidates[0];
  };
  auto objective = [&](const DualState& s) { return s.y.squaredNorm() + qp.constant; };

  std::priority_queue<Node, std::vector<Node>, WorseBound> open;
  std::size_t open_bytes = 0;  // held by the open nodes, roughly
  auto bytes_of = [](const Node& node) {
    return sizeof(Node) + node.chosen.capacity() * sizeof(int) +
           static_cast<std::size_t>(node.state.y.size()) * sizeof(double) +
           node.state.active.capacity() * sizeof(int) + node.state.u.capacity() * sizeof(double);
  };
  long next_id = 0;
  {
    Node root{0, next_id++, {}, DualState{Eigen::VectorXd::Zero(qp.weight.size()), {}, {}}};
    if (solve_ldp(pool, *base, root.chosen, root.state)) {
      root.bound = objective(root.state);
      open_bytes += bytes_of(root);
      open.push(std::move(root));
    }
  }
  double incumbent = limits.cutoff;  // a solution of this cost is known (elsewhere, at first)
  bool found = false;
  DualState best;
  auto improves = [&](double bound) {
    return !std::isfinite(incumbent) || bound < incumbent - 1e-12 * std::abs(incumbent);
  };
  // A child of `parent` with option k in force; none if infeasible or not below the incumbent.
  GramFactor parent_factor(qp.weight.size()), work(qp.weight.size());
  auto child_of = [&](const Node& parent, int k) -> std::optional<Node> {
    // Copies with room for what the child adds (a copy's capacity is its size, and growing
    // it was a third of the search's allocations).
    Node child{0, next_id++, {}, {parent.state.y, {}, {}}};
    child.chosen.reserve(parent.chosen.size() + 1);
    child.chosen = parent.chosen;
    child.chosen.push_back(k);
    child.state.active.reserve(parent.state.active.size() + 2);
    child.state.active = parent.state.active;
    child.state.u.reserve(parent.state.u.size() + 2);
    child.state.u = parent.state.u;
    work.copy_from(parent_factor);
    if (!solve_ldp(pool, *base, child.chosen, child.state, std::nullopt, &work))
      return std::nullopt;
    child.bound = objective(child.state);
    if (!improves(child.bound)) return std::nullopt;
    return child;
  };
  auto finish = [&](const DualState& s, bool proven) {
    result.feasible = true;
    result.proven_optimal = proven;
    result.solution.x = pool.to_x(s.y);
    result.solution.objective = qp.objective(result.solution.x);
    if (proven) result.lower_bound = result.solution.objective;
    return result;
  };

  // A dive first: depth first from the root, into the child of least bound first, until a
  // feasible node (the first incumbent, so that best first can prune from the start and a
  // search stopped by a limit still has a solution), for at most an eighth of the nodes and
  // of the time (the best-first search needs the rest: a dive of half the budget made the
  // 12-obstacle benchmark miss a limit it met without). It does not change the optimum: the
  // best-first search below covers the whole tree.
  if (!open.empty()) {
    const long dive_nodes = std::max(1L, std::min(limits.max_nodes / 8, kDiveNodes));
    const auto now = std::chrono::steady_clock::now();
    const auto dive_end = limits.deadline ? now + (*limits.deadline - now) / 8
                                          : std::chrono::steady_clock::time_point::max();
    std::vector<Node> stack{open.top()};
    while (!stack.empty() && result.nodes < dive_nodes &&
           std::chrono::steady_clock::now() < dive_end) {
      Node cur = std::move(stack.back());
      stack.pop_back();
      if (!improves(cur.bound)) continue;
      const long d = violated(cur.state.y);
      if (d < 0) {
        incumbent = cur.bound;
        best = cur.state;
        found = true;
        break;
      }
      std::vector<Node> children;
      factor_of(pool, cur.state, parent_factor);
      for (int k : pooled[static_cast<std::size_t>(d)].options) {
        ++result.nodes;
        if (auto child = child_of(cur, k)) children.push_back(std::move(*child));
      }
      std::sort(children.begin(), children.end(),
                [](const Node& x, const Node& y) { return x.bound > y.bound; });
      for (auto& c : children) stack.push_back(std::move(c));
    }
  }

  std::vector<Node> children, best_children;  // of the candidate tried, of the best one
  while (!open.empty()) {
    // Best first: when the least open bound reaches the incumbent, so has every other one.
    if (!improves(open.top().bound)) break;
    Node node = std::move(const_cast<Node&>(open.top()));  // popped next: moving it is safe
    open.pop();
    open_bytes -= bytes_of(node);
    ++result.nodes;
    // Best first: no open node can do better than this feasible one.
    if (violated(node.state.y, kBranchCandidates) < 0) return finish(node.state, true);
    const bool out_of_nodes = result.nodes >= limits.max_nodes;
    const bool out_of_memory = open_bytes >= limits.max_open_bytes;
    const bool out_of_time =
        limits.deadline && std::chrono::steady_clock::now() >= *limits.deadline;
    if (out_of_nodes || out_of_memory || out_of_time) {
      result.node_limit_reached = out_of_nodes;
      result.memory_limit_reached = !out_of_nodes && out_of_memory;
      result.time_limit_reached = !out_of_nodes && !out_of_memory;
      result.lower_bound = node.bound;  // best first: the least bound still open
      result.relaxed.push_back(pool.to_x(node.state.y));
      // Open nodes are checked for feasibility only when popped, so look at the first few
      // still open, in bound order: the first feasible one is the best of them.
      for (long look = 0; look < kLimitScan && !open.empty() && improves(open.top().bound);
           ++look) {
        if (violated(open.top().state.y) < 0) {
          incumbent = open.top().bound;
          best = open.top().state;
          found = true;
          break;
        }
        if (result.relaxed.size() < MiqpResult::kRelaxedKept)
          result.relaxed.push_back(pool.to_x(open.top().state.y));
        open.pop();
      }
      break;
    }
    // Branch on the candidate whose least child bound is highest (strong branching over the
    // most violated few); a candidate with no child left proves the node fruitless.
    // Children are checked for feasibility when popped, not now: most never are (three in
    // four on the 12-obstacle benchmark), and the check is the search's largest cost.
    factor_of(pool, node.state, parent_factor);
    best_children.clear();
    double best_score = -std::numeric_limits<double>::infinity();
    for (long d : candidates) {  // nothing below looks for violations again
      children.clear();
      double score = std::numeric_limits<double>::infinity();
      for (int k : pooled[static_cast<std::size_t>(d)].options)
        if (auto child = child_of(node, k)) {
          score = std::min(score, child->bound);
          children.push_back(std::move(*child));
        }
      if (children.empty()) {
        best_children.clear();
        break;
      }
      if (score > best_score) {
        best_score = score;
        std::swap(children, best_children);
      }
    }
    for (Node& child : best_children) {
      open_bytes += bytes_of(child);
      open.push(std::move(child));
    }
  }
  // The tree is exhausted (infeasible unless an incumbent was found), or a limit was reached:
  // then the best feasible solution seen, if any, is returned unproven.
  const bool exhausted = open.empty() || !improves(open.top().bound);
  if (exhausted && !result.limited())
    result.lower_bound = incumbent;  // nothing below it; infinite when nothing is feasible
  if (found) {
    const double bound = result.lower_bound;
    finish(best, exhausted && !result.limited());
    if (!result.proven_optimal) result.lower_bound = std::min(bound, result.solution.objective);
  }
  return result;
}

}  // namespace swarmform
