#include <fmt/format.h>

#include <stdexcept>

#include "backends.hpp"

namespace swarmform::transport {

void validate(const BusOptions& o) {
  if (auto why = domain_problem(o.domain); !why.empty()) throw std::invalid_argument(why);
  if (auto why = network_problem(o.network); !why.empty()) throw std::invalid_argument(why);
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
