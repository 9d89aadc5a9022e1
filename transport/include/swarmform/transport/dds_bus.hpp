// The DDS bus: the messages of agents/ over Fast DDS or Cyclone DDS, chosen at run time. No
// DDS header is included here or anywhere outside transport/src.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "swarmform/agents/messages.hpp"

namespace swarmform::transport {

enum class Vendor { kFastDds, kCycloneDds };

// "fastdds" or "cyclonedds"; throws std::invalid_argument naming the accepted values.
Vendor parse_vendor(const std::string& name);
std::string vendor_name(Vendor vendor);

// Where a participant may talk. The default keeps everything on this host's loopback with
// unicast discovery: nothing leaves by any other interface. Across hosts, a deployment
// names this host's address on the swarm network and the addresses of the others.
struct Network {
  std::string address = "127.0.0.1";               // the only interface DDS uses
  std::vector<std::string> peers = {"127.0.0.1"};  // unicast discovery; no multicast ever
  int max_participants_per_host = 100;             // participant indices probed per peer
};

struct BusOptions {
  Vendor vendor = Vendor::kFastDds;
  int domain = 0;  // 0..232: the DDS port formula runs out above that
  Network network;
  std::string name;  // the participant's name, for tools that list them
  // Which role it plays: it then reads and writes only that role's topics (idl/README.md).
  // None: every topic (tests, tools).
  std::optional<agents::Role> role;
  int group = 0;            // a group agent's group: it writes that group's commands
  std::vector<int> robots;  // a robot agent's robots: it reads their groups' commands
};

// Checks what DDS would otherwise reject later or silently get wrong; throws
// std::invalid_argument with the field and the problem.
void validate(const BusOptions& options);

// Messages this process wrote are never delivered back to it (as with MemoryHub). Each
// group's commands have a topic of their own, so that a robot agent hears only its robots'
// groups: a robot agent's bus follows them once the grouping passes through receive().
class DdsBus : public agents::Bus {
 public:
  explicit DdsBus(const BusOptions& o) : role_(o.role), robots_(o.robots) {}
  // Deliver the commands of this group too.
  virtual void follow_group(int group) = 0;

 protected:
  // For a robot agent: follows the groups of its robots when a grouping is among `messages`.
  void follow_my_groups(const std::vector<agents::Message>& messages);
  std::optional<agents::Role> role_;

 private:
  std::vector<int> robots_;
  bool following_ = false;
};

// A participant with a writer and a reader on every topic (idl/README.md). Throws
// std::runtime_error if DDS refuses.
std::unique_ptr<DdsBus> open_bus(const BusOptions& options);

}  // namespace swarmform::transport
