// The distributed system as a user runs it: separate processes over DDS give exactly what
// `swarmform sim` gives, with either vendor and with both at once; a killed or stopped agent
// is noticed within 3 s and every process ends; bad configuration is exit code 2.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "domains.hpp"
#include "process_helpers.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace swarmform::test;
namespace td = swarmform::test_domain;

namespace {

// The reference: `swarmform sim` of the same scenario and seed.
std::string sim_trajectory(const std::string& scen, const std::string& extra = "") {
  const fs::path dir =
      temp_dir("sim_" + fs::path(scen).stem().string() + (extra.empty() ? "" : "_whole"));
  const Result r = shell(cli() + " sim " + scenario(scen) + " --out " + dir.string() + " " + extra);
  EXPECT_EQ(r.code, 0) << r.output;
  return read(dir / "trajectory.csv");
}

void expect_same_as_sim(const std::string& dds, int domain, const std::string& extra) {
  const fs::path dir = temp_dir("run_" + dds + std::to_string(domain));
  const Result r = shell(cli() + " run " + scenario("zzu.yaml") + " --dds " + dds + " --domain " +
                         std::to_string(domain) + " --out " + dir.string() + " " + extra);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("formed yes"), std::string::npos) << r.output;
  const std::string got = read(dir / "trajectory.csv");
  const std::string want =
      sim_trajectory("zzu.yaml", extra.find("whole") != std::string::npos ? "--method whole" : "");
  ASSERT_FALSE(want.empty());
  EXPECT_TRUE(got == want) << "the distributed trajectory differs from swarmform sim's";
  EXPECT_TRUE(fs::exists(dir / "player.html"));
  EXPECT_EQ(processes_on_domain(domain), 0) << "processes left behind";
  // Loopback loses nothing: one copy of each sample, no twin (docs/dds-notes.md 9c;
  // deploy/test_namespaces.sh checks the twins off loopback). Each robot agent reads every
  // robot's 52-byte state about once a step (the single-cell verdict).
  const auto report = nlohmann::json::parse(read(dir / "report.json"));
  const auto& roles = report["wire"]["roles"];
  EXPECT_LT(roles["coordinator"]["samples_written_per_step"].get<double>(), 1.5);
  const double robots = static_cast<double>(report["robots"].size());
  EXPECT_LT(roles["robot agent"]["bytes_read_per_step"].get<double>() /
                (52 * robots * roles["robot agent"]["processes"].get<double>()),
            1.5);
}

TEST(Distributed, FastDdsRunIsBitIdenticalToSim) {
  expect_same_as_sim("fastdds", td::kRunFast, "--robots-per-agent 8");
}
TEST(Distributed, CycloneDdsRunIsBitIdenticalToSim) {
  expect_same_as_sim("cyclonedds", td::kRunCyclone, "--robots-per-agent 8");
}
TEST(Distributed, MixedVendorsRunIsBitIdenticalToSim) {
  // Group agents of both vendors hosting groups 0-1 and 2.
  expect_same_as_sim("mixed", td::kRunMixed, "--robots-per-agent 4 --groups-per-agent 2");
}
TEST(Distributed, OneProcessPerRobotIsBitIdenticalToSim) {
  // 36 processes, the default layout for ZZU, on the default vendor. (Fast DDS with 36
  // processes on a loaded 2-core machine once lost a robot agent's samples for 2 s: see the
  // known limits in docs/distributed.md.)
  expect_same_as_sim("cyclonedds", td::kRunOnePerRobot, "");
}
TEST(Distributed, WholeMethodIsBitIdenticalToSim) {
  expect_same_as_sim("cyclonedds", td::kWhole, "--robots-per-agent 8 --method whole");
}

// 600 robots: robot agents hear each other by cell (not through the coordinator), each
// hosts robots of one group, and the stall breaking runs; mixed vendors, still bit for bit.
TEST(Distributed, ManyCellsRunIsBitIdenticalToSim) {
  const std::string scen = "tests/uncc600_short.yaml";
  const fs::path dir = temp_dir("run_cells");
  const Result r = shell(cli() + " run " + scenario(scen) + " --dds mixed --domain " +
                         std::to_string(td::kManyCells) + " --out " + dir.string());
  EXPECT_EQ(r.code, 1) << r.output;  // the step limit, by design of the scenario
  EXPECT_NE(r.output.find("step limit 450"), std::string::npos) << r.output;
  const fs::path sim = temp_dir("sim_cells");
  const Result s = shell(cli() + " sim " + scenario(scen) + " --out " + sim.string());
  EXPECT_EQ(s.output.find("(0 stalls)"), std::string::npos) << "the stall breaking must run";
  EXPECT_TRUE(read(dir / "trajectory.csv") == read(sim / "trajectory.csv"))
      << "the distributed trajectory differs from swarmform sim's";
  EXPECT_EQ(processes_on_domain(td::kManyCells), 0) << "processes left behind";
}

// Kills (SIGKILL) or stops (SIGSTOP) one process of a running formation and checks that it is
// noticed within 3 s, named with its role and id, and that everything ends with exit code 1.
void expect_noticed(int domain, const std::string& victim_pattern, int sig,
                    const std::string& lost) {
  const std::string shm_before = shell("ls /dev/shm").output;
  const fs::path dir = temp_dir("fail" + std::to_string(domain));
  Background run("run " + scenario("tests/uncc600_slow.yaml") +
                     " --robots-per-agent 150 --groups-per-agent 2 --dds cyclonedds --domain " +
                     std::to_string(domain) + " --out " + dir.string(),
                 dir);
  const auto start = std::chrono::steady_clock::now();
  while (!run.says("robots at their goals") && std::chrono::steady_clock::now() - start < 60s)
    std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(run.says("robots at their goals")) << read(run.log);
  std::this_thread::sleep_for(1s);  // well into the steps
  const std::string pattern = victim_pattern + ".*--domai[n] " + std::to_string(domain) + " .*" +
                              (victim_pattern == "robot_agent" ? "--agent 2$" : "--group 2-3$");
  ASSERT_EQ(shell("pkill -" + std::to_string(sig) + " -f -- '" + pattern + "'").code, 0)
      << "no such process";
  const auto killed = std::chrono::steady_clock::now();
  while (!run.says(lost) && std::chrono::steady_clock::now() - killed < 10s)
    std::this_thread::sleep_for(20ms);
  const double noticed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  EXPECT_TRUE(run.says(lost)) << read(run.log);
  EXPECT_LE(noticed, 3.0) << "noticed only after " << noticed << " s";
  std::printf("noticed %.2f s after the signal\n", noticed);
  EXPECT_EQ(run.wait_exit(30s), 1) << read(run.log);
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(processes_on_domain(domain), 0) << "processes left behind";
  EXPECT_EQ(shell("ls /dev/shm").output, shm_before) << "shared memory left behind";
}

// Ctrl-C on `swarmform run` ends every process of the run, with exit code 130.
TEST(Distributed, InterruptEndsEveryProcess) {
  const int domain = td::kInterrupt;
  const fs::path dir = temp_dir("interrupt");
  Background run("run " + scenario("tests/uncc600_slow.yaml") +
                     " --robots-per-agent 150 --groups-per-agent 1 --domain " +
                     std::to_string(domain) + " --out " + dir.string(),
                 dir);
  const auto start = std::chrono::steady_clock::now();
  while (!run.says("robots at their goals") && std::chrono::steady_clock::now() - start < 60s)
    std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(run.says("robots at their goals")) << read(run.log);
  ASSERT_GT(processes_on_domain(domain), 8);
  kill(run.pid, SIGINT);
  EXPECT_EQ(run.wait_exit(20s), 130) << read(run.log);
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(processes_on_domain(domain), 0) << "processes left behind";
}

TEST(Distributed, KilledRobotAgentIsNoticedAndEverythingEnds) {
  expect_noticed(td::kKillRobotAgent, "robot_agent", SIGKILL, "robot agent 2 lost");
}
TEST(Distributed, StoppedGroupAgentIsNoticedAndEverythingEnds) {
  // The group agent hosting groups 2 and 3 (its id: 2).
  expect_noticed(td::kStopGroupAgent, "group_agent", SIGSTOP, "group agent 2 lost");
}

TEST(Distributed, ProcessStartedWithAnotherSeedStopsWithExitCode2) {
  const std::string common = " --scenario " + scenario("zzu.yaml") + " --dds cyclonedds --domain " +
                             std::to_string(td::kConfigMismatch) + " --start-timeout 10";
  const fs::path dir = temp_dir("mismatch");
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c",
          ("exec " + bin("coordinator") + common + " --out " + dir.string() + " >/dev/null 2>&1")
              .c_str(),
          nullptr);
    _exit(127);
  }
  const Result r = shell(bin("robot_agent") + common + " --robots 0-31 --seed 2");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("seed 1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("seed 2"), std::string::npos) << r.output;
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_EQ(processes_on_domain(td::kConfigMismatch), 0);
}

TEST(Distributed, BadConfigurationIsExitCode2WithTheField) {
  const std::string zzu = scenario("zzu.yaml");
  struct Case {
    std::string cmd, expect;
  };
  const std::vector<Case> cases = {
      {cli() + " run " + zzu + " --dds opendds", "--dds"},
      {cli() + " run " + zzu + " --domain 300", "domain 300"},
      {cli() + " run " + zzu + " --robots-per-agent 0", "--robots-per-agent"},
      {cli() + " run " + zzu + " --groups-per-agent 0", "--groups-per-agent"},
      {cli() + " run " + zzu + " --groups-per-agent 4", "this run has 3 group(s)"},
      {cli() + " run " + zzu + " --trajectory-every -2", "--trajectory-every"},
      {cli() + " sim " + zzu + " --trajectory-every -1", "--trajectory-every"},
      // 1 + 4 + 120 processes: more participants than a host can run on one domain.
      {cli() + " run " + scenario("uncc600.yaml") + " --robots-per-agent 5 --domain 125",
       "participants"},
      {cli() + " run " + zzu + " --clock sometimes", "--clock"},
      {cli() + " run " + scenario("missing.yaml"), "missing.yaml"},
      {bin("coordinator") + " --scenario " + zzu + " --address 10.0.0.300", "address"},
      {bin("coordinator") + " --scenario " + zzu + " --peers 127.0.0.1,nohost", "peers"},
      {bin("coordinator") + " --scenario " + zzu + " --dds rti", "--dds"},
      {bin("group_agent") + " --scenario " + zzu + " --group 3", "--group"},
      {bin("group_agent") + " --scenario " + zzu + " --group 1-5", "groups 0..2"},
      {bin("robot_agent") + " --scenario " + zzu + " --robots 30-40", "--robots"},
      {bin("robot_agent") + " --scenario " + zzu + " --robots 5,5", "twice"},
      {bin("robot_agent") + " --scenario " + zzu + " --robots x", "--robots"},
      {bin("robot_agent") + " --scenario " + zzu + " --robots 1 --threads 0", "--threads"},
      {bin("robot_agent") + " --scenario " + zzu + " --robots 1 --lost-after 0.1", "--lost-after"},
      {bin("robot_agent") + " --scenario " + zzu + " --robots 1 --twins maybe", "--twins"},
      {bin("group_agent") + " --scenario " + zzu + " --group 1 --twins on --security /tmp",
       "--twins"},
  };
  for (const auto& c : cases) {
    const Result r = shell(c.cmd);
    EXPECT_EQ(r.code, 2) << c.cmd << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.cmd << "\n" << r.output;
  }
}

TEST(Distributed, BadLaunchPlanIsExitCode2WithTheField) {
  const fs::path dir = temp_dir("plans");
  fs::create_directories(dir);
  const std::string head = "scenario: " + scenario("zzu.yaml") + "\nhosts:\n";
  const std::string ok_a = "  - {name: a, address: 10.1.0.1, coordinator: true, groups: 0-2}\n";
  struct Case {
    std::string text, expect;
  };
  const std::vector<Case> cases = {
      {head + ok_a + "  - {name: b, address: 10.1.0.2, robots: 0-31, colour: red}\n",
       "hosts[1].colour"},
      {head + ok_a + "  - {name: b, address: 10.1.0.2, robots: 0-30}\n", "robot 31 runs nowhere"},
      {head + ok_a + "  - {name: b, address: 10.1.0.2, robots: [0-31, 5]}\n",
       "robot 5 is placed twice"},
      {head + ok_a + "  - {name: b, address: 10.1.0.1, robots: 0-31}\n", "hosts[1].address"},
      {head + ok_a + "  - {name: b, address: 10.1.0.256, robots: 0-31}\n", "not an IPv4 address"},
      {head + ok_a + "  - {name: b, address: 10.1.0.2, robots: 0-32}\n", "hosts[1].robots"},
      {head + "  - {name: a, address: 10.1.0.1, groups: 0-2, robots: 0-31}\n", "coordinator"},
      {"scenario: nothere.yaml\nhosts: []\n", "nothere.yaml"},
      {head + ok_a + "  - {name: b, address: 10.1.0.2, robots: 0-31, robots_per_agent: 0}\n",
       "robots_per_agent"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const fs::path plan = dir / ("plan" + std::to_string(i) + ".yaml");
    std::ofstream(plan) << cases[i].text;
    const Result r = shell(cli() + " launch " + plan.string());
    EXPECT_EQ(r.code, 2) << cases[i].text << r.output;
    EXPECT_NE(r.output.find(cases[i].expect), std::string::npos) << cases[i].text << r.output;
    EXPECT_NE(r.output.find(plan.string()), std::string::npos)
        << "the message names the file: " << r.output;
  }
}

}  // namespace
