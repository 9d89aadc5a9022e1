#include "swarmform/run_spec.hpp"

#include <fmt/format.h>

#include "swarmform/error.hpp"
#include "swarmform/parse.hpp"
#include "swarmform/scenario.hpp"

namespace swarmform {

template <class E>
E parse_enum(std::string_view text, const std::string& file, const std::string& field) {
  if (const auto value = parse_enum<E>(text)) return *value;
  throw InputError(file, field, fmt::format("'{}': use {}", text, choices<E>()));
}

template Method parse_enum<Method>(std::string_view, const std::string&, const std::string&);
template Clock parse_enum<Clock>(std::string_view, const std::string&, const std::string&);
template Vendor parse_enum<Vendor>(std::string_view, const std::string&, const std::string&);
template VendorMix parse_enum<VendorMix>(std::string_view, const std::string&, const std::string&);
template Twins parse_enum<Twins>(std::string_view, const std::string&, const std::string&);

int group_count(const Scenario& scenario, Method method) {
  return method == Method::kWhole ? 1 : static_cast<int>(scenario.patterns.size());
}

Vendor vendor_of(VendorMix mix, int index) {
  switch (mix) {
    case VendorMix::kFastDds:
      return Vendor::kFastDds;
    case VendorMix::kCycloneDds:
      return Vendor::kCycloneDds;
    case VendorMix::kMixed:
      break;
  }
  return index % 2 == 0 ? Vendor::kFastDds : Vendor::kCycloneDds;
}

std::string domain_problem(int domain) {
  if (domain >= 0 && domain <= kMaxDomain) return "";
  return fmt::format("domain {}: must be 0..{} (the DDS port numbers run out above)", domain,
                     kMaxDomain);
}

std::string network_problem(const NetworkSpec& n) {
  if (!is_ipv4(n.address)) return fmt::format("address '{}': not an IPv4 address", n.address);
  if (n.peers.empty()) return "peers: empty; name at least this host's address";
  for (const auto& p : n.peers)
    if (!is_ipv4(p)) return fmt::format("peers: '{}' is not an IPv4 address", p);
  if (n.max_participants_per_host < 1 || n.max_participants_per_host > kMaxParticipantsPerHost)
    return fmt::format("max participants per host {}: must be 1..{}", n.max_participants_per_host,
                       kMaxParticipantsPerHost);
  return "";
}

}  // namespace swarmform
