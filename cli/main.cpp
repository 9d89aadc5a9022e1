// The `swarmform` front end: thin commands over the core library.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <optional>

#include "swarmform/error.hpp"
#include "swarmform/planner.hpp"
#include "swarmform/scenario.hpp"

namespace fs = std::filesystem;
using namespace swarmform;

namespace {

struct CommonOptions {
  std::string scenario;
  std::optional<std::uint64_t> seed;
  std::string method = "grouped";
  std::string out;
};

void add_common(CLI::App* cmd, CommonOptions& o) {
  cmd->add_option("scenario", o.scenario, "scenario file (YAML)")->required();
  cmd->add_option("--seed", o.seed, "seed of the random starts (overrides the scenario's)");
  cmd->add_option("--method", o.method, "grouped (the paper's method) or whole (the baseline)")
      ->check(CLI::IsMember({"grouped", "whole"}));
  cmd->add_option("--out", o.out, "output folder (default ./out/<scenario name>)");
}

fs::path out_dir(const CommonOptions& o, const Scenario& s) {
  fs::path dir = o.out.empty() ? fs::path("out") / s.name : fs::path(o.out);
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

int run_plan(const CommonOptions& o) {
  const Scenario s = load_scenario(o.scenario);
  const std::uint64_t seed = o.seed.value_or(s.robots.seed);
  const Method method = o.method == "whole" ? Method::kWhole : Method::kGrouped;
  const Plan plan = make_plan(s, seed, method);
  const fs::path dir = out_dir(o, s);
  write_json(dir / "plan.json", to_json(plan));

  fmt::print("{}: {} robots, {} pattern(s), method {}, seed {}\n", s.name, s.robots.count,
             s.patterns.size(), to_string(method), seed);
  for (const auto& g : plan.groups) {
    const std::string label = g.pattern >= 0 ? s.patterns[static_cast<std::size_t>(g.pattern)].label : "all";
    fmt::print("  group {} -> {:<8} {:>4} robots  alpha {:8.4f}  offset ({:8.3f}, {:8.3f})  cost {:10.3f}{}\n",
               g.id, label, g.robots.size(), g.alpha, g.offset.x(), g.offset.y(), g.cost,
               g.proven_optimal ? "" : "  (node limit: not proven optimal)");
  }
  fmt::print("  layout {}, total cost {:.3f}; grouping {:.3f} ms, patterns {:.3f} ms\n",
             to_string(plan.layout), plan.total_cost(), plan.grouping_time_s * 1e3,
             plan.pattern_time_s * 1e3);
  fmt::print("  wrote {}\n", (dir / "plan.json").string());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarmform: a swarm of disk robots forms several patterns at once"};
  app.require_subcommand(1);
  CommonOptions plan_opts;
  auto* plan = app.add_subcommand("plan", "grouping and optimal patterns only; writes plan.json");
  add_common(plan, plan_opts);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (*plan) return run_plan(plan_opts);
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const InfeasibleError& e) {
    fmt::print(stderr, "error: {}: {}\n", plan_opts.scenario, e.what());
    return 2;
  }
  return 2;
}
