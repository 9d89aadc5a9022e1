// The built-in stroke font and its arc-length sampler. Hand-written on purpose: no Debian
// library provides a stroke (single-line) font whose glyphs can be sampled by arc length, and
// the outline fonts that are packaged would give two dots per stroke (one per edge). The glyphs
// are drawn like a simple vector font so that a letter still reads with 10 to 150 dots.
#include "swarmform/glyphs.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdio>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string>

namespace swarmform {

namespace {

constexpr int kGlyphCount = 36;  // 'A'-'Z' then '0'-'9'.

// A glyph as written in the table: polylines of (x, y) in the 4 x 6 cell.
using RawPolyline = std::vector<std::array<double, 2>>;
using RawGlyph = std::vector<RawPolyline>;

// Every polyline is drawn once and no segment is traced twice (a retraced segment would put two
// dots on the same spot). Letters whose graph has only two odd vertices are one polyline. Round
// letters are octagons: chamfers read as curves at these dot counts.
const std::array<RawGlyph, kGlyphCount>& raw_glyphs() {
  static const std::array<RawGlyph, kGlyphCount> kRaw = {{
      // A: left leg, bar, apex and back down to the bar, then the right foot. Drawing the bar
      // inside the first polyline spaces the dots at its ends better than a separate bar does.
      {{{0, 0}, {2.0 / 3, 2}, {10.0 / 3, 2}, {2, 6}, {2.0 / 3, 2}}, {{10.0 / 3, 2}, {4, 0}}},
      // B: mid bar, lower bowl, stem, upper bowl.
      {{{0, 3}, {3, 3}, {4, 2}, {4, 1}, {3, 0}, {0, 0}, {0, 6}, {3, 6}, {4, 5}, {4, 4}, {3, 3}}},
      // C
      {{{4, 5}, {3, 6}, {1, 6}, {0, 5}, {0, 1}, {1, 0}, {3, 0}, {4, 1}}},
      // D
      {{{0, 0}, {0, 6}, {2.5, 6}, {4, 4.5}, {4, 1.5}, {2.5, 0}, {0, 0}}},
      // E
      {{{4, 6}, {0, 6}, {0, 0}, {4, 0}}, {{0, 3}, {3, 3}}},
      // F
      {{{4, 6}, {0, 6}, {0, 0}}, {{0, 3}, {3, 3}}},
      // G
      {{{4, 5}, {3, 6}, {1, 6}, {0, 5}, {0, 1}, {1, 0}, {3, 0}, {4, 1}, {4, 3}, {2, 3}}},
      // H
      {{{0, 0}, {0, 6}}, {{4, 0}, {4, 6}}, {{0, 3}, {4, 3}}},
      // I
      {{{1, 6}, {3, 6}}, {{2, 6}, {2, 0}}, {{1, 0}, {3, 0}}},
      // J
      {{{2, 6}, {4, 6}, {4, 1}, {3, 0}, {1, 0}, {0, 1}, {0, 2}}},
      // K
      {{{0, 0}, {0, 6}}, {{4, 6}, {0, 3}, {4, 0}}},
      // L
      {{{0, 6}, {0, 0}, {4, 0}}},
      // M
      {{{0, 0}, {0, 6}, {2, 3}, {4, 6}, {4, 0}}},
      // N
      {{{0, 0}, {0, 6}, {4, 0}, {4, 6}}},
      // O
      {{{1.2, 0}, {2.8, 0}, {4, 1.2}, {4, 4.8}, {2.8, 6}, {1.2, 6}, {0, 4.8}, {0, 1.2}, {1.2, 0}}},
      // P
      {{{0, 0}, {0, 6}, {3, 6}, {4, 5}, {4, 4}, {3, 3}, {0, 3}}},
      // Q: one polyline, the tail crosses the lower-right chamfer.
      {{{2, 2},
        {3.5, 0.5},
        {4, 1},
        {4, 5},
        {3, 6},
        {1, 6},
        {0, 5},
        {0, 1},
        {1, 0},
        {3, 0},
        {3.5, 0.5},
        {4, 0}}},
      // R: the bowl runs on into the leg (a leg branching off the bar crowds the dots there).
      {{{0, 0}, {0, 6}, {3, 6}, {4, 5}, {4, 4}, {3, 3}, {4, 0}}, {{0, 3}, {3, 3}}},
      // S
      {{{4, 5},
        {3, 6},
        {1, 6},
        {0, 5},
        {0, 4},
        {1, 3},
        {3, 3},
        {4, 2},
        {4, 1},
        {3, 0},
        {1, 0},
        {0, 1}}},
      // T
      {{{0, 6}, {4, 6}}, {{2, 6}, {2, 0}}},
      // U
      {{{0, 6}, {0, 1}, {1, 0}, {3, 0}, {4, 1}, {4, 6}}},
      // V
      {{{0, 6}, {2, 0}, {4, 6}}},
      // W
      {{{0, 6}, {0, 0}, {2, 3}, {4, 0}, {4, 6}}},
      // X
      {{{0, 0}, {4, 6}}, {{0, 6}, {4, 0}}},
      // Y
      {{{0, 6}, {2, 3}, {2, 0}}, {{4, 6}, {2, 3}}},
      // Z
      {{{0, 6}, {4, 6}, {0, 0}, {4, 0}}},
      // 0: narrower than O and slashed, so that the two differ.
      {{{1.2, 0}, {2.8, 0}, {3.6, 1}, {3.6, 5}, {2.8, 6}, {1.2, 6}, {0.4, 5}, {0.4, 1}, {1.2, 0}},
       {{1.3, 1.8}, {2.7, 4.2}}},
      // 1
      {{{1, 5}, {2, 6}, {2, 0}}, {{1, 0}, {3, 0}}},
      // 2
      {{{0, 5}, {1, 6}, {3, 6}, {4, 5}, {4, 4}, {0, 0}, {4, 0}}},
      // 3
      {{{0, 5}, {1, 6}, {3, 6}, {4, 5}, {4, 4}, {3, 3}, {4, 2}, {4, 1}, {3, 0}, {1, 0}, {0, 1}},
       {{1.5, 3}, {3, 3}}},
      // 4: one polyline, the bar crosses the stem.
      {{{3, 0}, {3, 6}, {0, 2}, {4, 2}}},
      // 5
      {{{4, 6}, {0, 6}, {0, 3.5}, {3, 3.5}, {4, 2.5}, {4, 1}, {3, 0}, {1, 0}, {0, 1}}},
      // 6
      {{{4, 5},
        {3, 6},
        {1, 6},
        {0, 5},
        {0, 1},
        {1, 0},
        {3, 0},
        {4, 1},
        {4, 2.5},
        {3, 3.5},
        {1, 3.5},
        {0, 2.5}}},
      // 7
      {{{0, 6}, {4, 6}, {1.5, 0}}},
      // 8: waist, lower loop, upper loop (slightly narrower).
      {{{1, 3},
        {3, 3},
        {4, 2},
        {4, 1},
        {3, 0},
        {1, 0},
        {0, 1},
        {0, 2},
        {1, 3},
        {0.2, 3.8},
        {0.2, 5.2},
        {1, 6},
        {3, 6},
        {3.8, 5.2},
        {3.8, 3.8},
        {3, 3}}},
      // 9
      {{{0, 1},
        {1, 0},
        {3, 0},
        {4, 1},
        {4, 5},
        {3, 6},
        {1, 6},
        {0, 5},
        {0, 3.5},
        {1, 2.5},
        {3, 2.5},
        {4, 3.5}}},
  }};
  return kRaw;
}

const std::array<std::vector<Polyline>, kGlyphCount>& glyph_table() {
  static const std::array<std::vector<Polyline>, kGlyphCount> kTable = [] {
    std::array<std::vector<Polyline>, kGlyphCount> table;
    for (int g = 0; g < kGlyphCount; ++g) {
      for (const RawPolyline& raw : raw_glyphs()[g]) {
        Polyline line;
        for (const auto& p : raw) line.emplace_back(p[0], p[1]);
        table[g].push_back(std::move(line));
      }
    }
    return table;
  }();
  return kTable;
}

// Index into the table, or -1. Upper-casing by hand keeps it independent of the C locale.
int glyph_index(char c) {
  if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= '0' && c <= '9') return 26 + (c - '0');
  return -1;
}

std::string describe(char c) {
  const auto code = static_cast<unsigned char>(c);
  char buffer[32];
  if (code >= 0x20 && code < 0x7f) {
    std::snprintf(buffer, sizeof(buffer), "'%c' (0x%02x)", c, code);
  } else {
    std::snprintf(buffer, sizeof(buffer), "0x%02x", code);
  }
  return buffer;
}

int checked_index(char c, const char* caller) {
  const int index = glyph_index(c);
  if (index < 0) {
    throw std::invalid_argument(std::string(caller) + ": no glyph for character " + describe(c) +
                                " (the font has A-Z, a-z and 0-9)");
  }
  return index;
}

// The strokes laid end to end as one arc-length parameter; pen-up jumps have no length.
class StrokePath {
 public:
  explicit StrokePath(const std::vector<Polyline>& strokes) {
    for (const Polyline& line : strokes) {
      for (std::size_t i = 1; i < line.size(); ++i) {
        const double length = (line[i] - line[i - 1]).norm();
        segments_.push_back({line[i - 1], line[i], total_, length});
        total_ += length;
      }
    }
  }

  double length() const { return total_; }

  Vec2 at(double t) const {
    // The last segment starting at or before t.
    auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                               [](double value, const Segment& s) { return value < s.start; });
    const Segment& s = it == segments_.begin() ? segments_.front() : *std::prev(it);
    const double u = std::clamp((t - s.start) / s.length, 0.0, 1.0);
    Vec2 p = s.a + u * (s.b - s.a);
    // Keep rounding from stepping off the segment's box (and so off the cell).
    for (int k = 0; k < 2; ++k)
      p[k] = std::clamp(p[k], std::min(s.a[k], s.b[k]), std::max(s.a[k], s.b[k]));
    return p;
  }

 private:
  struct Segment {
    Vec2 a, b;
    double start, length;
  };
  std::vector<Segment> segments_;
  double total_ = 0;
};

}  // namespace

bool has_glyph(char c) { return glyph_index(c) >= 0; }

const std::vector<Polyline>& glyph_strokes(char c) {
  return glyph_table()[checked_index(c, "glyph_strokes")];
}

namespace {

// A sampling that keeps every vertex of the strokes (corners make a letter read) and spreads the
// other points over the segments so that the largest spacing is as small as possible: each
// point in turn goes to the segment whose spacing is widest. Needs count >= the vertex count.
std::optional<Points> with_corners(const std::vector<Polyline>& strokes, int count) {
  Points vertices;
  struct Segment {
    Vec2 a, b;
    int inner = 0;
    double spacing() const { return (b - a).norm() / (inner + 1); }
  };
  std::vector<Segment> segments;
  for (const auto& line : strokes) {
    for (std::size_t i = 0; i < line.size(); ++i) {
      if (std::find(vertices.begin(), vertices.end(), line[i]) == vertices.end())
        vertices.push_back(line[i]);
      if (i + 1 < line.size()) segments.push_back({line[i], line[i + 1]});
    }
  }
  const int inner = count - static_cast<int>(vertices.size());
  if (inner < 0 || segments.empty()) return std::nullopt;
  for (int k = 0; k < inner; ++k) {
    std::size_t widest = 0;
    for (std::size_t i = 1; i < segments.size(); ++i)
      if (segments[i].spacing() > segments[widest].spacing()) widest = i;
    ++segments[widest].inner;
  }
  Points points = vertices;
  for (const auto& seg : segments)
    for (int k = 1; k <= seg.inner; ++k)
      points.push_back(seg.a + (seg.b - seg.a) * (static_cast<double>(k) / (seg.inner + 1)));
  return points;
}

}  // namespace

Points glyph_points(char c, int count) {
  const int index = checked_index(c, "glyph_points");
  if (count < 1) {
    throw std::invalid_argument("glyph_points: count must be at least 1 for character " +
                                describe(c) + ", got " + std::to_string(count));
  }
  const StrokePath path(glyph_table()[index]);
  const double total = path.length();
  if (count == 1) return {path.at(0.5 * total)};

  // Several phases of the same even spacing: a phase that lands two dots on a join (a stroke end
  // touching another stroke, a crossing, a closed loop) loses to one that does not.
  Points best;
  double best_distance = -1;
  const auto consider = [&](Points candidate) {
    const double d = min_pairwise_distance(candidate);
    if (d > best_distance) {  // Strict: on a tie the earlier candidate stays.
      best = std::move(candidate);
      best_distance = d;
    }
  };
  const auto shifted = [&](double phase) {
    Points points;
    points.reserve(count);
    for (int k = 0; k < count; ++k) points.push_back(path.at((k + phase) * total / count));
    return points;
  };
  Points inclusive;
  inclusive.reserve(count);
  // k / (count - 1.0) is exactly 1 for the last k, so the path's end is hit exactly.
  for (int k = 0; k < count; ++k) inclusive.push_back(path.at(total * (k / (count - 1.0))));
  consider(std::move(inclusive));
  for (double phase : {0.5, 0.25, 0.75}) consider(shifted(phase));
  if (auto cornered = with_corners(glyph_strokes(c), count)) consider(std::move(*cornered));
  // Safety net for the promise of distinct points; never needed by the font for counts up to
  // 2000 (checked exhaustively), so it does not change any result in practice.
  for (int denominator = 8; best_distance <= 0 && denominator <= 64; denominator *= 2) {
    for (int j = 1; j < denominator && best_distance <= 0; j += 2) {
      consider(shifted(static_cast<double>(j) / denominator));
    }
  }
  if (best_distance <= 0) {
    throw std::logic_error("glyph_points: no sampling of " + describe(c) + " with " +
                           std::to_string(count) + " distinct points");
  }
  return best;
}

}  // namespace swarmform
