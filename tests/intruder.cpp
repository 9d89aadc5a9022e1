// A participant that should not be there (tests/test_security.cpp): it joins a run's domain
// with no credentials, or with an identity of its own that has a robot agent's permissions,
// tries to read every group's states and to stop the run and command its robots (on each
// group's topic and on each group agent's to each robot agent) until SIGTERM,
// and says in JSON what it read and what DDS refused it.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "swarmform/transport/dds_bus.hpp"
#include "swarmform/transport/keystore.hpp"

using namespace swarmform;

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_term(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarmform test intruder", "intruder"};
  std::string dds = "cyclonedds", enroll, security, report;
  bool read_only = false;
  int domain = 0, groups = 3, cells = 64, agents = 8;
  double seconds = 120;
  app.add_option("--dds", dds);
  app.add_option("--domain", domain);
  app.add_option("--groups", groups);
  app.add_option("--cells", cells);
  app.add_option("--agents", agents, "robot agents 0 to this - 1: it commands each directly too");
  app.add_option("--seconds", seconds, "at most this long; SIGTERM ends it earlier (and reports)");
  app.add_option("--enroll", enroll,
                 "make itself an identity with a robot agent's permissions in this key set (with "
                 "the set's CA key), and end");
  app.add_option("--security", security, "join with its identity in this key set");
  app.add_option("--report", report, "write the JSON report here (stdout has DDS's logs)");
  app.add_flag("--read-only", read_only, "only read (the control run of the tests)");
  CLI11_PARSE(app, argc, argv);
  try {
    transport::BusOptions o;
    o.vendor = dds == "fastdds" ? Vendor::kFastDds : Vendor::kCycloneDds;
    o.domain = domain;
    o.name = "intruder";
    o.skip_denied = true;  // role: none, every topic it is let have
    if (!enroll.empty()) {
      transport::KeystoreOptions ko;
      ko.domain = domain;
      transport::make_keystore(enroll, {{"intruder", agents::Role::kRobotAgent, {}}}, ko);
      return 0;
    }
    if (!security.empty()) o.security = {security, "intruder"};
    auto bus = transport::open_bus(o);
    for (int g = 0; g < groups; ++g) bus->follow_group(g);
    std::vector<int> all_cells(static_cast<std::size_t>(cells));
    for (int c = 0; c < cells; ++c) all_cells[static_cast<std::size_t>(c)] = c;
    bus->publish(agents::Interest{all_cells});
    int states = 0, messages = 0, refused = 0;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    std::signal(SIGTERM, on_term);
    for (int step = 1; !g_stop && std::chrono::steady_clock::now() < end; ++step) {
      auto attempt = [&](const agents::Message& m) {
        try {
          bus->publish(m);
        } catch (const std::exception&) {
          ++refused;
        }
      };
      if (!read_only) {
        attempt(agents::Control{step, true, false, "stopped by an intruder"});
        for (int g = 0; g < groups; ++g) {
          attempt(agents::Command{step, g, std::vector<int>(64, 0), g, -1, {}});
          for (int a = 0; a < agents && step <= 5; ++a)  // as group agent g to robot agent a
            attempt(agents::Command{step, g, std::vector<int>(8, 0), g, a, {g}});
        }
      }
      for (const auto& m : bus->receive()) {
        ++messages;
        states += std::holds_alternative<agents::States>(m);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    nlohmann::json j{{"messages_read", messages},
                     {"states_read", states},
                     {"writes_refused", refused},
                     {"denied", bus->denied()}};
    std::ofstream(report) << j.dump() << "\n";
    std::fflush(stdout);
    std::_Exit(0);  // no DDS teardown (node/process.hpp exit_now)
  } catch (const std::exception& e) {
    fmt::print(stderr, "intruder: {}\n", e.what());
    return 1;
  }
}
