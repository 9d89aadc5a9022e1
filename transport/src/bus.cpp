#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "backends.hpp"
#include "swarmform/error.hpp"
#include "swarmform/transport/keystore.hpp"

namespace swarmform::transport {

void validate(const BusOptions& o) {
  if (auto why = domain_problem(o.domain); !why.empty()) throw std::invalid_argument(why);
  if (auto why = network_problem(o.network); !why.empty()) throw std::invalid_argument(why);
  if (o.security.on()) {
    if (o.security.identity.empty())
      throw InputError("command line", "--identity", "a secured process needs an identity");
    // What its role publishes must be granted (a group agent: its own groups' commands).
    const std::vector<std::string> publishes =
        o.role ? topics_published_by({o.security.identity, *o.role, o.hosted})
               : std::vector<std::string>{};
    check_identity(identity_files(o.security.dir, o.security.identity, o.vendor), o.domain,
                   publishes);
  }
}

void DdsBus::follow_my_groups(const std::vector<agents::Message>& messages) {
  if (following_ || role_ != agents::Role::kRobotAgent) return;
  for (const auto& m : messages)
    if (const auto* g = std::get_if<agents::GroupingMsg>(&m)) {
      for (int id : robots_)
        if (id >= 0 && static_cast<std::size_t>(id) < g->group_of.size())
          follow_group(g->group_of[static_cast<std::size_t>(id)]);
      following_ = true;
      return;
    }
}

void write_wire_counts(const std::string& path, agents::Role role, int id, int steps,
                       const WireCounts& c, const agents::DataAge* age) {
  nlohmann::json j{{"role", agents::role_name(role)},
                   {"id", id},
                   {"steps", steps},
                   {"samples_written", c.samples_written},
                   {"bytes_written", c.bytes_written},
                   {"samples_read", c.samples_read},
                   {"bytes_read", c.bytes_read}};
  auto tally = [](const agents::Tally& t) {
    nlohmann::json pairs = nlohmann::json::array();
    for (const auto& [value, count] : t.counts()) pairs.push_back({value, count});
    return pairs;
  };
  if (age && age->steps.total() + age->behind.total() > 0) {
    j["age_steps"] = tally(age->steps);
    j["age_ms"] = tally(age->ms);
    j["behind"] = tally(age->behind);
  }
  std::ofstream f(path);
  f << j.dump() << "\n";
  if (!f) throw InputError(path, "--stats", "cannot write the file");
}

std::unique_ptr<DdsBus> open_bus(const BusOptions& options) {
  validate(options);
  return options.vendor == Vendor::kFastDds ? open_fast_bus(options) : open_cyclone_bus(options);
}

}  // namespace swarmform::transport
