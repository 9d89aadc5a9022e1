// The output folder of a run, the same whether `swarmform sim` or the coordinator of a
// distributed run wrote it: report.json, trajectory.csv, the pictures and the player.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "swarmform/planner.hpp"
#include "swarmform/sim.hpp"

namespace swarmform {

// The --out folder, or ./out/<default_name>; created if missing (InputError if it cannot be).
std::filesystem::path out_dir(const std::string& out, const std::string& default_name);
void write_json(const std::filesystem::path& path, const nlohmann::json& j);

// The parts of writing a run's folder: report.json (with the `extra` fields), the pictures and
// player (drawn from report.json and, if given, the trajectory in memory, else
// trajectory.csv), and the summary lines.
void write_report(const std::filesystem::path& dir, const Scenario& s, const Plan& plan,
                  const SimResult& r, double wall_time_s, const nlohmann::json& extra);
void draw_run(const std::filesystem::path& dir, const SimResult* trajectory = nullptr);
void print_run_summary(const std::filesystem::path& dir, const Scenario& s, const Plan& plan,
                       const SimResult& r, std::uint64_t seed, double wall_time_s);

// All of them, as `swarmform sim` and the coordinator of `swarmform run` do: trajectory.csv is
// written on a thread of its own while the pictures are drawn from memory.
void write_run(const std::filesystem::path& dir, const Scenario& s, const Plan& plan,
               const SimResult& r, std::uint64_t seed, double wall_time_s,
               const nlohmann::json& extra = nlohmann::json::object());

}  // namespace swarmform
