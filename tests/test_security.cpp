// DDS-Security: key sets the openssl command accepts, bad files refused naming them, secure runs
// of each vendor identical to sim with intruders on the domain, and no scenario text on the
// wire.
#include <fnmatch.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "domains.hpp"
#include "process_helpers.hpp"
#include "swarmform/error.hpp"
#include "swarmform/transport/keystore.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace swarmform;
using namespace swarmform::test;
namespace td = swarmform::test_domain;
using agents::Role;
using transport::check_identity;
using transport::identity_files;
using transport::IdentitySpec;

namespace {

const std::vector<IdentitySpec> kIds = {{"coordinator", Role::kCoordinator, {}},
                                        {"group_agent_0", Role::kGroupAgent, {0, 1}},
                                        {"robot_agent_0", Role::kRobotAgent, {}}};

fs::path key_set(const std::string& name, int domain = 7,
                 const std::vector<IdentitySpec>& ids = kIds) {
  const fs::path dir = temp_dir("keys_" + name);
  transport::KeystoreOptions o;
  o.domain = domain;
  transport::make_keystore(dir.string(), ids, o);
  return dir;
}

// The file an InputError names, or "" if `f` throws none.
template <class F>
std::string refused_file(F&& f, std::string* problem = nullptr) {
  try {
    f();
  } catch (const InputError& e) {
    if (problem) *problem = e.problem();
    return e.file();
  }
  return "";
}

std::string intruder() { return SWARMFORM_INTRUDER; }

}  // namespace

TEST(Keystore, IdentitiesAndDocumentsPassTheOpensslCommand) {
  const fs::path d = key_set("openssl");
  for (const char* name : {"coordinator", "group_agent_0", "robot_agent_0"})
    for (const char* vendor : {"cyclonedds", "fastdds"}) {
      const std::string cert = (d / name / (std::string(vendor) + ".cert.pem")).string();
      const Result v = shell("openssl verify -CAfile " + (d / "ca.cert.pem").string() + " " + cert);
      EXPECT_EQ(v.code, 0) << v.output;
      // The key is the certificate's.
      const Result k = shell("bash -c 'diff <(openssl pkey -in " + (d / name / "key.pem").string() +
                             " -pubout) <(openssl x509 -in " + cert + " -pubkey -noout)'");
      EXPECT_EQ(k.code, 0) << k.output;
    }
  for (const std::string doc : {"governance.p7s", "coordinator/permissions.p7s",
                                "group_agent_0/permissions.p7s", "robot_agent_0/permissions.p7s"}) {
    // -text: the text/plain part both vendors verify with PKCS7_TEXT.
    const Result r = shell("openssl smime -verify -text -in " + (d / doc).string() + " -CAfile " +
                           (d / "ca.cert.pem").string() + " -out /dev/null");
    EXPECT_EQ(r.code, 0) << doc << ": " << r.output;
    EXPECT_NE(r.output.find("Verification successful"), std::string::npos) << r.output;
  }
  for (Vendor v : {Vendor::kCycloneDds, Vendor::kFastDds})
    for (const auto& id : kIds) EXPECT_NO_THROW(check_identity(identity_files(d, id.name, v), 7));
}

TEST(Keystore, PermissionsGrantOnlyTheRolesTopics) {
  const fs::path d = key_set("grants");
  auto section = [&](const std::string& name, const std::string& tag) {
    const std::string xml = read(d / name / "permissions.xml");
    const auto a = xml.find("<" + tag + ">"), b = xml.find("</" + tag + ">");
    return xml.substr(a, b - a);
  };
  const std::string group_pub = section("group_agent_0", "publish");
  EXPECT_NE(group_pub.find("<topic>swarmform_command_0</topic>"), std::string::npos);
  EXPECT_NE(group_pub.find("<topic>swarmform_command_1</topic>"), std::string::npos);
  EXPECT_EQ(group_pub.find("swarmform_command_2"), std::string::npos) << group_pub;
  // Its commands to robot agents: the topics named by its id (its first group) only.
  EXPECT_NE(group_pub.find("<topic>swarmform_command_0_*</topic>"), std::string::npos);
  EXPECT_EQ(group_pub.find("swarmform_command_1_"), std::string::npos) << group_pub;
  EXPECT_EQ(group_pub.find("swarmform_control"), std::string::npos);
  const std::string robot_pub = section("robot_agent_0", "publish");
  for (const char* t : {"swarmform_control", "swarmform_config", "swarmform_grouping",
                        "swarmform_command", "swarmform_verdict"})
    EXPECT_EQ(robot_pub.find(t), std::string::npos) << t << " in " << robot_pub;
  EXPECT_EQ(section("robot_agent_0", "subscribe").find("swarmform_states_"), std::string::npos);
  const std::string coord_pub = section("coordinator", "publish");
  EXPECT_NE(coord_pub.find("<topic>swarmform_control</topic>"), std::string::npos);
  EXPECT_EQ(coord_pub.find("swarmform_command"), std::string::npos);
  EXPECT_EQ(coord_pub.find("swarmform_states"), std::string::npos);
}

TEST(Keystore, PayloadsAreEncryptedTwiceOnTheTopicsARobotAgentMayNotRead) {
  // Every RTPS message is encrypted; a payload again with its writer's key where a robot
  // agent's key could not read it anyway: the group agents' and the coordinator's inputs.
  const std::string xml = read(key_set("governance") / "governance.xml");
  EXPECT_NE(xml.find("<rtps_protection_kind>ENCRYPT</rtps_protection_kind>"), std::string::npos);
  EXPECT_NE(xml.find("<discovery_protection_kind>ENCRYPT</discovery_protection_kind>"),
            std::string::npos);
  std::vector<std::pair<std::string, std::string>> rules;  // expression, data protection
  for (std::size_t at = 0; (at = xml.find("<topic_rule>", at)) != std::string::npos; ++at) {
    auto inner = [&](const std::string& tag) {
      const auto a = xml.find("<" + tag + ">", at) + tag.size() + 2;
      return xml.substr(a, xml.find("</" + tag + ">", a) - a);
    };
    rules.emplace_back(inner("topic_expression"), inner("data_protection_kind"));
  }
  auto protection = [&](const std::string& topic) {  // the first rule that matches
    for (const auto& [expression, data] : rules)
      if (::fnmatch(expression.c_str(), topic.c_str(), 0) == 0) return data;
    return std::string("no rule");
  };
  for (const char* t : {"swarmform_states_3", "swarmform_states", "swarmform_hello",
                        "swarmform_plan", "swarmform_heartbeat", "some_other_topic"})
    EXPECT_EQ(protection(t), "ENCRYPT") << t;
  for (const char* t :
       {"swarmform_command_2", "swarmform_command_0_5", "swarmform_cell_12", "swarmform_verdict",
        "swarmform_config", "swarmform_grouping", "swarmform_control", "swarmform_pulse"})
    EXPECT_EQ(protection(t), "NONE") << t;
}

TEST(Keystore, CycloneCertificatesHaveTheSmallerGuidPrefix) {
  // In every mixed pair Cyclone DDS must begin the handshake: the smaller GUID does.
  const fs::path d = key_set("prefix", 7,
                             {{"a", Role::kRobotAgent, {}},
                              {"b", Role::kRobotAgent, {}},
                              {"c", Role::kRobotAgent, {}},
                              {"d", Role::kRobotAgent, {}}});
  for (const char* name : {"a", "b", "c", "d"}) {
    const auto cyc = transport::guid_prefix_of((d / name / "cyclonedds.cert.pem").string());
    const auto fast = transport::guid_prefix_of((d / name / "fastdds.cert.pem").string());
    EXPECT_GE(cyc[0], 0x80);
    EXPECT_LT(cyc[0], 0xc0);
    EXPECT_GE(fast[0], 0xc0);
  }
}

TEST(Keystore, BadFilesAreInputErrorsNamingTheFile) {
  const fs::path d = key_set("bad", 7);
  const auto files = identity_files(d, "robot_agent_0", Vendor::kFastDds);
  std::string problem;

  // A missing key.
  const fs::path moved = d / "key.moved";
  fs::rename(files.key, moved);
  EXPECT_EQ(refused_file([&] { check_identity(files, 7); }, &problem), files.key);
  EXPECT_NE(problem.find("cannot read"), std::string::npos) << problem;
  fs::rename(moved, files.key);

  // Permissions for another domain (the same CA and subject: only the domain differs).
  const fs::path other = key_set("bad_other_domain", 8);
  fs::remove_all(other);
  fs::copy(d, other, fs::copy_options::recursive);
  transport::KeystoreOptions o8;
  o8.domain = 8;
  transport::make_keystore(other.string(), {{"robot_agent_0", Role::kRobotAgent, {}}}, o8);
  const auto other_files = identity_files(other, "robot_agent_0", Vendor::kFastDds);
  fs::copy_file(files.permissions, other_files.permissions, fs::copy_options::overwrite_existing);
  EXPECT_EQ(refused_file([&] { check_identity(other_files, 8); }, &problem),
            other_files.permissions);
  EXPECT_NE(problem.find("domain 8"), std::string::npos) << problem;
  // And a governance for another domain.
  EXPECT_EQ(refused_file([&] { check_identity(files, 9); }), files.governance);

  // An expired certificate.
  const fs::path expired = key_set("bad_expired", 7);
  transport::KeystoreOptions old;
  old.domain = 7;
  old.not_before = std::chrono::system_clock::now() - std::chrono::hours(48);
  old.not_after = std::chrono::system_clock::now() - std::chrono::hours(24);
  transport::make_keystore(expired.string(), {{"robot_agent_0", Role::kRobotAgent, {}}}, old);
  const auto expired_files = identity_files(expired, "robot_agent_0", Vendor::kCycloneDds);
  EXPECT_EQ(refused_file([&] { check_identity(expired_files, 7); }, &problem), expired_files.cert);
  EXPECT_NE(problem.find("expired"), std::string::npos) << problem;

  // A certificate of another CA, a key of another identity, a signature of another CA.
  const fs::path rogue = key_set("bad_rogue", 7);
  const auto rogue_files = identity_files(rogue, "robot_agent_0", Vendor::kFastDds);
  auto with = [&](const std::string& field, const std::string& from) {
    auto f = files;
    if (field == "cert") f.cert = from;
    if (field == "key") f.key = from;
    if (field == "permissions") f.permissions = from;
    return f;
  };
  EXPECT_EQ(refused_file([&] { check_identity(with("cert", rogue_files.cert), 7); }),
            rogue_files.cert);
  EXPECT_EQ(refused_file([&] { check_identity(with("key", rogue_files.key), 7); }),
            rogue_files.key);
  EXPECT_EQ(refused_file([&] { check_identity(with("permissions", rogue_files.permissions), 7); }),
            rogue_files.permissions);
  // Another identity's permissions (signed by the right CA): they grant nothing to this one.
  const auto coordinator = identity_files(d, "coordinator", Vendor::kFastDds);
  EXPECT_EQ(refused_file([&] { check_identity(with("permissions", coordinator.permissions), 7); },
                         &problem),
            coordinator.permissions);
  EXPECT_NE(problem.find("grants nothing"), std::string::npos) << problem;
}

TEST(Keystore, PermissionsAreReadPerGrantAndPerTopic) {
  const fs::path d = key_set("per_grant", 7);
  const auto group = identity_files(d, "group_agent_0", Vendor::kCycloneDds);
  std::string problem;
  // The key set's group agent 0 hosts groups 0 and 1: it may publish their commands only.
  EXPECT_NO_THROW(check_identity(group, 7, {"swarmform_command_0", "swarmform_command_1"}));
  EXPECT_EQ(refused_file([&] { check_identity(group, 7, {"swarmform_command_2"}); }, &problem),
            group.permissions);
  EXPECT_NE(problem.find("swarmform_command_2"), std::string::npos) << problem;
  // The robot agent's patterns are matched as patterns.
  const auto robot = identity_files(d, "robot_agent_0", Vendor::kFastDds);
  EXPECT_NO_THROW(check_identity(robot, 7, {"swarmform_cell_12", "swarmform_states_3"}));
  EXPECT_EQ(refused_file([&] { check_identity(robot, 7, {"swarmform_control"}); }),
            robot.permissions);
  // A CA certificate without its key is not replaced silently.
  const fs::path half = key_set("half_ca", 7);
  fs::remove(half / "private" / "ca.key.pem");
  transport::KeystoreOptions o;
  o.domain = 7;
  EXPECT_EQ(refused_file([&] { transport::make_keystore(half.string(), kIds, o); }),
            (half / "private" / "ca.key.pem").string());
  o.new_ca = true;  // unless asked
  EXPECT_NO_THROW(transport::make_keystore(half.string(), kIds, o));
  EXPECT_NO_THROW(check_identity(identity_files(half, "coordinator", Vendor::kFastDds), 7));
}

TEST(Keystore, PrivateKeysAreOwnerOnly) {
  const fs::path d = key_set("modes", 7);
  for (const fs::path& key : {d / "private" / "ca.key.pem", d / "robot_agent_0" / "key.pem"}) {
    const auto perms = fs::status(key).permissions();
    EXPECT_EQ(perms & (fs::perms::group_all | fs::perms::others_all), fs::perms::none) << key;
  }
}

// ------------------------------------------------------------------ runs

namespace {

std::string sim_zzu() {
  const fs::path dir = temp_dir("sec_sim_zzu");
  const Result r = shell(cli() + " sim " + scenario("zzu.yaml") + " --out " + dir.string());
  EXPECT_EQ(r.code, 0) << r.output;
  return read(dir / "trajectory.csv");
}

// An intruder in the background until report(): its JSON report in `out`.
struct Intruder {
  Intruder(const std::string& args, const fs::path& out) : out_(out) {
    fs::create_directories(out.parent_path());
    // Under ASan: Fast DDS 2.9.1 frees a writer that security refused with the wrong size
    // (RTPSParticipantImpl::create_writer), a bug of the library, not of this code.
    const std::string cmd = "ASAN_OPTIONS=new_delete_type_mismatch=0 exec " + intruder() + " " +
                            args + " --report " + out.string() + " > " + out.string() + ".log 2>&1";
    pid_ = fork();
    if (pid_ == 0) {
      execl("/bin/sh", "sh", "-c", cmd.c_str(), nullptr);
      _exit(127);
    }
  }
  // Ends it (it was on the domain the whole run) and reads what it says.
  nlohmann::json report() {
    int status = 0;
    kill(pid_, SIGTERM);
    waitpid(pid_, &status, 0);
    pid_ = 0;
    const std::string text = read(out_);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read(out_.string() + ".log");
    try {
      return nlohmann::json::parse(text);
    } catch (const std::exception&) {
      ADD_FAILURE() << "intruder said: " << text;
      return {};
    }
  }
  ~Intruder() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }

 private:
  fs::path out_;
  pid_t pid_ = 0;
};

// A secure ZZU run over `dds` with two intruders on its domain: one without credentials, one
// with an identity of the run's CA and a robot agent's permissions. The run is sim's; neither
// reads a state; the second may not write a stop or a command.
void expect_secure_run_unaffected(const std::string& dds, int domain) {
  const std::string d = std::to_string(domain);
  const fs::path dir = temp_dir("secure_" + dds);
  const fs::path keys = dir / "keyset";
  Result k = shell(cli() + " keys " + keys.string() + " --scenario " + scenario("zzu.yaml") +
                   " --domain " + d);
  ASSERT_EQ(k.code, 0) << k.output;
  const std::string vendor = dds == "mixed" ? "fastdds" : dds;
  k = shell(intruder() + " --enroll " + keys.string() + " --domain " + d);
  ASSERT_EQ(k.code, 0) << k.output;
  const std::string common = " --dds " + vendor + " --domain " + d;
  Intruder anonymous(common, dir / "anonymous.json");
  Intruder insider(common + " --security " + keys.string(), dir / "insider.json");
  const Result r = shell(cli() + " run " + scenario("zzu.yaml") + " --dds " + dds + " --domain " +
                         d + " --security " + keys.string() + " --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("DDS-Security"), std::string::npos) << r.output;
  EXPECT_TRUE(read(dir / "trajectory.csv") == sim_zzu()) << "the secure run differs from sim";
  const nlohmann::json a = anonymous.report(), i = insider.report();
  EXPECT_EQ(a.value("messages_read", -1), 0) << a.dump();
  EXPECT_EQ(i.value("states_read", -1), 0) << i.dump();
  EXPECT_GT(i.value("writes_refused", 0), 0) << i.dump();
  EXPECT_FALSE(i["denied"].empty()) << i.dump();
  EXPECT_EQ(processes_on_domain(domain), 0) << "processes left behind";
}

}  // namespace

TEST(Security, CycloneDdsSecureRunIsSimsWithIntrudersAround) {
  expect_secure_run_unaffected("cyclonedds", td::kSecureCyclone);
}
TEST(Security, FastDdsSecureRunIsSimsWithIntrudersAround) {
  expect_secure_run_unaffected("fastdds", td::kSecureFast);
}

TEST(Security, MixedVendorsSecuredAreRefusedWithExitCode2) {
  // They authenticate each other (the key set makes Cyclone DDS begin every handshake), but
  // about one run in four stalls for good (bench/probe_secure_mixed.sh).
  const fs::path dir = temp_dir("secure_mixed");
  const std::string cli_strict = "env -u SWARMFORM_TRY_SECURE_MIXED " + cli();
  Result r = shell(cli_strict + " run " + scenario("zzu.yaml") + " --dds mixed --secure --out " +
                   dir.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--dds: mixed vendors cannot run secured"), std::string::npos)
      << r.output;
  fs::create_directories(dir);
  std::ofstream(dir / "plan.yaml")
      << "scenario: " << scenario("zzu.yaml") << "\ndds: mixed\nsecurity: " << dir.string()
      << "\nhosts:\n  - {name: a, address: 127.0.0.1, "
         "coordinator: true, groups: 0-2, robots: 0-31}\n";
  r = shell(cli_strict + " launch " + (dir / "plan.yaml").string() + " --out " + dir.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("plan.yaml: dds: mixed vendors cannot run secured"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "keys")) << "nothing is made before the refusal";
  EXPECT_FALSE(fs::exists(dir / "logs")) << "nothing is made before the refusal";
}

TEST(Security, TheIntruderReadsAnUnsecuredRun) {
  // The control of the tests above: without DDS-Security the same intruder reads the states.
  const std::string d = std::to_string(td::kSecurePlainControl);
  const fs::path dir = temp_dir("plain_control");
  Intruder anonymous(" --dds cyclonedds --domain " + d + " --read-only", dir / "anonymous.json");
  const Result r = shell(cli() + " run " + scenario("zzu.yaml") + " --dds cyclonedds --domain " +
                         d + " --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json a = anonymous.report();
  EXPECT_GT(a.value("states_read", 0), 100) << a.dump();
}

TEST(Security, BadKeySetIsExitCode2NamingTheFile) {
  const std::string d = std::to_string(td::kSecureBadInput);
  const fs::path dir = temp_dir("secure_bad");
  const fs::path keys = dir / "keyset";
  ASSERT_EQ(shell(cli() + " keys " + keys.string() + " --scenario " + scenario("zzu.yaml") +
                  " --domain " + d)
                .code,
            0);
  fs::remove(keys / "robot_agent_1" / "key.pem");
  const std::string run = cli() + " run " + scenario("zzu.yaml") + " --out " + dir.string() +
                          " --security " + keys.string();
  Result r = shell(run + " --domain " + d);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("robot_agent_1/key.pem"), std::string::npos) << r.output;
  r = shell(run + " --domain 3");  // the key set is for another domain
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("governance.p7s"), std::string::npos) << r.output;
  // A process started by hand with it says the same.
  r = shell(bin("robot_agent") + " --scenario " + scenario("zzu.yaml") +
            " --robots 3 --agent 1 --domain " + d + " --security " + keys.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("robot_agent_1/key.pem"), std::string::npos) << r.output;
  r = shell(cli() + " run " + scenario("zzu.yaml") + " --secure --security " + keys.string());
  EXPECT_EQ(r.code, 2) << r.output;
  r = shell(cli() + " keys " + keys.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(processes_on_domain(td::kSecureBadInput), 0);
}

TEST(Security, NoScenarioTextOnTheWireOfASecureRun) {
  if (geteuid() != 0 || shell("command -v tcpdump").code != 0)
    GTEST_SKIP() << "needs root, tcpdump";
  // Matches of the scenario's keys in the payloads of the run's domain, captured on lo.
  auto plaintext_matches = [](const std::string& flags, int domain) {
    const fs::path dir = temp_dir("wire_" + std::to_string(domain));
    fs::create_directories(dir);
    const int base = 7400 + 250 * domain;
    const fs::path pcap = dir / "lo.pcap";
    const std::string tcpdump = "exec tcpdump -i lo -n -U -w " + pcap.string() + " udp portrange " +
                                std::to_string(base) + "-" + std::to_string(base + 249) +
                                " >/dev/null 2>&1";
    const pid_t pid = fork();
    if (pid == 0) {
      execl("/bin/sh", "sh", "-c", tcpdump.c_str(), nullptr);
      _exit(127);
    }
    std::this_thread::sleep_for(1500ms);
    const Result r = shell(cli() + " run " + scenario("zzu.yaml") + " --dds cyclonedds --domain " +
                           std::to_string(domain) + " --out " + dir.string() + " " + flags);
    EXPECT_EQ(r.code, 0) << r.output;
    std::this_thread::sleep_for(500ms);
    kill(pid, SIGINT);
    waitpid(pid, nullptr, 0);
    const std::string bytes = read(pcap);
    EXPECT_GT(bytes.size(), 100000u) << "the capture saw nothing, so it proves nothing";
    int n = 0;
    for (const std::string key : {"workspace", "max_speed"})
      for (auto at = bytes.find(key); at != std::string::npos; at = bytes.find(key, at + 1)) ++n;
    return n;
  };
  EXPECT_GT(plaintext_matches("", td::kWirePlain), 0) << "the control run shows the scenario";
  EXPECT_EQ(plaintext_matches("--secure", td::kWireSecure), 0);
}
