// `swarmform run`: the distributed system on this host, every role its own process.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

namespace swarmform::cli {

struct RunOptions {
  std::string scenario;
  std::optional<std::uint64_t> seed;
  std::string method = "grouped";
  std::string dds = "fastdds";  // fastdds, cyclonedds or mixed
  std::optional<int> robots_per_agent;
  std::string clock = "lockstep";
  int domain = 0;
  std::string out;
  bool verbose = false;
};

void add_run_options(CLI::App* cmd, RunOptions& o);
int run_distributed(const RunOptions& o);

}  // namespace swarmform::cli
