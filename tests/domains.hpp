// One DDS domain id per test, so that tests can run in parallel without hearing each other.
#pragma once

namespace swarmform::test_domain {
inline constexpr int kTransportFastFast = 101;
inline constexpr int kTransportCycCyc = 102;
inline constexpr int kTransportFastCyc = 103;
inline constexpr int kTransportCycFast = 104;
}  // namespace swarmform::test_domain
