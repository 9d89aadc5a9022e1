// One DDS domain id per test, so that tests can run in parallel without hearing each other.
#pragma once

namespace swarmform::test_domain {
inline constexpr int kTransportFastFast = 101;
inline constexpr int kTransportCycCyc = 102;
inline constexpr int kTransportFastCyc = 103;
inline constexpr int kTransportCycFast = 104;
inline constexpr int kRunFast = 110;
inline constexpr int kRunCyclone = 111;
inline constexpr int kRunMixed = 112;
inline constexpr int kRunOnePerRobot = 113;
inline constexpr int kKillRobotAgent = 114;
inline constexpr int kStopGroupAgent = 115;
inline constexpr int kConfigMismatch = 116;
inline constexpr int kWhole = 117;
inline constexpr int kRealtime = 118;
inline constexpr int kInterrupt = 119;
inline constexpr int kNoLeak = 120;      // tests/no_leak_test.sh
inline constexpr int kNamespaces = 121;  // deploy/test_namespaces.sh
inline constexpr int kManyCells = 122;
inline constexpr int kNamespacesAtScale = 123;  // deploy/test_namespaces.sh, 2,000 robots
inline constexpr int kRealtimeStopped = 124;
inline constexpr int kRealtime500 = 125;
inline constexpr int kRealtimeOverload = 126;
inline constexpr int kRealtimeDense = 127;
// 128: Deploy.Loss5PercentWithoutTwins_cyclonedds; 130-139: the other Deploy.* (CMakeLists.txt)
inline constexpr int kSecureCyclone = 140;
inline constexpr int kSecureFast = 141;
inline constexpr int kSecurePlainControl = 143;
inline constexpr int kSecureBadInput = 144;
inline constexpr int kWirePlain = 145;
inline constexpr int kWireSecure = 146;
inline constexpr int kWatchNoRun = 150;    // no run: the watcher gives up
inline constexpr int kWatchRun = 151;      // run --watch
inline constexpr int kWatchBrowser = 152;  // tests/browser_live_test.sh
inline constexpr int kWatchSecure = 153;
// 154: tests/browser_live_test.sh at 10,000 robots (tests/CMakeLists.txt)
// 130 .. 137: deploy/test_namespaces.sh with loss and partitions (tests/CMakeLists.txt)
}  // namespace swarmform::test_domain
