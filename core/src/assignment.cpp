// Exact dense linear assignment by the Jonker-Volgenant algorithm (LAPJV).
//
// Why hand-written: this solver is the heart of swarmform (every control step re-assigns each
// robot to a slot of the letter pattern), and Debian packages no maintained C++ library for the
// linear assignment problem. It is short enough to own, and owning it lets us add the warm start
// that the controller needs.
//
// Algorithm: R. Jonker and A. Volgenant, "A shortest augmenting path algorithm for dense and
// sparse linear assignment problems", Computing 38 (1987) 325-340. Only the column prices v are
// kept during the solve; the invariant is that every matched row is matched to a column of
// minimum reduced cost c(i, j) - v[j] (then u[i] = that minimum is dual feasible). The phases:
//   1. column reduction: v[j] = min_i c(i, j), each column goes to its minimising row if free;
//   2. reduction transfer: lower the price of the column of each once-matched row by that row's
//      second-smallest reduced cost, so the row's dual takes the slack;
//   3. augmenting row reduction (two passes): free rows bid for their cheapest column like in an
//      auction, displacing its owner; cheap and solves most rows of a random problem;
//   4. shortest augmenting path (Dijkstra over columns with the dense "todo/scan" lists of JV)
//      from each remaining free row; prices of the scanned columns are raised so all reduced
//      costs stay non-negative.
// Departures from the 1987 code, all for speed: the column reduction runs row-wise (the matrix
// is row-major); re-bids in phase 3 are capped, because on degenerate inputs the price drops
// shrink to rounding noise and the chains never end; and the Dijkstra relaxation pass also
// tracks the smallest unscanned distance, saving JV's separate search pass when there are no
// ties. Arg-mins over indices take the lowest index; everything is deterministic.
//
// Warm start: the earlier column prices are kept, each row's dual is its minimum reduced cost,
// and the earlier match of a row survives only where it attains that minimum (up to rounding,
// then repaired exactly); the other rows go through phases 3 and 4. When most matches are lost
// and the old prices give a worse dual bound than a cold start's, it solves cold instead.

#include "swarmform/assignment.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace swarmform {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Immediate re-bids allowed per pass of the augmenting row reduction, per row. Uncapped, the
// price drops can shrink to rounding noise on degenerate inputs (rank-2 point costs took
// 10^8 bids at n = 600); a few per row already settle random problems.
constexpr long kRebidsPerRow = 4;

// Smallest reduced cost row[j] - v[j] (first index j1) and the second smallest (value usub at
// the first other index j2; usub == umin on a tie). n >= 2. This scan is most of the work of
// the augmenting row reduction, so blocks of 8 that cannot change the two minima are skipped
// with SSE2 compares; the scalar update is JV's.
void two_smallest(const double* row, const double* v, int n, double* umin_out, int* j1_out,
                  double* usub_out, int* j2_out) {
  double umin = kInf, usub = kInf;
  int j1 = -1, j2 = -1;
  auto update = [&](int j) {
    const double h = row[j] - v[j];
    if (h < usub) {
      if (h >= umin) {
        usub = h;
        j2 = j;
      } else {
        usub = umin;
        umin = h;
        j2 = j1;
        j1 = j;
      }
    }
  };
  int j = 0;
#if defined(__SSE2__)
  update(0);
  update(1);
  j = 2;
  __m128d lim = _mm_set1_pd(usub);
  for (; j + 8 <= n; j += 8) {
    const __m128d h0 = _mm_sub_pd(_mm_loadu_pd(row + j), _mm_loadu_pd(v + j));
    const __m128d h1 = _mm_sub_pd(_mm_loadu_pd(row + j + 2), _mm_loadu_pd(v + j + 2));
    const __m128d h2 = _mm_sub_pd(_mm_loadu_pd(row + j + 4), _mm_loadu_pd(v + j + 4));
    const __m128d h3 = _mm_sub_pd(_mm_loadu_pd(row + j + 6), _mm_loadu_pd(v + j + 6));
    const __m128d lt = _mm_or_pd(_mm_or_pd(_mm_cmplt_pd(h0, lim), _mm_cmplt_pd(h1, lim)),
                                 _mm_or_pd(_mm_cmplt_pd(h2, lim), _mm_cmplt_pd(h3, lim)));
    if (_mm_movemask_pd(lt) != 0) {
      for (int t = 0; t < 8; ++t) update(j + t);
      lim = _mm_set1_pd(usub);
    }
  }
#endif
  for (; j < n; ++j) update(j);
  *umin_out = umin;
  *j1_out = j1;
  *usub_out = usub;
  *j2_out = j2;
}

// min over j in [begin, end) of row[j] - v[j] (+inf when empty).
double reduced_min(const double* row, const double* v, int begin, int end) {
  double m = kInf;
  int j = begin;
#if defined(__SSE2__)
  __m128d m0 = _mm_set1_pd(kInf), m1 = m0;
  for (; j + 4 <= end; j += 4) {
    m0 = _mm_min_pd(m0, _mm_sub_pd(_mm_loadu_pd(row + j), _mm_loadu_pd(v + j)));
    m1 = _mm_min_pd(m1, _mm_sub_pd(_mm_loadu_pd(row + j + 2), _mm_loadu_pd(v + j + 2)));
  }
  m0 = _mm_min_pd(m0, m1);
  m = std::min(_mm_cvtsd_f64(m0), _mm_cvtsd_f64(_mm_unpackhi_pd(m0, m0)));
#endif
  for (; j < end; ++j) m = std::min(m, row[j] - v[j]);
  return m;
}

// Checks the input and returns n. Rejects magnitudes so large that differences of prices (which
// are bounded by about n times the cost range) could overflow.
int validate(const CostMatrix& cost, double* max_abs) {
  if (cost.rows() != cost.cols()) {
    throw std::invalid_argument("solve_assignment: cost matrix must be square");
  }
  if (cost.rows() > std::numeric_limits<int>::max() / 2) {
    throw std::invalid_argument("solve_assignment: cost matrix too large");
  }
  const int n = static_cast<int>(cost.rows());
  const double limit = std::numeric_limits<double>::max() / (4.0 * (n + 3.0));
  const double* c = cost.data();
  const std::size_t size = static_cast<std::size_t>(n) * n;
  double m = 0;
  bool ok = true;
  for (std::size_t k = 0; k < size; ++k) {
    const double a = std::abs(c[k]);
    ok &= a <= limit;  // false for NaN too
    m = std::max(m, a);
  }
  if (!ok) {
    for (std::size_t k = 0; k < size; ++k) {
      if (!std::isfinite(c[k])) {
        throw std::invalid_argument("solve_assignment: costs must be finite");
      }
    }
    throw std::invalid_argument("solve_assignment: cost magnitudes too large (would overflow)");
  }
  *max_abs = m;
  return n;
}

class Solver {
 public:
  explicit Solver(const CostMatrix& cost)
      : n_(static_cast<int>(cost.rows())),
        c_(cost.data()),
        x_(n_, -1),
        y_(n_, -1),
        v_(n_, 0.0),
        d_(n_),
        pred_(n_),
        col_(n_) {}

  void cold_start() {
    column_reduction();
    reduction_transfer();
    augmenting_row_reduction(2);
  }

  // Returns false when the warm data cannot be used or is not worth it; the solver is then
  // back in its initial state.
  bool warm_start(const Assignment& warm, double max_abs) {
    if (warm.v.size() != static_cast<std::size_t>(n_) ||
        warm.row_to_col.size() != static_cast<std::size_t>(n_)) {
      return false;
    }
    double max_v = 0;
    for (double p : warm.v) {
      if (!std::isfinite(p)) return false;
      max_v = std::max(max_v, std::abs(p));
    }
    // Prices from some unrelated huge problem could overflow c - v: solve cold instead.
    if (max_v > std::numeric_limits<double>::max() / (4.0 * (n_ + 3.0))) return false;
    v_ = warm.v;
    // Only rounding-level gaps are forgiven: a kept row whose column is not exactly the minimum
    // gets that column's price raised, which may in turn evict other rows (below).
    const double tol = 1e-12 * (max_abs + max_v);
    std::vector<int> shifted;  // rows whose kept column needs a price raise
    std::vector<double> row_min(n_);
    for (int i = 0; i < n_; ++i) {
      const double* row = c_ + static_cast<std::size_t>(i) * n_;
      const double* v = v_.data();
      const double m = reduced_min(row, v, 0, n_);
      row_min[i] = m;
      const int j0 = warm.row_to_col[i];
      if (j0 >= 0 && j0 < n_ && y_[j0] < 0 && row[j0] - v[j0] - m <= tol) {
        x_[i] = j0;
        y_[j0] = i;
        if (row[j0] - v[j0] > m) shifted.push_back(i);
      } else {
        free_.push_back(i);
      }
    }
    if (!shifted.empty()) {
      std::vector<int> cols;
      cols.reserve(shifted.size());
      for (int i : shifted) {
        const int j0 = x_[i];
        const double* row = c_ + static_cast<std::size_t>(i) * n_;
        v_[j0] += (row[j0] - v_[j0]) - row_min[i];
        // Make the kept edge exactly tight in floating point, not just up to rounding.
        while (row[j0] - v_[j0] > row_min[i]) v_[j0] = std::nextafter(v_[j0], kInf);
        cols.push_back(j0);
      }
      // Raising v lowered the reduced costs in those columns; a kept row for which one of them
      // is now cheaper than its own column loses its match.
      for (int k = 0; k < n_; ++k) {
        const int jk = x_[k];
        if (jk < 0) continue;
        const double* row = c_ + static_cast<std::size_t>(k) * n_;
        const double a = row[jk] - v_[jk];
        bool evict = false;
        if (cols.size() > 64) {  // many raised columns: one contiguous pass is cheaper
          evict = reduced_min(row, v_.data(), 0, n_) < a;
        } else {
          for (int s : cols) evict |= row[s] - v_[s] < a;
        }
        if (evict) {
          x_[k] = -1;
          y_[jk] = -1;
          free_.push_back(k);
        }
      }
    }
    // Many rows lost their match: after a large change the old prices can be worse than none
    // (5x slower on unrelated random costs), yet on point costs they stay far better than a
    // cold start even when most matches are lost. The dual bound sum_i u[i] + sum_j v[j] tells
    // which start is closer to the optimum; it costs two more passes, only in this case.
    if (free_.size() * 2 > static_cast<std::size_t>(n_) &&
        dual_bound(warm.v.data(), row_min) < cold_dual_bound()) {
      std::fill(x_.begin(), x_.end(), -1);
      std::fill(y_.begin(), y_.end(), -1);
      free_.clear();
      return false;
    }
    // The cheap auction-like pass settles most free rows even when there are few of them.
    augmenting_row_reduction(2);
    return true;
  }

  // sum_i min_j (c(i, j) - v[j]) + sum_j v[j], a lower bound on the optimum, given the row
  // minima.
  double dual_bound(const double* v, const std::vector<double>& row_min) const {
    double s = 0;
    for (int k = 0; k < n_; ++k) s += row_min[k] + v[k];
    return s;
  }

  // The same bound for the prices a cold start begins with (the column minima).
  double cold_dual_bound() const {
    std::vector<double> v(c_, c_ + n_);
    for (int i = 1; i < n_; ++i) {
      const double* row = c_ + static_cast<std::size_t>(i) * n_;
      for (int j = 0; j < n_; ++j) v[j] = std::min(v[j], row[j]);
    }
    std::vector<double> row_min(n_);
    for (int i = 0; i < n_; ++i) {
      row_min[i] = reduced_min(c_ + static_cast<std::size_t>(i) * n_, v.data(), 0, n_);
    }
    return dual_bound(v.data(), row_min);
  }

  Assignment finish() {
    for (int f : free_) augment(f);
    Assignment a;
    a.row_to_col = std::move(x_);
    a.col_to_row = std::move(y_);
    a.u.resize(n_);
    double total = 0;
    for (int i = 0; i < n_; ++i) {
      const int j = a.row_to_col[i];
      const double cij = c_[static_cast<std::size_t>(i) * n_ + j];
      a.u[i] = cij - v_[j];
      total += cij;
    }
    a.v = std::move(v_);
    a.cost = total;
    return a;
  }

 private:
  // v[j] = column minimum; each column goes to the row attaining it (lowest index), the row
  // keeping the highest such column if it minimises several (JV's reverse order).
  void column_reduction() {
    std::vector<int> arg(n_, 0);
    std::copy(c_, c_ + n_, v_.begin());
    for (int i = 1; i < n_; ++i) {  // row-wise: the matrix is row-major
      const double* row = c_ + static_cast<std::size_t>(i) * n_;
      for (int j = 0; j < n_; ++j) {
        if (row[j] < v_[j]) {
          v_[j] = row[j];
          arg[j] = i;
        }
      }
    }
    for (int j = n_ - 1; j >= 0; --j) {
      const int i = arg[j];
      if (x_[i] < 0) {
        x_[i] = j;
        y_[j] = i;
      }
    }
    matched_once_.assign(n_, 0);
    for (int j = 0; j < n_; ++j) ++matched_once_[arg[j]];
  }

  void reduction_transfer() {
    free_.clear();
    for (int i = 0; i < n_; ++i) {
      if (x_[i] < 0) {
        free_.push_back(i);
      } else if (matched_once_[i] == 1) {
        const int j1 = x_[i];
        const double* row = c_ + static_cast<std::size_t>(i) * n_;
        v_[j1] -=
            std::min(reduced_min(row, v_.data(), 0, j1), reduced_min(row, v_.data(), j1 + 1, n_));
      }
    }
  }

  // Each free row takes its cheapest column; if that column is strictly cheaper than the
  // second cheapest, its price drops by the difference so the row's dual is the second minimum,
  // and the evicted owner bids again at once. With a tie, the row takes the second column and
  // the evicted owner waits for the next pass. Immediate re-bids are capped per pass: rounding
  // can make price drops tiny and chains very long on degenerate inputs; capped rows are simply
  // left for the augmentation, which is exact anyway.
  void augmenting_row_reduction(int passes) {
    for (int pass = 0; pass < passes && !free_.empty(); ++pass) {
      const std::size_t prev = free_.size();
      std::size_t k = 0, num_free = 0;
      long budget = kRebidsPerRow * n_;
      while (k < prev) {
        const int i = free_[k++];
        const double* row = c_ + static_cast<std::size_t>(i) * n_;
        double umin, usub;
        int j1, j2;
        two_smallest(row, v_.data(), n_, &umin, &j1, &usub, &j2);
        int i0 = y_[j1];
        const bool strict = umin < usub;
        if (strict) {
          v_[j1] -= usub - umin;
        } else if (i0 >= 0) {
          j1 = j2;
          i0 = y_[j2];
        }
        x_[i] = j1;
        y_[j1] = i;
        if (i0 >= 0) {
          x_[i0] = -1;
          if (strict && --budget >= 0) {
            free_[--k] = i0;
          } else {
            free_[num_free++] = i0;
          }
        }
      }
      free_.resize(num_free);
    }
  }

  // Dijkstra from free row f over the columns. col_ holds the columns in three parts:
  // [0, low) scanned, [low, up) at the current minimum distance and still to scan, [up, n)
  // not yet at the minimum. The first column at the minimum that is unmatched ends the path.
  // Unlike the original JV, each relaxation pass also tracks the minimum of the unscanned
  // distances, which saves the separate search pass in the common case of no ties.
  void augment(int f) {
    const int n = n_;
    double* d = d_.data();
    int* pred = pred_.data();
    int* col = col_.data();
    const double* v = v_.data();
    const int* y = y_.data();
    {
      const double* row = c_ + static_cast<std::size_t>(f) * n;
      for (int j = 0; j < n; ++j) {
        d[j] = row[j] - v[j];
        pred[j] = f;
        col[j] = j;
      }
    }
    int low = 0, up = 0, last = 0, end = -1;
    int k_next = -1;  // position of the smallest unscanned distance, if known
    double dmin = 0;
    while (end < 0) {
      if (up == low) {
        // All columns at the old minimum are scanned: move on to the next one.
        if (up == n) throw std::logic_error("solve_assignment: no augmenting path (internal)");
        last = low;
        if (k_next >= 0) {
          dmin = d[col[k_next]];
          std::swap(col[k_next], col[up++]);
        } else {  // JV's search pass: collect all columns at the minimum
          dmin = d[col[up++]];
          for (int k = up; k < n; ++k) {
            const int j = col[k];
            const double h = d[j];
            if (h <= dmin) {
              if (h < dmin) {
                up = low;
                dmin = h;
              }
              col[k] = col[up];
              col[up++] = j;
            }
          }
        }
        for (int k = low; k < up; ++k) {
          if (y[col[k]] < 0) {
            end = col[k];
            break;
          }
        }
        if (end >= 0) break;
      }
      // Scan the next column at the minimum: relax through the row that owns it.
      const int j1 = col[low++];
      const int i = y[j1];
      const double* row = c_ + static_cast<std::size_t>(i) * n;
      const double h = row[j1] - v[j1] - dmin;
      double best = kInf;
      k_next = -1;
      for (int k = up; k < n; ++k) {
        const int j = col[k];
        const double dj = row[j] - v[j] - h;
        const double dold = d[j];
        const int better = dj < dold;  // branch-free: this is unpredictable
        const double dnew = std::min(dj, dold);
        d[j] = dnew;
        const int keep = better - 1;  // all ones when not better
        pred[j] = (pred[j] & keep) | (i & ~keep);
        if (dnew <= best) {  // rare after the first few columns
          if (better && dj == dmin) {
            // Tie with the current minimum: to be scanned at this distance.
            if (y[j] < 0) {
              end = j;
              break;
            }
            if (k_next == up) k_next = k;  // the column swapped out was the best so far
            col[k] = col[up];
            col[up++] = j;
          } else if (dnew < best) {
            best = dnew;
            k_next = k;
          }
        }
      }
    }
    // Raise the prices of the columns scanned before the final minimum (the others are at
    // distance dmin and would not change).
    for (int k = 0; k < last; ++k) {
      const int j = col[k];
      v_[j] += d[j] - dmin;
    }
    // Flip the alternating path back to f.
    for (;;) {
      const int i = pred[end];
      y_[end] = i;
      const int next = x_[i];
      x_[i] = end;
      if (i == f) break;
      end = next;
    }
  }

  const int n_;
  const double* c_;
  std::vector<int> x_, y_;  // row -> column, column -> row, -1 when free
  std::vector<double> v_;   // column prices
  std::vector<int> free_;   // free rows
  std::vector<int> matched_once_;
  std::vector<double> d_;
  std::vector<int> pred_, col_;
};

Assignment trivial(const CostMatrix& cost) {
  Assignment a;
  if (cost.rows() == 1) {
    a.row_to_col = {0};
    a.col_to_row = {0};
    a.u = {0.0};
    a.v = {cost(0, 0)};
    a.cost = cost(0, 0);
  }
  return a;
}

}  // namespace

Assignment auction_prices(const CostMatrix& cost) {
  Assignment out;
  double max_abs = 0;
  const int n = validate(cost, &max_abs);
  if (n < 2 || max_abs == 0) return out;
  std::vector<double> v(static_cast<std::size_t>(n), 0.0);
  std::vector<int> row_to_col(static_cast<std::size_t>(n)), col_to_row(static_cast<std::size_t>(n));
  std::vector<int> waiting;
  // Forward auction (Bertsekas), Gauss-Seidel: a free row takes its cheapest column under the
  // prices and lowers that column's price by its margin over the second cheapest plus eps, the
  // owner it evicts bids next. eps shrinks 6-fold per phase down to 1e-5 of the cost range:
  // close enough that JV's paths become short, coarse enough to take few bids.
  const double eps_final = 1e-5 * max_abs;
  long budget = 400L * n;  // bids; degenerate costs could take many more: then solve cold
  for (double eps = max_abs / 8;; eps = std::max(eps_final, eps / 6)) {
    std::fill(row_to_col.begin(), row_to_col.end(), -1);
    std::fill(col_to_row.begin(), col_to_row.end(), -1);
    waiting.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) waiting[static_cast<std::size_t>(i)] = n - 1 - i;
    while (!waiting.empty()) {
      if (--budget < 0) return out;
      const int i = waiting.back();
      waiting.pop_back();
      double umin, usub;
      int j1, j2;
      two_smallest(cost.data() + static_cast<std::size_t>(i) * n, v.data(), n, &umin, &j1, &usub,
                   &j2);
      v[static_cast<std::size_t>(j1)] -= (usub - umin) + eps;
      const int owner = col_to_row[static_cast<std::size_t>(j1)];
      col_to_row[static_cast<std::size_t>(j1)] = i;
      row_to_col[static_cast<std::size_t>(i)] = j1;
      if (owner >= 0) {
        row_to_col[static_cast<std::size_t>(owner)] = -1;
        waiting.push_back(owner);
      }
    }
    if (eps <= eps_final) break;
  }
  out.row_to_col = std::move(row_to_col);
  out.col_to_row = std::move(col_to_row);
  out.v = std::move(v);
  return out;
}

Assignment solve_assignment(const CostMatrix& cost) {
  double max_abs = 0;
  const int n = validate(cost, &max_abs);
  if (n <= 1) return trivial(cost);
  Solver s(cost);
  s.cold_start();
  return s.finish();
}

Assignment solve_assignment(const CostMatrix& cost, const Assignment& warm) {
  double max_abs = 0;
  const int n = validate(cost, &max_abs);
  if (n <= 1) return trivial(cost);
  Solver s(cost);
  if (!s.warm_start(warm, max_abs)) s.cold_start();
  return s.finish();
}

}  // namespace swarmform
