// The `swarmform` front end: thin commands over the core library.
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <thread>
#include <vector>

#include "run.hpp"
#include "swarmform/error.hpp"
#include "swarmform/launch/layout.hpp"
#include "swarmform/node/options.hpp"
#include "swarmform/node/process.hpp"
#include "swarmform/output.hpp"
#include "swarmform/planner.hpp"
#include "swarmform/render.hpp"
#include "swarmform/run_spec.hpp"
#include "swarmform/scenario.hpp"
#include "swarmform/sim.hpp"
#include "swarmform/trials.hpp"

namespace fs = std::filesystem;
using namespace swarmform;

namespace {

struct CommonOptions {
  std::string scenario;
  std::optional<std::uint64_t> seed;
  Method method = Method::kGrouped;
  std::string out;
  int trajectory_every = 0;        // sim only; 0: by size
  std::optional<int> robot_hosts;  // plan only
};

void add_common(CLI::App* cmd, CommonOptions& o) {
  cmd->add_option("scenario", o.scenario, "scenario file (YAML)")->required();
  cmd->add_option("--seed", o.seed, "seed of the random starts (overrides the scenario's)");
  node::add_enum_option(*cmd, "--method", o.method,
                        "grouped: the paper's method; whole: the baseline");
  cmd->add_option("--out", o.out, "output folder (default ./out/<scenario name>)");
}

int run_plan(const CommonOptions& o) {
  const Scenario s = load_scenario(o.scenario);
  const std::uint64_t seed = o.seed.value_or(s.robots.seed);
  const Method method = o.method;
  const int groups = group_count(s, method);
  // Refused before the planning, which takes seconds at scale.
  if (o.robot_hosts && (*o.robot_hosts < 1 || *o.robot_hosts > groups))
    throw InputError("command line", "--robot-hosts",
                     fmt::format("{} robot hosts for {} group(s): each host takes whole groups, "
                                 "so give between 1 and {}",
                                 *o.robot_hosts, groups, groups));
  const Plan plan = make_plan(s, seed, method);
  nlohmann::json out = to_json(plan);
  std::vector<std::vector<int>> hosts;
  if (o.robot_hosts) {
    hosts = launch::robot_host_layout(plan.starts, plan.group_of_robot(), *o.robot_hosts);
    out["robot_hosts"] = hosts;
  }
  const fs::path dir = out_dir(o.out, s.name);
  write_json(dir / "plan.json", out);

  fmt::print("{}: {} robots, {} pattern(s), method {}, seed {}\n", s.name, s.robots.count,
             s.patterns.size(), to_string(method), seed);
  for (const auto& g : plan.groups) {
    const std::string label =
        g.pattern >= 0 ? s.patterns[static_cast<std::size_t>(g.pattern)].label : "all";
    fmt::print(
        "  group {} -> {:<8} {:>4} robots  alpha {:8.4f}  offset ({:8.3f}, {:8.3f})  cost "
        "{:10.3f}{}\n",
        g.id, label, g.robots.size(), g.alpha, g.offset.x(), g.offset.y(), g.cost,
        g.proven_optimal ? "" : "  (a limit was reached: not proven optimal)");
  }
  fmt::print("  layout {}, total cost {:.3f}; grouping {:.3f} ms, patterns {:.3f} ms\n",
             to_string(plan.layout), plan.total_cost(), plan.grouping_time_s * 1e3,
             plan.pattern_time_s * 1e3);
  if (plan.gap() > 0)
    fmt::print(
        "  not proven optimal: gap {:.2f} % (lower bound {:.3f}; {} letters competed for room{})\n",
        100 * plan.gap(), plan.lower_bound, plan.largest_component,
        plan.greedy_cost > 0 ? fmt::format(", greedy placement {:.3f}", plan.greedy_cost) : "");
  for (std::size_t h = 0; h < hosts.size(); ++h)
    fmt::print("  robot host {}: {} robots (plan.json robot_hosts[{}])\n", h, hosts[h].size(), h);
  fmt::print("  wrote {}\n", (dir / "plan.json").string());
  return kExitDone;
}

struct TrialsOptions {
  std::string scenario;
  std::optional<std::uint64_t> seed;
  int trials = 30;
  int threads = 0;
  std::string out;
};

void add_trials_options(CLI::App* cmd, TrialsOptions& o) {
  cmd->add_option("scenario", o.scenario, "scenario file (YAML)")->required();
  cmd->add_option("--trials", o.trials, "number of seeds")
      ->required()
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--seed", o.seed, "first seed (default: the scenario's)");
  cmd->add_option("--threads", o.threads, "trials run at once (default: one per core)")
      ->check(CLI::Range(0, 256));
  cmd->add_option("--out", o.out, "output folder (default ./out/<scenario name>-trials)");
}

int run_trials(const TrialsOptions& o) {
  const Scenario s = load_scenario(o.scenario);
  const std::uint64_t first = o.seed.value_or(s.robots.seed);
  const fs::path dir = out_dir(o.out, s.name + "-trials");
  const bool tty = isatty(STDERR_FILENO);
  const int threads = o.threads > 0
                          ? o.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const auto records = swarmform::run_trials(
      s, first, o.trials, {Method::kGrouped, Method::kWhole}, threads, [&](int done, int total) {
        if (!tty) return;
        const int width = 40, filled = width * done / total;
        fmt::print(stderr, "\r  [{:<{}}] {}/{} runs", std::string(filled, '#'), width, done, total);
      });
  if (tty) fmt::print(stderr, "\r{:70}\r", "");
  const nlohmann::json summary = trials_summary(records);
  write_json(dir / "summary.json", summary);
  write_trials_csv((dir / "trials.csv").string(), records);
  render_trials(summary, dir.string());

  const std::string whole(to_string(Method::kWhole)), grouped(to_string(Method::kGrouped));
  fmt::print("{}: {} trials (seeds {}..{}), {} robots\n", s.name, o.trials, first,
             first + o.trials - 1, s.robots.count);
  fmt::print("  {:<28} {:>22} {:>22}\n", "", "without grouping", "grouping-based");
  auto row = [&](const char* label, const char* key, double scale) {
    auto cell = [&](const char* m) -> std::string {
      if (!summary.contains(m) || summary[m][key]["mean"].is_null()) return "-";
      return fmt::format("{:.3f} +- {:.3f}", summary[m][key]["mean"].get<double>() * scale,
                         summary[m][key]["std"].get<double>() * scale);
    };
    fmt::print("  {:<28} {:>22} {:>22}\n", label, cell(whole.c_str()), cell(grouped.c_str()));
  };
  row("compute time [ms]", "wall_time_s", 1e3);
  row("makespan [s]", "sim_time_s", 1);
  row("total distance L", "total_distance", 1);
  row("path efficiency", "path_efficiency", 1);
  fmt::print("  {:<28} {:>22} {:>22}\n", "formed",
             fmt::format("{}/{}", summary[whole]["formed"].get<int>(), o.trials),
             fmt::format("{}/{}", summary[grouped]["formed"].get<int>(), o.trials));
  fmt::print("  {:<28} {:>22} {:>22}\n", "violations", summary[whole]["violations"].get<int>(),
             summary[grouped]["violations"].get<int>());
  fmt::print("  wrote {} and {}\n", (dir / "summary.json").string(), (dir / "trials.csv").string());
  const bool all = summary[whole]["formed"] == o.trials && summary[grouped]["formed"] == o.trials &&
                   summary[whole]["violations"] == 0 && summary[grouped]["violations"] == 0;
  return all ? kExitDone : kExitNotFormed;
}

int run_render(const std::string& dir, bool png) {
  std::vector<std::string> files;
  if (fs::exists(fs::path(dir) / "report.json")) {
    files = render_run(read_run(dir), dir);
  }
  if (fs::exists(fs::path(dir) / "summary.json")) {
    std::ifstream f(fs::path(dir) / "summary.json");
    nlohmann::json summary;
    try {
      summary = nlohmann::json::parse(f);
    } catch (const std::exception& e) {
      throw InputError((fs::path(dir) / "summary.json").string(), "",
                       std::string("not valid JSON: ") + e.what());
    }
    files.push_back(render_trials(summary, dir));
  }
  if (files.empty())
    throw InputError(dir, "OUT_DIR",
                     "holds neither report.json (from sim or run) nor summary.json (from trials)");
  if (png) {
    if (std::system("command -v rsvg-convert >/dev/null 2>&1") != 0)
      throw InputError("rsvg-convert", "--png", "not found: install Debian's librsvg2-bin");
    for (const auto& file : std::vector<std::string>(files)) {
      if (fs::path(file).extension() != ".svg") continue;
      const std::string png_file = fs::path(file).replace_extension(".png").string();
      const std::string cmd = "rsvg-convert -b white -o '" + png_file + "' '" + file + "'";
      if (std::system(cmd.c_str()) != 0) throw InputError(file, "--png", "rsvg-convert failed");
      files.push_back(png_file);
    }
  }
  for (const auto& f : files) fmt::print("  wrote {}\n", f);
  return kExitDone;
}

int run_sim(const CommonOptions& o) {
  const Scenario s = load_scenario(o.scenario);
  const std::uint64_t seed = o.seed.value_or(s.robots.seed);
  const Method method = o.method;
  const auto t0 = std::chrono::steady_clock::now();
  const Plan plan = make_plan(s, seed, method);
  const fs::path dir = out_dir(o.out, s.name);
  SimOptions options;
  options.trajectory.every = cli::checked_trajectory_every(o.trajectory_every);
  const bool tty = isatty(STDERR_FILENO);
  if (tty) {
    options.progress = [&](int step, int at_goal) {
      fmt::print(stderr, "\r  step {:>6}  {:>5}/{} robots at their goals", step, at_goal,
                 s.robots.count);
    };
  }
  const SimResult r = simulate(s, plan, options);
  if (tty) fmt::print(stderr, "\r{:60}\r", "");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_run(dir, s, plan, r, seed, wall,
            {{"steps_per_s", r.wall_time_s > 0 ? r.steps / r.wall_time_s : 0.0}});
  if (auto why = contact_failure(s, r); !why.empty()) {
    fmt::print(stderr, "sim: {}\n", why);
    return kExitNotFormed;
  }
  return r.formed ? kExitDone : kExitNotFormed;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarmform: a swarm of disk robots forms several patterns at once", "swarmform"};
  app.require_subcommand(1);
  CommonOptions plan_opts;
  auto* plan = app.add_subcommand("plan", "grouping and optimal patterns only; writes plan.json");
  add_common(plan, plan_opts);
  plan->add_option("--robot-hosts", plan_opts.robot_hosts,
                   "also deal the robots out to N robot hosts for a launch plan: whole groups "
                   "that lie together, in plan.json robot_hosts");
  CommonOptions sim_opts;
  auto* sim = app.add_subcommand(
      "sim", "the whole method in one process; writes report.json, trajectory.csv");
  add_common(sim, sim_opts);
  cli::add_trajectory_option(sim, sim_opts.trajectory_every);
  TrialsOptions trials_opts;
  auto* trials = app.add_subcommand("trials", "Monte Carlo over seeds, both methods side by side");
  add_trials_options(trials, trials_opts);
  cli::RunOptions run_opts;
  auto* run = app.add_subcommand(
      "run", "the distributed system over DDS on this host: one process per role");
  cli::add_run_options(run, run_opts);
  cli::LaunchOptions launch_opts;
  auto* launch =
      app.add_subcommand("launch", "the processes of a launch plan (deploy/), on one host or all");
  cli::add_launch_options(launch, launch_opts);
  cli::KeysOptions keys_opts;
  auto* keys = app.add_subcommand(
      "keys", "a DDS-Security key set (CA, governance, an identity per process) for a plan or run");
  cli::add_keys_options(keys, keys_opts);
  node::WatchArgs watch_opts;
  auto* watch = app.add_subcommand(
      "watch", "a live view of a run in the browser: reads the run's domain, serves 127.0.0.1");
  node::add_watch_options(*watch, watch_opts);
  std::string render_dir;
  bool render_png = false;
  auto* render =
      app.add_subcommand("render", "redraw the pictures and the player of an output folder");
  render->add_option("out_dir", render_dir, "an output folder of sim, run or trials")->required();
  render->add_flag("--png", render_png, "also export every SVG as PNG (needs rsvg-convert)");
  node::use_huge_pages_for_heap();
  return node::guarded_main(app, argc, argv, [&] {
    if (*plan) return run_plan(plan_opts);
    if (*sim) return run_sim(sim_opts);
    if (*trials) return run_trials(trials_opts);
    if (*run) return cli::run_distributed(run_opts);
    if (*launch) return cli::run_launch_plan(launch_opts);
    if (*render) return run_render(render_dir, render_png);
    if (*keys) return cli::make_keys(keys_opts);
    if (*watch) return cli::exec_watcher(watch_opts);
    return kExitBadInput;
  });
}
