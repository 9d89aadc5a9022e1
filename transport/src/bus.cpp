#include <arpa/inet.h>
#include <fmt/format.h>

#include <stdexcept>

#include "backends.hpp"

namespace swarmform::transport {

namespace {

bool is_ipv4(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

}  // namespace

Vendor parse_vendor(const std::string& name) {
  if (name == "fastdds") return Vendor::kFastDds;
  if (name == "cyclonedds") return Vendor::kCycloneDds;
  throw std::invalid_argument(
      fmt::format("unknown DDS vendor '{}': use fastdds or cyclonedds", name));
}

std::string vendor_name(Vendor vendor) {
  return vendor == Vendor::kFastDds ? "fastdds" : "cyclonedds";
}

void validate(const BusOptions& o) {
  if (o.domain < 0 || o.domain > 232)
    throw std::invalid_argument(
        fmt::format("domain {}: must be 0..232 (the DDS port numbers run out above)", o.domain));
  if (!is_ipv4(o.network.address))
    throw std::invalid_argument(
        fmt::format("address '{}': not an IPv4 address", o.network.address));
  if (o.network.peers.empty())
    throw std::invalid_argument("peers: empty; name at least this host's address");
  for (const auto& p : o.network.peers)
    if (!is_ipv4(p))
      throw std::invalid_argument(fmt::format("peers: '{}' is not an IPv4 address", p));
  // Participant i of domain d listens on 7410 + 250 d + 2 i (+1): above 119 the ports run
  // into the next domain's, and two runs on neighbouring domains would hear each other.
  if (o.network.max_participants_per_host < 1 || o.network.max_participants_per_host > 119)
    throw std::invalid_argument(fmt::format("max_participants_per_host {}: must be 1..119",
                                            o.network.max_participants_per_host));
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

std::unique_ptr<DdsBus> open_bus(const BusOptions& options) {
  validate(options);
  return options.vendor == Vendor::kFastDds ? open_fast_bus(options) : open_cyclone_bus(options);
}

}  // namespace swarmform::transport
