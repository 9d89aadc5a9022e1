#include "swarmform/launch/plan.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "swarmform/error.hpp"
#include "swarmform/parse.hpp"
#include "swarmform/yaml_reader.hpp"

namespace swarmform::launch {

namespace {

// 3, "0-31", "0-3,8" or a list of those -> ids in 0..count-1. An id named twice in a list is
// left to the caller, which reports it as placed twice.
std::vector<int> read_ids(const YamlReader& r, const YAML::Node& n, const std::string& field,
                          int count) {
  auto one = [&](const YAML::Node& e, const std::string& f) {
    if (!e.IsScalar()) r.fail(f, e, "must be a number or a range like 0-31");
    try {
      return parse_id_ranges(e.Scalar(), count);
    } catch (const std::invalid_argument& ex) {
      r.fail(f, e, fmt::format("'{}': {}", e.Scalar(), ex.what()));
    }
  };
  if (!n.IsSequence()) return one(n, field);
  std::vector<int> ids;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::vector<int> part = one(n[i], fmt::format("{}[{}]", field, i));
    ids.insert(ids.end(), part.begin(), part.end());
  }
  return ids;
}

HostPlan read_host(const YamlReader& r, const YAML::Node& h, const std::string& f, int groups,
                   int robots) {
  r.map(h, f,
        {"name", "address", "netns", "coordinator", "groups", "robots", "robots_per_agent",
         "groups_per_agent", "threads"});
  HostPlan host;
  host.name = r.text(r.required(h, f, "name"), f + ".name");
  host.address = r.text(r.required(h, f, "address"), f + ".address");
  if (!is_ipv4(host.address))
    r.fail(f + ".address", h["address"], fmt::format("'{}' is not an IPv4 address", host.address));
  if (h["netns"]) host.netns = r.text(h["netns"], f + ".netns");
  if (h["coordinator"]) host.coordinator = r.boolean(h["coordinator"], f + ".coordinator");
  if (h["groups"]) host.groups = read_ids(r, h["groups"], f + ".groups", groups);
  if (h["robots"]) host.robots = read_ids(r, h["robots"], f + ".robots", robots);
  if (h["robots_per_agent"])
    host.robots_per_agent =
        static_cast<int>(r.integer(h["robots_per_agent"], f + ".robots_per_agent", 1, 1000000));
  if (h["threads"])
    host.threads = static_cast<int>(r.integer(h["threads"], f + ".threads", 1, 256));
  if (h["groups_per_agent"])
    host.groups_per_agent =
        static_cast<int>(r.integer(h["groups_per_agent"], f + ".groups_per_agent", 1, 1000000));
  return host;
}

}  // namespace

LaunchPlan load_plan(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot read the file");
  std::stringstream text;
  text << in.rdbuf();
  const YamlReader r(path, std::filesystem::path(path).parent_path());
  const YAML::Node root = YamlReader::load(text.str(), path);  // const: lookups never insert
  r.map(root, "",
        {"scenario", "seed", "method", "dds", "clock", "domain", "trajectory_every", "twins",
         "security", "hosts"});

  LaunchPlan plan;
  plan.file = path;
  const YAML::Node scenario = r.required(root, "", "scenario");
  plan.scenario_file = r.path(r.text(scenario, "scenario"));
  if (root["seed"])
    plan.seed = static_cast<std::uint64_t>(r.integer(root["seed"], "seed", 0, 9007199254740991LL));
  if (root["trajectory_every"])
    plan.trajectory_every =
        static_cast<int>(r.integer(root["trajectory_every"], "trajectory_every", 1, 1000000000));
  if (root["method"]) plan.spec.method = r.choice<Method>(root["method"], "method");
  if (root["twins"]) plan.twins = r.choice<Twins>(root["twins"], "twins");
  if (root["dds"]) plan.spec.dds = r.choice<VendorMix>(root["dds"], "dds");
  if (root["clock"]) plan.spec.clock = r.choice<Clock>(root["clock"], "clock");
  if (const YAML::Node d = root["domain"]) {
    plan.spec.domain = static_cast<int>(
        r.integer(d, "domain", std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
    if (const std::string problem = domain_problem(plan.spec.domain); !problem.empty())
      r.fail("domain", d, problem);
  }

  if (const YAML::Node sec = root["security"]) {
    plan.security = std::filesystem::absolute(r.path(r.text(sec, "security"))).string();
    if (!std::filesystem::is_directory(plan.security))
      r.fail("security", sec,
             fmt::format("'{}' is not a folder (make one with `swarmform keys DIR --plan {}`)",
                         plan.security, path));
  }
  if (plan.twins == Twins::kOn && !plan.security.empty())
    r.fail("twins", root["twins"],
           "on: a secured run has no twins (its permissions name the topics it uses)");
  if (!std::filesystem::is_regular_file(plan.scenario_file))
    r.fail("scenario", scenario,
           fmt::format("'{}' is not a file (relative names are read from the plan's folder)",
                       plan.scenario_file));
  plan.scenario = load_scenario(plan.scenario_file);
  const int groups = group_count(plan.scenario, plan.spec.method);
  const int robots = plan.scenario.robots.count;

  const YAML::Node hosts = r.required(root, "", "hosts");
  if (!hosts.IsSequence() || hosts.size() == 0) r.fail("hosts", hosts, "must be a non-empty list");
  std::set<std::string> names, addresses;
  std::vector<int> group_seen(static_cast<std::size_t>(groups), 0),
      robot_seen(static_cast<std::size_t>(robots), 0);
  int coordinators = 0;
  for (std::size_t i = 0; i < hosts.size(); ++i) {
    const std::string f = fmt::format("hosts[{}]", i);
    const YAML::Node h = hosts[i];
    HostPlan host = read_host(r, h, f, groups, robots);
    if (!names.insert(host.name).second)
      r.fail(f + ".name", h["name"], fmt::format("'{}' is used twice", host.name));
    if (!addresses.insert(host.address).second)
      r.fail(f + ".address", h["address"], fmt::format("{} is used twice", host.address));
    coordinators += host.coordinator;
    for (int g : host.groups)
      if (group_seen[static_cast<std::size_t>(g)]++)
        r.fail(f + ".groups", h["groups"], fmt::format("group {} is placed twice", g));
    for (int id : host.robots)
      if (robot_seen[static_cast<std::size_t>(id)]++)
        r.fail(f + ".robots", h["robots"], fmt::format("robot {} is placed twice", id));
    plan.hosts.push_back(std::move(host));
  }
  if (coordinators != 1)
    r.fail("hosts", hosts,
           fmt::format("exactly one host runs the coordinator, not {}", coordinators));
  for (int g = 0; g < groups; ++g)
    if (!group_seen[static_cast<std::size_t>(g)])
      r.fail("hosts", hosts, fmt::format("group {} runs nowhere", g));
  for (int id = 0; id < robots; ++id)
    if (!robot_seen[static_cast<std::size_t>(id)])
      r.fail("hosts", hosts, fmt::format("robot {} runs nowhere", id));
  return plan;
}

}  // namespace swarmform::launch
