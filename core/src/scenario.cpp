#include "swarmform/scenario.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "csv.hpp"
#include "swarmform/error.hpp"
#include "swarmform/glyphs.hpp"
#include "swarmform/rng.hpp"
#include "swarmform/yaml_reader.hpp"

namespace swarmform {

std::vector<int> Scenario::pattern_sizes() const {
  std::vector<int> sizes;
  for (const auto& p : patterns) sizes.push_back(static_cast<int>(p.points.size()));
  return sizes;
}

namespace {

Points points_from_csv(const YamlReader& r, const std::string& path, const std::string& field,
                       const std::string& filter_column, std::optional<double> filter_value) {
  const CsvTable t = read_csv(path, field);
  const int x = t.column("x"), y = t.column("y");
  if (x < 0 || y < 0) throw InputError(path, field, "the header must name columns 'x' and 'y'");
  int f = -1;
  if (!filter_column.empty()) {
    f = t.column(filter_column);
    if (f < 0)
      throw InputError(path, field, fmt::format("the header has no column '{}'", filter_column));
  }
  Points out;
  for (const auto& row : t.rows)
    if (f < 0 || row[f] == *filter_value) out.emplace_back(row[x], row[y]);
  if (out.empty())
    throw InputError(path, field,
                     f < 0 ? std::string("the file has no points")
                           : fmt::format("no row has {} = {}", filter_column, *filter_value));
  (void)r;
  return out;
}

void check_distinct(const Points& pts, const std::string& file, const std::string& field) {
  std::map<std::pair<double, double>, std::size_t> seen;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    auto [it, fresh] = seen.emplace(std::make_pair(pts[i].x(), pts[i].y()), i);
    if (!fresh)
      throw InputError(file, field,
                       fmt::format("points {} and {} are the same point ({}, {})", it->second, i,
                                   pts[i].x(), pts[i].y()));
  }
}

PatternSpec read_pattern(const YamlReader& r, const YAML::Node& n, const std::string& field) {
  r.map(n, field, {"glyph", "points", "file", "column", "value", "robots", "placement"});
  const int kinds = (n["glyph"] ? 1 : 0) + (n["points"] ? 1 : 0) + (n["file"] ? 1 : 0);
  if (kinds != 1) r.fail(field, n, "needs exactly one of 'glyph', 'points' or 'file'");
  if ((n["column"] || n["value"]) && !n["file"])
    r.fail(field, n, "'column' and 'value' go with 'file'");
  std::optional<long long> robots;
  if (n["robots"]) robots = r.integer(n["robots"], field + ".robots", 1, 1000000);
  PatternSpec p;
  if (n["placement"]) {
    const std::string placement = r.text(n["placement"], field + ".placement");
    if (placement != "optimal" && placement != "fixed")
      r.fail(field + ".placement", n["placement"], "must be 'optimal' or 'fixed'");
    p.fixed = placement == "fixed";
  }
  if (n["glyph"]) {
    const std::string g = r.text(n["glyph"], field + ".glyph");
    if (g.size() != 1 || !has_glyph(g[0]))
      r.fail(field + ".glyph", n["glyph"],
             fmt::format("'{}' is not a glyph (use one of A-Z, 0-9)", g));
    if (!robots) r.fail(field + ".robots", n, "is required with 'glyph'");
    p.label = std::string(1, static_cast<char>(std::toupper(static_cast<unsigned char>(g[0]))));
    p.points = glyph_points(g[0], static_cast<int>(*robots));
  } else {
    if (n["points"]) {
      p.points = r.points(n["points"], field + ".points");
      p.label = "points";
      check_distinct(p.points, r.file(), field + ".points");
    } else {
      const std::string file = r.path(r.text(n["file"], field + ".file"));
      std::string column;
      std::optional<double> value;
      if (n["column"] || n["value"]) {
        if (!n["column"] || !n["value"]) r.fail(field, n, "'column' and 'value' go together");
        column = r.text(n["column"], field + ".column");
        value = r.number(n["value"], field + ".value");
      }
      p.points = points_from_csv(r, file, field + ".file", column, value);
      p.label = std::filesystem::path(file).filename().string() +
                (column.empty() ? "" : fmt::format(":{}={}", column, *value));
      check_distinct(p.points, file, field + ".file");
    }
    if (robots && *robots != static_cast<long long>(p.points.size()))
      r.fail(field + ".robots", n["robots"],
             fmt::format("is {}, but the pattern has {} points", *robots, p.points.size()));
  }
  return p;
}

}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const std::string& file) {
  const YamlReader r(file, std::filesystem::path(file).parent_path());
  const YAML::Node root = YamlReader::load(yaml_text, file);  // const: lookups never insert
  r.map(root, "", {"name", "workspace", "robots", "obstacles", "patterns", "controller", "solver"});
  Scenario s;
  s.file = file;
  s.name = r.text(r.required(root, "", "name"), "name");
  if (s.name.empty() ||
      s.name.find_first_not_of(
          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") != std::string::npos)
    r.fail("name", root["name"], "must be a non-empty word of letters, digits, '_', '-' or '.'");

  const YAML::Node ws = r.map(r.required(root, "", "workspace"), "workspace", {"min", "max"});
  s.workspace.min = r.point(r.required(ws, "workspace", "min"), "workspace.min");
  s.workspace.max = r.point(r.required(ws, "workspace", "max"), "workspace.max");
  if (!(s.workspace.max.array() > s.workspace.min.array()).all())
    r.fail("workspace.max", ws["max"], "must be greater than workspace.min in both x and y");

  const YAML::Node rb = r.map(r.required(root, "", "robots"), "robots",
                              {"count", "radius", "max_speed", "max_accel", "start"});
  s.robots.count =
      static_cast<int>(r.integer(r.required(rb, "robots", "count"), "robots.count", 1, 1000000));
  s.robots.radius = r.positive(r.required(rb, "robots", "radius"), "robots.radius");
  if (rb["max_speed"]) s.robots.max_speed = r.positive(rb["max_speed"], "robots.max_speed");
  if (rb["max_accel"]) s.robots.max_accel = r.positive(rb["max_accel"], "robots.max_accel");
  const YAML::Node st =
      r.map(r.required(rb, "robots", "start"), "robots.start", {"random", "points", "file"});
  if (st.size() != 1)
    r.fail("robots.start", st, "needs exactly one of 'random', 'points' or 'file'");
  if (st["random"]) {
    const YAML::Node rnd = r.map(st["random"], "robots.start.random", {"seed"});
    s.robots.random_start = true;
    if (rnd["seed"])
      s.robots.seed = static_cast<std::uint64_t>(
          r.integer(rnd["seed"], "robots.start.random.seed", 0, 9007199254740991LL));
  } else {
    s.robots.random_start = false;
    s.robots.start_points =
        st["points"] ? r.points(st["points"], "robots.start.points")
                     : points_from_csv(r, r.path(r.text(st["file"], "robots.start.file")),
                                       "robots.start.file", "", std::nullopt);
  }

  if (const YAML::Node obs = root["obstacles"]; obs && !obs.IsNull()) {
    if (!obs.IsSequence()) r.fail("obstacles", obs, "must be a list");
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const std::string f = fmt::format("obstacles[{}]", i);
      r.map(obs[i], f, {"center", "radius"});
      s.obstacles.push_back({r.point(r.required(obs[i], f, "center"), f + ".center"),
                             r.positive(r.required(obs[i], f, "radius"), f + ".radius")});
    }
  }

  const YAML::Node pats = r.required(root, "", "patterns");
  if (!pats.IsSequence() || pats.size() == 0) r.fail("patterns", pats, "must be a non-empty list");
  for (std::size_t i = 0; i < pats.size(); ++i)
    s.patterns.push_back(read_pattern(r, pats[i], fmt::format("patterns[{}]", i)));

  if (const YAML::Node c = root["controller"]) {
    r.map(c, "controller",
          {"dt", "goal_tolerance", "max_steps", "time_horizon", "obstacle_time_horizon",
           "neighbor_dist", "max_neighbors", "safety_margin", "gain_distance", "reassign",
           "stall_steps", "allow_contacts", "synchronized_arrival"});
    auto& k = s.controller;
    auto pos = [&](const char* key, double& out) {
      if (c[key]) out = r.positive(c[key], std::string("controller.") + key);
    };
    pos("dt", k.dt);
    pos("goal_tolerance", k.goal_tolerance);
    pos("time_horizon", k.time_horizon);
    pos("obstacle_time_horizon", k.obstacle_time_horizon);
    pos("neighbor_dist", k.neighbor_dist);
    pos("gain_distance", k.gain_distance);
    if (c["max_steps"])
      k.max_steps =
          static_cast<int>(r.integer(c["max_steps"], "controller.max_steps", 1, 100000000));
    if (c["max_neighbors"])
      k.max_neighbors =
          static_cast<int>(r.integer(c["max_neighbors"], "controller.max_neighbors", 1, 1000));
    if (c["stall_steps"])
      k.stall_steps =
          static_cast<int>(r.integer(c["stall_steps"], "controller.stall_steps", 1, 100000000));
    if (c["safety_margin"]) {
      k.safety_margin = r.number(c["safety_margin"], "controller.safety_margin");
      if (k.safety_margin < 0 || k.safety_margin > 1)
        r.fail("controller.safety_margin", c["safety_margin"], "must be between 0 and 1");
    }
    if (c["reassign"]) k.reassign = r.boolean(c["reassign"], "controller.reassign");
    if (c["synchronized_arrival"])
      k.synchronized_arrival =
          r.boolean(c["synchronized_arrival"], "controller.synchronized_arrival");
    if (c["allow_contacts"])
      k.allow_contacts = r.boolean(c["allow_contacts"], "controller.allow_contacts");
  }
  if (const YAML::Node sv = root["solver"]) {
    r.map(sv, "solver",
          {"obstacle_sides", "grouping_restarts", "reading_order_tolerance", "max_nodes",
           "letter_gap", "time_limit"});
    if (sv["obstacle_sides"])
      s.solver.obstacle_model.sides =
          static_cast<int>(r.integer(sv["obstacle_sides"], "solver.obstacle_sides", 4, 64));
    if (sv["grouping_restarts"])
      s.solver.grouping_restarts = static_cast<int>(
          r.integer(sv["grouping_restarts"], "solver.grouping_restarts", 1, 10000));
    if (sv["reading_order_tolerance"]) {
      s.solver.reading_order_tolerance =
          r.number(sv["reading_order_tolerance"], "solver.reading_order_tolerance");
      if (s.solver.reading_order_tolerance < 0)
        r.fail("solver.reading_order_tolerance", sv["reading_order_tolerance"],
               "must be 0 or more");
    }
    if (sv["max_nodes"])
      s.solver.max_nodes =
          static_cast<long>(r.integer(sv["max_nodes"], "solver.max_nodes", 1, 1000000000));
    if (sv["letter_gap"]) s.solver.letter_gap = r.positive(sv["letter_gap"], "solver.letter_gap");
    if (sv["time_limit"]) {
      s.solver.time_limit = r.positive(sv["time_limit"], "solver.time_limit");
      if (s.solver.time_limit > 86400)
        r.fail("solver.time_limit", sv["time_limit"], "must be at most 86400 (a day)");
    }
  }
  validate_scenario(s);
  return s;
}

Scenario load_scenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the scenario file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), path);
}

void validate_scenario(const Scenario& s) {
  const auto& f = s.file;
  long long total = 0;
  for (const auto& p : s.patterns) total += static_cast<long long>(p.points.size());
  if (total != s.robots.count)
    throw InputError(
        f, "patterns",
        fmt::format("need {} robots in all, but robots.count is {}", total, s.robots.count));
  const double r = s.robots.radius;
  const Vec2 lo = s.workspace.min + Vec2(r, r), hi = s.workspace.max - Vec2(r, r);
  if (!(hi.array() >= lo.array()).all())
    throw InputError(f, "robots.radius", "a robot of this radius does not fit in the workspace");
  const double least_gap = 2 * r * (1 + s.controller.safety_margin);
  if (s.solver.letter_gap > 0 && s.solver.letter_gap < least_gap)
    throw InputError(
        f, "solver.letter_gap",
        fmt::format(
            "must be at least 2 * radius * (1 + controller.safety_margin) = {:.4g}, or robots of "
            "different groups could not all reach their goals",
            least_gap));
  if (s.robots.random_start) return;
  const Points& pts = s.robots.start_points;
  const std::string field = "robots.start";
  if (static_cast<int>(pts.size()) != s.robots.count)
    throw InputError(
        f, field,
        fmt::format("gives {} starts, but robots.count is {}", pts.size(), s.robots.count));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!(pts[i].array() >= lo.array()).all() || !(pts[i].array() <= hi.array()).all())
      throw InputError(
          f, field,
          fmt::format("start {} ({}, {}) is not inside the workspace by the robot radius {}", i,
                      pts[i].x(), pts[i].y(), r));
    for (std::size_t o = 0; o < s.obstacles.size(); ++o)
      if ((pts[i] - s.obstacles[o].center).norm() < r + s.obstacles[o].radius)
        throw InputError(f, field, fmt::format("start {} overlaps obstacles[{}]", i, o));
  }
  // Sorted sweep along x: only neighbours closer than 2r in x can overlap.
  std::vector<std::size_t> order(pts.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) {
    return pts[a].x() < pts[b].x() || (pts[a].x() == pts[b].x() && a < b);
  });
  for (std::size_t a = 0; a < order.size(); ++a)
    for (std::size_t b = a + 1; b < order.size() && pts[order[b]].x() - pts[order[a]].x() < 2 * r;
         ++b)
      if ((pts[order[a]] - pts[order[b]]).norm() < 2 * r)
        throw InputError(
            f, field,
            fmt::format("starts {} and {} overlap (centres {:.6g} apart, less than 2 * radius)",
                        std::min(order[a], order[b]), std::max(order[a], order[b]),
                        (pts[order[a]] - pts[order[b]]).norm()));
}

Points make_starts(const Scenario& s, std::uint64_t seed) {
  if (!s.robots.random_start) return s.robots.start_points;
  const double r = s.robots.radius;
  const Vec2 lo = s.workspace.min + Vec2(r, r), hi = s.workspace.max - Vec2(r, r);
  // A uniform grid of cells at least 2r wide (wider in a sparse workspace: about one robot a
  // cell, so the grid stays small): a new start is checked against the 3 x 3 cells around it,
  // each a linked list of the starts in it.
  const Vec2 span = hi - lo;
  const double cell = std::max(2 * r, std::sqrt(std::max(0.0, span.x()) * std::max(0.0, span.y()) /
                                                std::max(1, s.robots.count)));
  const double cells_x = std::floor(span.x() / cell) + 1, cells_y = std::floor(span.y() / cell) + 1;
  if (cells_x * cells_y > 5e7)
    throw InputError(s.file, "robots.radius",
                     "is too small for the workspace (over 5e7 grid cells)");
  const auto nx = static_cast<long>(cells_x), ny = static_cast<long>(cells_y);
  std::vector<int> head(static_cast<std::size_t>(nx * ny), -1), next;
  Rng rng(seed);
  Points pts;
  const long long max_tries = 2000LL * s.robots.count + 100000;
  long long tries = 0;
  while (static_cast<int>(pts.size()) < s.robots.count) {
    if (++tries > max_tries)
      throw InputError(
          s.file, "robots.start.random",
          fmt::format("placed only {} of {} robots without overlap after {} tries: the "
                      "workspace is too crowded",
                      pts.size(), s.robots.count, max_tries));
    const double x = rng.uniform(lo.x(), hi.x());
    const double y = rng.uniform(lo.y(), hi.y());
    const Vec2 p(x, y);
    bool ok = true;
    for (const Disk& o : s.obstacles)
      if ((p - o.center).norm() < r + o.radius) ok = false;
    const long cx = std::min(nx - 1, static_cast<long>((x - lo.x()) / cell));
    const long cy = std::min(ny - 1, static_cast<long>((y - lo.y()) / cell));
    for (long gx = std::max(0L, cx - 1); ok && gx <= std::min(nx - 1, cx + 1); ++gx)
      for (long gy = std::max(0L, cy - 1); ok && gy <= std::min(ny - 1, cy + 1); ++gy)
        for (int j = head[static_cast<std::size_t>(gx * ny + gy)]; ok && j >= 0;
             j = next[static_cast<std::size_t>(j)])
          if ((pts[static_cast<std::size_t>(j)] - p).norm() < 2 * r) ok = false;
    if (!ok) continue;
    int& first = head[static_cast<std::size_t>(cx * ny + cy)];
    next.push_back(first);
    first = static_cast<int>(pts.size());
    pts.push_back(p);
  }
  return pts;
}

}  // namespace swarmform
