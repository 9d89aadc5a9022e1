#include "swarmform/output.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <future>

#include "swarmform/error.hpp"
#include "swarmform/render.hpp"

namespace swarmform {

namespace fs = std::filesystem;

fs::path out_dir(const std::string& out, const std::string& default_name) {
  fs::path dir = out.empty() ? fs::path("out") / default_name : fs::path(out);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir.string(), "--out", "cannot create the folder: " + ec.message());
  return dir;
}

void write_json(const fs::path& path, const nlohmann::json& j) {
  std::ofstream f(path);
  f << j.dump(1) << "\n";
  if (!f) throw InputError(path.string(), "--out", "cannot write the file");
}

void write_report(const fs::path& dir, const Scenario& s, const Plan& plan, const SimResult& r,
                  double wall_time_s, const nlohmann::json& extra) {
  nlohmann::json report = report_json(s, plan, r);
  report["wall_time_s"] = wall_time_s;
  report["trajectory_every"] = r.trajectory_every;
  report["trajectory_frames"] = r.trajectory.size();
  for (const auto& [key, value] : extra.items()) report[key] = value;
  write_json(dir / "report.json", report);
}

void draw_run(const fs::path& dir, const SimResult* trajectory) {
  render_run(read_run(dir.string(), trajectory), dir.string());
}

void print_run_summary(const fs::path& dir, const Scenario& s, const Plan& plan, const SimResult& r,
                       std::uint64_t seed, double wall_time_s) {
  fmt::print("{}: {} robots, {} group(s), method {}, seed {}\n", s.name, s.robots.count,
             plan.groups.size(), to_string(plan.method), seed);
  fmt::print("  formed {}  steps {}  makespan {:.2f} s  total distance {:.2f}\n",
             r.formed ? "yes" : "NO", r.steps, r.sim_time_s, r.total_distance);
  fmt::print(
      "  min robot distance {:.4f} (2r = {:.4f}; {} contacts)  min obstacle clearance {} ({} "
      "inside)  wall {:.1f} ms\n",
      r.min_robot_distance, 2 * s.robots.radius, r.contacts,
      std::isfinite(r.min_obstacle_clearance) ? fmt::format("{:.4f}", r.min_obstacle_clearance)
                                              : "-",
      r.penetrations, wall_time_s * 1e3);
  fmt::print("  wrote {}, {}{} and pictures\n", (dir / "report.json").string(),
             (dir / "trajectory.csv").string(),
             r.trajectory_every > 1 ? fmt::format(" (every {} steps, {} frames)",
                                                  r.trajectory_every, r.trajectory.size())
                                    : "");
  fmt::print("  player: {}\n", fs::absolute(dir / "player.html").string());
  if (!r.formed) fmt::print(stderr, "not formed: {}\n", r.reason);
}

void write_run(const fs::path& dir, const Scenario& s, const Plan& plan, const SimResult& r,
               std::uint64_t seed, double wall_time_s, const nlohmann::json& extra) {
  write_report(dir, s, plan, r, wall_time_s, extra);
  auto csv = std::async(std::launch::async, [&] {
    write_trajectory_csv((dir / "trajectory.csv").string(), r, s.controller.dt);
  });
  draw_run(dir, &r);
  csv.get();  // rethrows a write error
  print_run_summary(dir, s, plan, r, seed, wall_time_s);
}

}  // namespace swarmform
