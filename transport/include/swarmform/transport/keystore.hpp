// DDS-Security key sets: a CA, the signed governance, and per process an identity (a key, one
// certificate per DDS vendor) and signed permissions that grant only its role's topics
// (deploy/README.md, "Security"). No DDS here: `swarmform keys` makes key sets without
// linking a DDS; the buses check and use them.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "swarmform/agents/messages.hpp"
#include "swarmform/run_spec.hpp"

namespace swarmform::transport {

// A process of a run as the key set knows it: its name (its identity, e.g. "robot_agent_3")
// and what its role may publish (a group agent: its groups' commands).
struct IdentitySpec {
  std::string name;
  agents::Role role = agents::Role::kRobotAgent;
  std::vector<int> groups;  // a group agent's
};

// The default identity of a process: "coordinator", "group_agent_<first group>",
// "robot_agent_<agent id>", the names of its log and stats files.
std::string identity_name(agents::Role role, int id);

struct KeystoreOptions {
  int domain = 0;
  std::chrono::system_clock::time_point not_before =
      std::chrono::system_clock::now() - std::chrono::hours(24);
  std::chrono::system_clock::time_point not_after =
      std::chrono::system_clock::now() + std::chrono::hours(24 * 3650);
  bool new_ca = false;  // replace an existing CA (and so invalidate every identity it signed)
};

// Writes into `dir` (made if missing): ca.cert.pem, governance.p7s (and .xml), private/ca.key.pem
// (kept on the host that makes keys, never copied), and per identity NAME/key.pem,
// NAME/cyclonedds.cert.pem, NAME/fastdds.cert.pem, NAME/permissions.p7s (and .xml). An
// existing CA is kept unless options.new_ca; identities are always issued anew. Throws
// InputError naming the file it cannot write.
void make_keystore(const std::string& dir, const std::vector<IdentitySpec>& identities,
                   const KeystoreOptions& options);

// One identity of a key set, for one vendor: the files a participant is configured with.
struct IdentityFiles {
  std::string ca, governance, cert, key, permissions;
};
IdentityFiles identity_files(const std::string& dir, const std::string& name, Vendor vendor);

// What the vendors check late, silently or with a generic error, checked first: every file
// there and readable, the certificate signed by the CA and valid now, the key its own, the
// governance and permissions signed by the CA, the permissions' grant for this certificate
// allowing `domain` and publishing each of `publishes` (topic names). Throws InputError
// naming the file and the problem.
void check_identity(const IdentityFiles& files, int domain,
                    const std::vector<std::string>& publishes = {});

// The topics (or patterns) a process's permissions let it publish: its role's, and a group
// agent's own groups' commands.
std::vector<std::string> topics_published_by(const IdentitySpec& id);

// The 6 GUID-prefix bytes PKI-DH derives from a certificate's subject (DDS-Security 9.3.3):
// a participant whose GUID starts with them runs with this identity. Throws InputError.
std::vector<unsigned char> guid_prefix_of(const std::string& cert_file);

}  // namespace swarmform::transport
