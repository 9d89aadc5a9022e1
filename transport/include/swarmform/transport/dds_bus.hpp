// The DDS bus: the messages of agents/ over Fast DDS or Cyclone DDS, chosen at run time. No
// DDS header is included here or anywhere outside transport/src.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "swarmform/agents/bus.hpp"
#include "swarmform/agents/data_age.hpp"
#include "swarmform/run_spec.hpp"
#include "swarmform/transport/keystore.hpp"

namespace swarmform::transport {

// DDS-Security: the key set (`swarmform keys`) and the identity in it this participant
// uses. No folder: an unsecured participant.
struct SecuritySpec {
  std::string dir;
  std::string identity;  // "coordinator", "group_agent_3", "robot_agent_0", ...
  bool on() const { return !dir.empty(); }
  // A process's: `identity` if given, else its role's default (keystore.hpp identity_name).
  static SecuritySpec of(std::string dir, std::string identity, agents::Role role, int id) {
    if (identity.empty()) identity = identity_name(role, id);
    return {std::move(dir), std::move(identity)};
  }
};

inline constexpr int kMaxWatchedGroups = 4096;  // a reader each: kMaxInstances (topics.hpp)

struct BusOptions {
  Vendor vendor = Vendor::kCycloneDds;
  int domain = 0;  // 0..kMaxDomain (core/run_spec.hpp)
  NetworkSpec network;
  std::string name;  // the participant's name, for tools that list them
  // Which role it plays: it then reads and writes only that role's topics (idl/README.md).
  // None: every topic (tests, tools).
  std::optional<agents::Role> role;
  std::vector<int> hosted;  // a group agent's groups: it writes their commands
  // The coordinator's (and a watcher's, if it knows them): it reads the states of each of the
  // groups from the start.
  int groups = 0;
  std::vector<int> robots;  // a robot agent's robots: it reads their groups' commands
  SecuritySpec security;
  // Tools that probe a secured domain (tests/intruder.cpp): an endpoint or topic DDS refuses
  // is left out and noted (DdsBus::denied) instead of failing the bus.
  bool skip_denied = false;

  static BusOptions for_role(agents::Role role, std::string name, Vendor vendor, int domain,
                             NetworkSpec network) {
    BusOptions o;
    o.role = role;
    o.name = std::move(name);
    o.vendor = vendor;
    o.domain = domain;
    o.network = std::move(network);
    return o;
  }
};

// Checks what DDS would otherwise reject later or silently get wrong (core's domain_problem
// and network_problem; throws std::invalid_argument with the field and the problem) and,
// secured, the identity's files (check_identity: InputError naming the file).
void validate(const BusOptions& options);

// Messages this process wrote are never delivered back to it (as with MemoryHub). Each
// group's commands have a topic of their own, so that a robot agent hears only its robots'
// groups: a robot agent's bus follows them once the grouping passes through receive().
// What a bus wrote and read: samples, and payload bytes (agents::payload_bytes).
struct WireCounts {
  std::uint64_t samples_written = 0, bytes_written = 0, samples_read = 0, bytes_read = 0;
};

class DdsBus : public agents::Bus {
 public:
  explicit DdsBus(const BusOptions& o)
      : role_(o.role), skip_denied_(o.skip_denied), robots_(o.robots) {}
  // Deliver the commands of this group too (and, with no role, its states copies). A watcher:
  // the group's states copies only, on a best-effort reader (docs/watch.md).
  virtual void follow_group(int group) = 0;
  // What DDS refused (skip_denied only).
  const std::vector<std::string>& denied() const { return denied_; }
  WireCounts counts() const {
    return {written_.load(), bytes_written_.load(), read_.load(), bytes_read_.load()};
  }

 protected:
  // Counted on publish (from any thread) and on receive.
  void count_written(std::size_t payload_bytes) {
    ++written_;
    bytes_written_ += payload_bytes;
  }
  void count_read(const std::vector<agents::Message>& messages) {
    read_ += messages.size();
    for (const auto& m : messages) bytes_read_ += agents::payload_bytes(m);
  }
  // For a robot agent: follows the groups of its robots when a grouping is among `messages`.
  void follow_my_groups(const std::vector<agents::Message>& messages);
  std::optional<agents::Role> role_;
  // Runs `make`; with skip_denied, a refusal is noted instead of thrown.
  template <class F>
  void attempt(F&& make) {
    if (!skip_denied_) return make();
    try {
      make();
    } catch (const std::exception& e) {
      denied_.push_back(e.what());
    }
  }
  bool skip_denied_ = false;
  std::vector<std::string> denied_;

 private:
  std::vector<int> robots_;
  bool following_ = false;
  std::atomic<std::uint64_t> written_{0}, bytes_written_{0}, read_{0}, bytes_read_{0};
};

// Writes {"role", "id", "steps", "samples_written", "bytes_written", "samples_read",
// "bytes_read"} and, given, the data age tallies ("age_steps", "age_ms", "behind": [[value,
// count], ...]) to `path` (the --stats of a process); throws InputError if it cannot.
void write_wire_counts(const std::string& path, agents::Role role, int id, int steps,
                       const WireCounts& counts, const agents::DataAge* age = nullptr);

// A participant with a writer and a reader on every topic (idl/README.md). Throws
// std::runtime_error if DDS refuses.
std::unique_ptr<DdsBus> open_bus(const BusOptions& options);

}  // namespace swarmform::transport
