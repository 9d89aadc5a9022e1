// SVG and HTML are written by hand: they are text formats, and no Debian C++ library draws
// plots to SVG without bringing a GUI toolkit along.
#include "swarmform/render.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "csv.hpp"
#include "player_html.hpp"
#include "swarmform/error.hpp"
#include "swarmform/run_spec.hpp"
#include "swarmform/sim.hpp"

namespace fs = std::filesystem;

namespace swarmform {

const char* group_colour(int g) {
  static const char* palette[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e",
                                  "#17becf", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22"};
  return palette[static_cast<std::size_t>(g) % 10];
}

namespace {

Vec2 pair_of(const nlohmann::json& j) { return {j.at(0).get<double>(), j.at(1).get<double>()}; }

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) throw InputError(path.string(), "--out", "cannot write the file");
}

// An SVG canvas with a plot area mapped from data coordinates.
class Svg {
 public:
  Svg(double width, double height) : w_(width), h_(height) {}
  void area(double x0, double y0, double pw, double ph, Box data) {
    x0_ = x0, y0_ = y0, pw_ = pw, ph_ = ph, data_ = data;
  }
  double sx(double x) const { return x0_ + (x - data_.min.x()) / data_.size().x() * pw_; }
  double sy(double y) const { return y0_ + ph_ - (y - data_.min.y()) / data_.size().y() * ph_; }
  double scale() const { return pw_ / data_.size().x(); }
  void raw(const std::string& s) { out_ << s << '\n'; }
  void circle(const Vec2& c, double r_px, const std::string& fill,
              const std::string& stroke = "none", const std::string& cls = "") {
    out_ << fmt::format(R"(<circle{} cx="{:.2f}" cy="{:.2f}" r="{:.2f}" fill="{}" stroke="{}"/>)",
                        cls.empty() ? "" : fmt::format(R"( class="{}")", cls), sx(c.x()), sy(c.y()),
                        r_px, fill, stroke)
         << '\n';
  }
  void polyline(const std::vector<Vec2>& pts, const std::string& colour, double width,
                double opacity = 1) {
    std::string p;
    for (const auto& q : pts) p += fmt::format("{:.1f},{:.1f} ", sx(q.x()), sy(q.y()));
    out_
        << fmt::format(
               R"(<polyline points="{}" fill="none" stroke="{}" stroke-width="{}" stroke-opacity="{}"/>)",
               p, colour, width, opacity)
        << '\n';
  }
  void text(double x, double y, const std::string& s, int size = 12,
            const std::string& anchor = "middle") {
    out_
        << fmt::format(
               R"(<text x="{:.1f}" y="{:.1f}" font-family="sans-serif" font-size="{}" text-anchor="{}">{}</text>)",
               x, y, size, anchor, s)
        << '\n';
  }
  // Frame, ticks and labels of the plot area.
  void axes(const std::string& xlabel, const std::string& ylabel, const std::string& title) {
    out_
        << fmt::format(
               R"(<rect x="{:.1f}" y="{:.1f}" width="{:.1f}" height="{:.1f}" fill="none" stroke="#000"/>)",
               x0_, y0_, pw_, ph_)
        << '\n';
    for (int axis = 0; axis < 2; ++axis) {
      const double lo = data_.min(axis), hi = data_.max(axis);
      const double step = nice_step((hi - lo) / 5);
      for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9; v += step) {
        if (axis == 0) {
          raw(fmt::format(
              R"(<line x1="{0:.1f}" y1="{1:.1f}" x2="{0:.1f}" y2="{2:.1f}" stroke="#000"/>)", sx(v),
              y0_ + ph_, y0_ + ph_ + 4));
          text(sx(v), y0_ + ph_ + 16, fmt::format("{:g}", v), 10);
        } else {
          raw(fmt::format(
              R"(<line x1="{0:.1f}" y1="{1:.1f}" x2="{2:.1f}" y2="{1:.1f}" stroke="#000"/>)",
              x0_ - 4, sy(v), x0_));
          text(x0_ - 6, sy(v) + 3, fmt::format("{:g}", v), 10, "end");
        }
      }
    }
    text(x0_ + pw_ / 2, y0_ + ph_ + 32, xlabel, 11);
    raw(fmt::format(
        R"svg(<text x="{0:.1f}" y="{1:.1f}" font-family="sans-serif" font-size="11" text-anchor="middle" transform="rotate(-90 {0:.1f} {1:.1f})">{2}</text>)svg",
        x0_ - 34, y0_ + ph_ / 2, ylabel));
    text(x0_ + pw_ / 2, y0_ - 8, title, 13);
  }
  std::string str() const {
    return fmt::format(
               R"(<svg xmlns="http://www.w3.org/2000/svg" width="{:.0f}" height="{:.0f}" viewBox="0 0 {:.0f} {:.0f}">)",
               w_, h_, w_, h_) +
           "\n<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n" + out_.str() + "</svg>\n";
  }

  static double nice_step(double raw_step) {
    if (raw_step <= 0) return 1;
    const double p = std::pow(10, std::floor(std::log10(raw_step)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
      if (m * p >= raw_step) return m * p;
    return 10 * p;
  }

 private:
  double w_, h_, x0_ = 0, y0_ = 0, pw_ = 1, ph_ = 1;
  Box data_{{0, 0}, {1, 1}};
  std::ostringstream out_;
};

enum class Show { kStarts, kGoals, kMotion, kFinal };

constexpr std::size_t kMaxPlottedRobots = 1000;

// One workspace panel: obstacles to scale, robots as disks of their true radius.
void panel(Svg& svg, const RunRecord& run, std::size_t frame, Show show, const std::string& title) {
  svg.axes("x", "y", title);
  const double px = svg.scale();
  for (const Disk& o : run.obstacles)
    svg.circle(o.center, o.radius * px, "#9e9e9e", "none", "obstacle");
  if (show != Show::kStarts)
    for (std::size_t g = 0; g < run.group_goals.size(); ++g)
      for (const Vec2& q : run.group_goals[g])
        svg.circle(q, std::max(1.5, 0.3 * run.radius * px), group_colour(static_cast<int>(g)),
                   "none", "goal");
  if (show == Show::kMotion) {
    std::size_t first = frame;  // the trail: the last 2 s
    while (first > 0 && run.time_of(first - 1) >= run.time_of(frame) - 2.0) --first;
    for (std::size_t i = 0; i < run.group_of.size(); ++i) {
      std::vector<Vec2> pts;
      for (std::size_t k = first; k <= frame; ++k) pts.push_back(run.frames[k][i]);
      svg.polyline(pts, group_colour(run.group_of[i]), 1.2, 0.6);
    }
  }
  for (std::size_t i = 0; i < run.group_of.size(); ++i) {
    const std::string c = group_colour(run.group_of[i]);
    const bool hollow = show == Show::kGoals;
    svg.circle(run.frames[frame][i], run.radius * px, hollow ? "none" : c, hollow ? c : "#000",
               "robot");
  }
}

std::string snapshot(const RunRecord& run, std::size_t frame, Show show, const std::string& title) {
  Svg svg(520, 540);
  svg.area(60, 40, 440, 440 * run.workspace.size().y() / run.workspace.size().x(), run.workspace);
  panel(svg, run, frame, show, title);
  return svg.str();
}

std::string figure3(const RunRecord& run, const std::vector<std::pair<std::size_t, Show>>& views,
                    const std::vector<std::string>& titles) {
  const double cell = 360, plot = 280;
  const double ph = plot * run.workspace.size().y() / run.workspace.size().x();
  Svg svg(3 * cell, 2 * (ph + 80));
  for (std::size_t v = 0; v < views.size(); ++v) {
    svg.area(60 + cell * static_cast<double>(v % 3), 40 + (ph + 80) * static_cast<double>(v / 3),
             plot, ph, run.workspace);
    panel(svg, run, views[v].first, views[v].second, titles[v]);
  }
  return svg.str();
}

// Error of robot i at frame k: distance to the goal it held then (final goal at the end).
std::string error_plot(const RunRecord& run, const std::vector<std::vector<double>>& series,
                       const std::vector<int>& colour_of, const std::string& ylabel,
                       const std::string& title) {
  double top = 0;
  for (const auto& s : series)
    for (double v : s) top = std::max(top, v);
  const std::size_t frames = run.frames.size();
  Svg svg(720, 420);
  svg.area(70, 40, 620, 320,
           Box{{0, 0}, {std::max(run.dt, run.time_of(frames - 1)), std::max(top, 1e-9) * 1.05}});
  svg.axes("time [s]", ylabel, title);
  const std::size_t stride = std::max<std::size_t>(1, frames / 400);
  for (std::size_t s = 0; s < series.size(); ++s) {
    if (series[s].empty()) continue;  // not drawn
    std::vector<Vec2> pts;
    for (std::size_t k = 0; k < frames; k += stride) pts.emplace_back(run.time_of(k), series[s][k]);
    pts.emplace_back(run.time_of(frames - 1), series[s][frames - 1]);
    svg.polyline(pts, group_colour(colour_of[s]), 1.0, 0.8);
  }
  return svg.str();
}

}  // namespace

RunRecord read_run(const std::string& dir, const SimResult* trajectory) {
  const fs::path report_path = fs::path(dir) / "report.json";
  std::ifstream f(report_path);
  if (!f) throw InputError(report_path.string(), "", "cannot open (run `swarmform sim` first)");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(f);
  } catch (const std::exception& e) {
    throw InputError(report_path.string(), "", std::string("not valid JSON: ") + e.what());
  }
  RunRecord run;
  try {
    run.scenario = j.at("scenario");
    run.workspace = {pair_of(j.at("workspace").at("min")), pair_of(j.at("workspace").at("max"))};
    run.radius = j.at("radius");
    run.dt = j.at("dt");
    run.goal_tolerance = j.at("goal_tolerance");
    for (const auto& o : j.at("obstacles"))
      run.obstacles.push_back({pair_of(o.at("center")), o.at("radius")});
    for (const auto& g : j.at("groups")) {
      Points goals;
      for (const auto& q : g.at("goals")) goals.push_back(pair_of(q));
      run.group_goals.push_back(std::move(goals));
    }
    for (const auto& r : j.at("robots")) {
      run.group_of.push_back(r.at("group"));
      run.final_goal.push_back(pair_of(r.at("goal")));
    }
    for (const char* key : {"formed", "steps", "sim_time_s", "wall_time_s", "total_distance",
                            "min_robot_distance", "min_obstacle_clearance", "method"})
      run.metrics[key] = j.at(key);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(report_path.string(), "",
                     std::string("missing or malformed field: ") + e.what());
  }
  const std::size_t n = run.group_of.size();
  if (trajectory) {
    if (trajectory->trajectory.empty() || trajectory->trajectory.front().size() != n)
      throw std::invalid_argument("read_run: the trajectory does not match report.json");
    for (const auto& frame : trajectory->trajectory) {
      Points p(n);
      for (std::size_t i = 0; i < n; ++i) p[i] = frame[i].position;
      run.frames.push_back(std::move(p));
    }
    run.frame_steps = trajectory->trajectory_steps;
    return run;
  }
  const fs::path csv_path = fs::path(dir) / "trajectory.csv";
  const CsvTable t = read_csv(csv_path.string(), "trajectory");
  const int step = t.column("step"), robot = t.column("robot"), x = t.column("x"),
            y = t.column("y");
  if (step < 0 || robot < 0 || x < 0 || y < 0)
    throw InputError(csv_path.string(), "", "the header must name step, robot, x and y");
  for (std::size_t row = 0; row < t.rows.size(); ++row) {
    const double k = t.rows[row][static_cast<std::size_t>(step)];
    const auto i = static_cast<std::size_t>(t.rows[row][static_cast<std::size_t>(robot)]);
    if (i >= n)
      throw InputError(
          csv_path.string(), "",
          fmt::format("line {}: robot {} is not in report.json", t.line_of_row[row], i));
    // Rows come step by step, in ascending steps (every step, or every k-th).
    if (run.frame_steps.empty() || k != run.frame_steps.back()) {
      if (!run.frame_steps.empty() && k < run.frame_steps.back())
        throw InputError(csv_path.string(), "",
                         fmt::format("line {}: step {} after step {}", t.line_of_row[row], k,
                                     run.frame_steps.back()));
      run.frame_steps.push_back(static_cast<int>(k));
      run.frames.emplace_back(n, Vec2::Zero());
    }
    run.frames.back()[i] =
        Vec2(t.rows[row][static_cast<std::size_t>(x)], t.rows[row][static_cast<std::size_t>(y)]);
  }
  if (run.frames.empty()) throw InputError(csv_path.string(), "", "no rows");
  return run;
}

std::vector<std::string> render_run(const RunRecord& run, const std::string& dir) {
  const fs::path out(dir);
  const std::size_t last = run.frames.size() - 1;
  const std::size_t t1 = last / 3, t2 = 2 * last / 3;
  auto at = [&](std::size_t k) { return fmt::format("{:.1f} s", run.time_of(k)); };
  const std::vector<std::pair<std::string, std::string>> files = {
      {"snapshot_start.svg", snapshot(run, 0, Show::kStarts, "(a) starts, coloured by group")},
      {"snapshot_goals.svg", snapshot(run, 0, Show::kGoals, "(b) optimal patterns (goals)")},
      {"snapshot_t1.svg", snapshot(run, t1, Show::kMotion, "(c) moving, t = " + at(t1))},
      {"snapshot_t2.svg", snapshot(run, t2, Show::kMotion, "(d) moving, t = " + at(t2))},
      {"snapshot_final.svg",
       snapshot(run, last, Show::kFinal, "(e) final formation, t = " + at(last))},
  };
  std::vector<std::string> written;
  for (const auto& [name, text] : files) {
    write_text(out / name, text);
    written.push_back((out / name).string());
  }
  write_text(out / "figure3.svg", figure3(run,
                                          {{0, Show::kStarts},
                                           {0, Show::kGoals},
                                           {t1, Show::kMotion},
                                           {t2, Show::kMotion},
                                           {last, Show::kFinal}},
                                          {"(a) starts", "(b) optimal patterns",
                                           "(c) t = " + at(t1), "(d) t = " + at(t2), "(e) final"}));
  written.push_back((out / "figure3.svg").string());

  // Fig. 4 and 5: the error of each robot to its final goal, and its sum per group. Beyond
  // kMaxPlottedRobots robots, Fig. 4 draws every k-th one (a picture of 10,000 lines is
  // tens of MB and shows nothing more); Fig. 5 sums every robot.
  const std::size_t n = run.group_of.size();
  const std::size_t every = (n + kMaxPlottedRobots - 1) / kMaxPlottedRobots;
  std::vector<std::vector<double>> per_robot(n);
  std::vector<std::vector<double>> per_group(run.group_goals.size(),
                                             std::vector<double>(run.frames.size(), 0));
  for (std::size_t i = 0; i < n; ++i)
    if (i % every == 0) per_robot[i].resize(run.frames.size());
  for (std::size_t k = 0; k < run.frames.size(); ++k)
    for (std::size_t i = 0; i < n; ++i) {
      const double e = (run.frames[k][i] - run.final_goal[i]).norm();
      if (!per_robot[i].empty()) per_robot[i][k] = e;
      per_group[static_cast<std::size_t>(run.group_of[i])][k] += e;
    }
  std::vector<int> groups_index(per_group.size());
  for (std::size_t g = 0; g < groups_index.size(); ++g) groups_index[g] = static_cast<int>(g);
  write_text(out / "position_error.svg",
             error_plot(run, per_robot, run.group_of, "position error",
                        every == 1 ? "position error of every robot (to its final goal)"
                                   : fmt::format("position error of every {}th robot of {} (to "
                                                 "its final goal)",
                                                 every, n)));
  write_text(out / "group_error.svg", error_plot(run, per_group, groups_index, "sum of errors",
                                                 "sum of position errors per group"));
  written.push_back((out / "position_error.svg").string());
  written.push_back((out / "group_error.svg").string());

  write_text(out / "player.html", player_html(run));
  written.push_back((out / "player.html").string());
  return written;
}

std::string render_trials(const nlohmann::json& summary, const std::string& dir) {
  struct Metric {
    const char* key;
    const char* label;
    double scale;
  };
  const std::vector<Metric> metrics = {{"total_distance", "total distance L", 1},
                                       {"sim_time_s", "makespan [s]", 1},
                                       {"wall_time_s", "compute time [ms]", 1e3}};
  Svg svg(300.0 * static_cast<double>(metrics.size()), 360);
  for (std::size_t m = 0; m < metrics.size(); ++m) {
    double top = 0;
    for (const std::string& method :
         {std::string(to_string(Method::kWhole)), std::string(to_string(Method::kGrouped))}) {
      if (!summary.contains(method) || summary[method][metrics[m].key]["mean"].is_null()) continue;
      top = std::max(top, (summary[method][metrics[m].key]["mean"].get<double>() +
                           summary[method][metrics[m].key]["std"].get<double>()) *
                              metrics[m].scale);
    }
    svg.area(70 + 300.0 * static_cast<double>(m), 40, 200, 260,
             Box{{0, 0}, {2, std::max(top, 1e-9) * 1.1}});
    svg.axes("", metrics[m].label, metrics[m].label);
    int slot = 0;
    for (const std::string& method :
         {std::string(to_string(Method::kWhole)), std::string(to_string(Method::kGrouped))}) {
      const double x = slot + 0.5;
      svg.text(svg.sx(x), 40 + 260 + 16,
               method == to_string(Method::kWhole) ? "without grouping" : "grouping-based", 10);
      if (summary.contains(method) && !summary[method][metrics[m].key]["mean"].is_null()) {
        const double mean =
            summary[method][metrics[m].key]["mean"].get<double>() * metrics[m].scale;
        const double sd = summary[method][metrics[m].key]["std"].get<double>() * metrics[m].scale;
        svg.raw(fmt::format(
            R"(<rect class="bar" x="{:.1f}" y="{:.1f}" width="{:.1f}" height="{:.1f}" fill="{}"/>)",
            svg.sx(x - 0.3), svg.sy(mean), svg.sx(x + 0.3) - svg.sx(x - 0.3),
            svg.sy(0) - svg.sy(mean), slot ? "#1f77b4" : "#bbbbbb"));
        svg.raw(fmt::format(
            R"(<line x1="{0:.1f}" y1="{1:.1f}" x2="{0:.1f}" y2="{2:.1f}" stroke="#000"/>)",
            svg.sx(x), svg.sy(std::max(0.0, mean - sd)), svg.sy(mean + sd)));
        svg.text(svg.sx(x), svg.sy(mean + sd) - 4, fmt::format("{:.4g}", mean), 10);
      }
      ++slot;
    }
  }
  const fs::path path = fs::path(dir) / "trials.svg";
  write_text(path, svg.str());
  return path.string();
}

}  // namespace swarmform
