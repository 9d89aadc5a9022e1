#include "swarmform/launch/plan.hpp"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>

#include "swarmform/error.hpp"
#include "swarmform/scenario.hpp"

namespace swarmform::launch {

namespace {

struct Reader {
  std::string file;
  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw InputError(file, field, problem);
  }
  void keys(const YAML::Node& n, const std::string& field,
            const std::set<std::string>& allowed) const {
    if (!n.IsMap()) fail(field, "must be a mapping");
    for (const auto& kv : n) {
      const auto key = kv.first.as<std::string>();
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
        fail(field.empty() ? key : field + "." + key,
             "unknown key (expected one of: " + list + ")");
      }
    }
  }
  template <class T>
  T scalar(const YAML::Node& n, const std::string& field, const char* what) const {
    if (!n.IsScalar()) fail(field, std::string("must be ") + what);
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(field, fmt::format("must be {} (got '{}')", what, n.Scalar()));
    }
  }
  // 3, "0-31", [0, 1, 2] or "0-3,8" -> ids in 0..count-1
  std::vector<int> ids(const YAML::Node& n, const std::string& field, int count) const {
    std::vector<int> out;
    auto range = [&](const std::string& text) {
      std::size_t dash = text.find('-');
      try {
        const int a = std::stoi(text.substr(0, dash));
        const int b = dash == std::string::npos ? a : std::stoi(text.substr(dash + 1));
        if (a < 0 || b >= count || a > b)
          fail(field, fmt::format("'{}' is not a range within 0..{}", text, count - 1));
        for (int i = a; i <= b; ++i) out.push_back(i);
      } catch (const std::logic_error&) {
        fail(field, fmt::format("'{}' is not a number or a range like 0-31", text));
      }
    };
    if (n.IsSequence()) {
      for (const auto& e : n) range(scalar<std::string>(e, field, "a number or a range"));
    } else {
      const auto text = scalar<std::string>(n, field, "a number, a range like 0-31, or a list");
      std::size_t start = 0;
      while (start <= text.size()) {
        const std::size_t comma = text.find(',', start);
        range(text.substr(start, comma - start));
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
    }
    return out;
  }
};

bool is_ipv4(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

}  // namespace

LaunchPlan load_plan(const std::string& path) {
  Reader r{path};
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    r.fail("", "cannot read the file");
  } catch (const YAML::Exception& e) {
    r.fail("", std::string("not valid YAML: ") + e.what());
  }
  r.keys(root, "", {"scenario", "seed", "method", "dds", "clock", "domain", "hosts"});
  LaunchPlan plan;
  plan.file = path;
  if (!root["scenario"]) r.fail("scenario", "is required");
  const auto dir = std::filesystem::path(path).parent_path();
  plan.scenario = (dir / r.scalar<std::string>(root["scenario"], "scenario", "a file name"))
                      .lexically_normal()
                      .string();
  if (root["seed"])
    plan.seed = r.scalar<std::uint64_t>(root["seed"], "seed", "a non-negative integer");
  if (root["method"])
    plan.method = r.scalar<std::string>(root["method"], "method", "grouped or whole");
  if (plan.method != "grouped" && plan.method != "whole")
    r.fail("method", "must be grouped or whole");
  if (root["dds"])
    plan.dds = r.scalar<std::string>(root["dds"], "dds", "fastdds, cyclonedds or mixed");
  if (plan.dds != "fastdds" && plan.dds != "cyclonedds" && plan.dds != "mixed")
    r.fail("dds", "must be fastdds, cyclonedds or mixed");
  if (root["clock"])
    plan.clock = r.scalar<std::string>(root["clock"], "clock", "lockstep or realtime");
  if (plan.clock != "lockstep" && plan.clock != "realtime")
    r.fail("clock", "must be lockstep or realtime");
  if (root["domain"]) plan.domain = r.scalar<int>(root["domain"], "domain", "an integer");
  if (plan.domain < 0 || plan.domain > 232) r.fail("domain", "must be 0..232");

  if (!std::filesystem::is_regular_file(plan.scenario))
    r.fail("scenario",
           fmt::format("'{}' is not a file (relative names are read from the plan's folder)",
                       plan.scenario));
  const Scenario s = load_scenario(plan.scenario);
  const int groups = plan.method == "whole" ? 1 : static_cast<int>(s.patterns.size());
  const int robots = s.robots.count;
  const YAML::Node hosts = root["hosts"];
  if (!hosts || !hosts.IsSequence() || hosts.size() == 0)
    r.fail("hosts", "must be a non-empty list");
  std::set<std::string> names, addresses;
  std::vector<int> group_seen(static_cast<std::size_t>(groups), 0),
      robot_seen(static_cast<std::size_t>(robots), 0);
  int coordinators = 0;
  for (std::size_t i = 0; i < hosts.size(); ++i) {
    const std::string f = fmt::format("hosts[{}]", i);
    const YAML::Node h = hosts[i];
    r.keys(h, f,
           {"name", "address", "netns", "coordinator", "groups", "robots", "robots_per_agent"});
    HostPlan host;
    if (!h["name"] || !h["address"]) r.fail(f, "needs a name and an address");
    host.name = r.scalar<std::string>(h["name"], f + ".name", "a name");
    host.address = r.scalar<std::string>(h["address"], f + ".address", "an IPv4 address");
    if (!is_ipv4(host.address))
      r.fail(f + ".address", fmt::format("'{}' is not an IPv4 address", host.address));
    if (!names.insert(host.name).second)
      r.fail(f + ".name", fmt::format("'{}' is used twice", host.name));
    if (!addresses.insert(host.address).second)
      r.fail(f + ".address", fmt::format("{} is used twice", host.address));
    if (h["netns"])
      host.netns = r.scalar<std::string>(h["netns"], f + ".netns", "a namespace name");
    if (h["coordinator"])
      host.coordinator = r.scalar<bool>(h["coordinator"], f + ".coordinator", "true or false");
    coordinators += host.coordinator;
    if (h["groups"]) host.groups = r.ids(h["groups"], f + ".groups", groups);
    if (h["robots"]) host.robots = r.ids(h["robots"], f + ".robots", robots);
    if (h["robots_per_agent"])
      host.robots_per_agent =
          r.scalar<int>(h["robots_per_agent"], f + ".robots_per_agent", "a positive integer");
    if (host.robots_per_agent < 1) r.fail(f + ".robots_per_agent", "must be at least 1");
    for (int g : host.groups)
      if (group_seen[static_cast<std::size_t>(g)]++)
        r.fail(f + ".groups", fmt::format("group {} is placed twice", g));
    for (int id : host.robots)
      if (robot_seen[static_cast<std::size_t>(id)]++)
        r.fail(f + ".robots", fmt::format("robot {} is placed twice", id));
    plan.hosts.push_back(std::move(host));
  }
  if (coordinators != 1)
    r.fail("hosts", fmt::format("exactly one host runs the coordinator, not {}", coordinators));
  for (int g = 0; g < groups; ++g)
    if (!group_seen[static_cast<std::size_t>(g)])
      r.fail("hosts", fmt::format("group {} runs nowhere", g));
  for (int id = 0; id < robots; ++id)
    if (!robot_seen[static_cast<std::size_t>(id)])
      r.fail("hosts", fmt::format("robot {} runs nowhere", id));
  return plan;
}

}  // namespace swarmform::launch
