// The two vendors' buses, behind open_bus().
#pragma once

#include <memory>

#include "swarmform/transport/dds_bus.hpp"

namespace swarmform::transport {

std::unique_ptr<DdsBus> open_fast_bus(const BusOptions& options);
std::unique_ptr<DdsBus> open_cyclone_bus(const BusOptions& options);

}  // namespace swarmform::transport
