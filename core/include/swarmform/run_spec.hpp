// The typed run spec: what a run is (method, clock, DDS vendors, domain), with the one parser
// and printer of each choice. The CLI, launch plans, the processes and the wire mapping all
// use these, so a choice is spelled and checked in one place.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swarmform {

struct Scenario;

// grouped: the paper's method, one group per pattern; whole: the baseline, one rigid group.
enum class Method { kGrouped, kWhole };
// lockstep: every step waits for its inputs (a run equals `swarmform sim`); realtime: every
// process acts every dt of wall time on the latest data it has.
enum class Clock { kLockstep, kRealtime };
// One process's DDS implementation.
enum class Vendor { kFastDds, kCycloneDds };
// A run's: every process on one vendor, or alternating between the two.
enum class VendorMix { kCycloneDds, kFastDds, kMixed };
// Twin best-effort copies of small step samples (docs/dds-notes.md 9c): auto writes them off
// loopback, where datagrams get lost; on everywhere; off nowhere. Secured runs have none.
enum class Twins { kAuto, kOn, kOff };

// The names of each enum's values, in the order of the enum.
template <class E>
struct EnumNames;
template <>
struct EnumNames<Method> {
  static constexpr std::array<std::string_view, 2> names{"grouped", "whole"};
};
template <>
struct EnumNames<Clock> {
  static constexpr std::array<std::string_view, 2> names{"lockstep", "realtime"};
};
template <>
struct EnumNames<Vendor> {
  static constexpr std::array<std::string_view, 2> names{"fastdds", "cyclonedds"};
};
template <>
struct EnumNames<VendorMix> {
  static constexpr std::array<std::string_view, 3> names{"cyclonedds", "fastdds", "mixed"};
};
template <>
struct EnumNames<Twins> {
  static constexpr std::array<std::string_view, 3> names{"auto", "on", "off"};
};

// Only for the enums above (EnumNames<E> defined), so no other to_string() is shadowed.
template <class E>
concept RunChoice = requires {
  EnumNames<E>::names;
};

template <RunChoice E>
constexpr std::string_view to_string(E value) {
  return EnumNames<E>::names[static_cast<std::size_t>(value)];
}

// "grouped or whole", "cyclonedds, fastdds or mixed": for help texts and messages.
template <RunChoice E>
std::string choices() {
  const auto& names = EnumNames<E>::names;
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i)
    text += std::string(i == 0                  ? ""
                        : i + 1 == names.size() ? " or "
                                                : ", ") +
            std::string(names[i]);
  return text;
}

template <class E>
std::optional<E> parse_enum(std::string_view text) {
  const auto& names = EnumNames<E>::names;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == text) return static_cast<E>(i);
  return std::nullopt;
}

// The value named by an option or a field; InputError(file, field, "'x': use a or b") if none.
template <class E>
E parse_enum(std::string_view text, const std::string& file, const std::string& field);

// An enum carried as an integer (the wire): the value, or std::nullopt if out of range.
template <class E>
std::optional<E> enum_from_int(int value) {
  if (value < 0 || static_cast<std::size_t>(value) >= EnumNames<E>::names.size())
    return std::nullopt;
  return static_cast<E>(value);
}

struct RunSpec {
  Method method = Method::kGrouped;
  Clock clock = Clock::kLockstep;
  VendorMix dds = VendorMix::kCycloneDds;
  int domain = 0;
};

// Groups of a run: one per pattern, or one for the whole method.
int group_count(const Scenario& scenario, Method method);

// The vendor of the index-th process of a run (mixed: fastdds, cyclonedds, fastdds, ...).
Vendor vendor_of(VendorMix mix, int index);

// DDS domain ids: participant ports are 7400 + 250 d + ..., so above 232 they run out of the
// 16-bit range. Participant index i of a domain uses ports up to 7410 + 250 d + 2 i + 1: above
// 119 they run into the next domain's, and two runs on neighbouring domains would hear each
// other.
inline constexpr int kMaxDomain = 232;
inline constexpr int kMaxParticipantsPerHost = 119;

// "" if fine, else the problem ("domain 300: must be 0..232 (...)").
std::string domain_problem(int domain);

// Where a process's DDS participant may talk. The default keeps everything on this host's
// loopback with unicast discovery: nothing leaves by any other interface. Across hosts, a
// deployment names this host's address on the swarm network and the addresses of the others.
struct NetworkSpec {
  std::string address = "127.0.0.1";               // the only interface DDS uses
  std::vector<std::string> peers = {"127.0.0.1"};  // unicast discovery; no multicast ever
  int max_participants_per_host = 100;             // participant indices probed per peer
  Twins twins = Twins::kAuto;
};
// "" if fine, else the problem, naming the setting ("address '10.0.0.300': not an IPv4 ...").
std::string network_problem(const NetworkSpec& network);

}  // namespace swarmform
