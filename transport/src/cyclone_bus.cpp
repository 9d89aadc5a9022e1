// The Cyclone DDS 0.10 bus, over its C API. The domain is created in code with an XML text
// before any participant (so CYCLONEDDS_URI and defaults are never read): one interface,
// multicast off, unicast peers, automatic participant indices up to a limit, a 6 s lease
// (cleanup only: loss is the heartbeats' job), and XCDR1, the only representation Fast DDS 2.9
// speaks.
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <tuple>

#include "backends.hpp"
#include "dds/dds.h"
#include "inbox.hpp"
#include "swarm.h"
#include "swarmform/transport/crypto_cache.hpp"
#include "swarmform/transport/keystore.hpp"
#include "topic_bus.hpp"
#include "topics.hpp"

namespace swarmform::transport {

namespace {

namespace a = swarmform::agents;

// ------------------------------------------------------------------ plain values <-> wire
// Writing borrows: the wire struct points into buffers held by a Scratch until dds_write returns.

struct Scratch {
  std::vector<std::vector<int32_t>> ints;
  std::vector<std::vector<swarmform_wire_Point>> points;
  std::vector<std::vector<swarmform_wire_Motion>> motions;
};

template <class Seq, class T>
void lend(Seq& seq, T* data, std::size_t n) {
  seq._buffer = n ? data : nullptr;
  seq._length = seq._maximum = static_cast<uint32_t>(n);
  seq._release = false;
}
void lend(dds_sequence_long& seq, const std::vector<int>& v, Scratch& s) {
  auto& b = s.ints.emplace_back(v.begin(), v.end());
  lend(seq, b.data(), b.size());
}
void lend(dds_sequence_swarmform_wire_Point& seq, const Points& v, Scratch& s) {
  auto& b = s.points.emplace_back();
  for (const auto& p : v) b.push_back({p.x(), p.y()});
  lend(seq, b.data(), b.size());
}
void lend(dds_sequence_swarmform_wire_Motion& seq, const std::vector<MovingDisk>& v, Scratch& s) {
  auto& b = s.motions.emplace_back();
  for (const auto& d : v)
    b.push_back({d.position.x(), d.position.y(), d.velocity.x(), d.velocity.y()});
  lend(seq, b.data(), b.size());
}
std::vector<MovingDisk> motions(const dds_sequence_swarmform_wire_Motion& s) {
  std::vector<MovingDisk> o;
  o.reserve(s._length);
  for (uint32_t i = 0; i < s._length; ++i) {
    const auto& d = s._buffer[i];
    o.push_back(MovingDisk{{d.x, d.y}, {d.vx, d.vy}});
  }
  return o;
}
char* lend(const std::string& s) { return const_cast<char*>(s.c_str()); }

std::vector<int> ints(const dds_sequence_long& s) { return {s._buffer, s._buffer + s._length}; }
Points points(const dds_sequence_swarmform_wire_Point& s) {
  Points o;
  for (uint32_t i = 0; i < s._length; ++i) o.emplace_back(s._buffer[i].x, s._buffer[i].y);
  return o;
}
std::string text(const char* s) { return s ? s : ""; }

void to_wire(const a::Config& m, swarmform_wire_RunConfig& o, Scratch&) {
  o.run = 0;
  o.scenario_name = lend(m.scenario_name);
  o.scenario_yaml = lend(m.scenario_yaml);
  o.seed = m.seed;
  o.method = enum_to_wire(m.method);
  o.clock = enum_to_wire(m.clock);
}
a::Config from_wire(const swarmform_wire_RunConfig& o) {
  return config_from_wire(text(o.scenario_name), text(o.scenario_yaml), o.seed, o.method, o.clock);
}

void to_wire(const a::Hello& m, swarmform_wire_Hello& o, Scratch& s) {
  o.agent = m.agent;
  lend(o.robots, m.robots, s);
  lend(o.starts, m.starts, s);
}
a::Hello from_wire(const swarmform_wire_Hello& o) {
  return {o.agent, ints(o.robots), points(o.starts)};
}

void to_wire(const a::GroupingMsg& m, swarmform_wire_Grouping& o, Scratch& s) {
  o.run = 0;
  lend(o.group_of, m.group_of, s);
  lend(o.starts, m.starts, s);
  lend(o.goals, m.goals, s);
  o.start_ns = m.start_ns;
  lend(o.agent_of, m.agent_of, s);
}
a::GroupingMsg from_wire(const swarmform_wire_Grouping& o) {
  return {ints(o.group_of), points(o.starts), points(o.goals), o.start_ns, ints(o.agent_of)};
}

void to_wire(const a::PlanMsg& m, swarmform_wire_GroupPlan& o, Scratch& s) {
  o.group = m.group;
  lend(o.robots, m.robots, s);
  lend(o.goals, m.goals, s);
}
a::PlanMsg from_wire(const swarmform_wire_GroupPlan& o) {
  return {o.group, ints(o.robots), points(o.goals)};
}

void to_wire(const a::Control& m, swarmform_wire_RunControl& o, Scratch&) {
  o.run = 0;
  o.step = m.step;
  o.stop = m.stop;
  o.formed = m.formed;
  o.failure = lend(m.failure);
}
a::Control from_wire(const swarmform_wire_RunControl& o) {
  a::Control m;
  m.step = o.step;
  m.stop = o.stop;
  m.formed = o.formed;
  m.failure = text(o.failure);
  return m;
}

void to_wire(const a::Command& m, swarmform_wire_Command& o, Scratch& s) {
  o.group = m.group;
  o.step = m.step;
  lend(o.goal_index, m.goal_index, s);
  o.host = m.host;
  o.agent = m.agent;
  lend(o.groups, m.groups, s);
}
a::Command from_wire(const swarmform_wire_Command& o) {
  return {o.step, o.group, ints(o.goal_index), o.host, o.agent, ints(o.groups)};
}

void to_wire(const a::States& m, swarmform_wire_RobotStates& o, Scratch& s) {
  o.agent = m.agent;
  o.step = m.step;
  lend(o.robots, m.robots, s);
  lend(o.states, m.states, s);
  lend(o.goals, m.goals, s);
  o.group = m.group;
  o.cell = m.cell;
  o.time_ns = m.time_ns;
  lend(o.goal_index, m.goal_index, s);
}
a::States from_wire(const swarmform_wire_RobotStates& o) {
  return {o.step,  o.agent, ints(o.robots), motions(o.states), points(o.goals),
          o.group, o.cell,  o.time_ns,      ints(o.goal_index)};
}

void to_wire(const a::Verdict& m, swarmform_wire_Verdict& o, Scratch& s) {
  o.run = 0;
  o.step = m.step;
  o.last = m.last;
  o.breaking = m.next.breaking;
  o.stalls = m.next.stalls;
  lend(o.cell_counts, m.cell_counts, s);
  lend(o.robots, m.robots, s);
  lend(o.states, m.states, s);
  lend(o.goals, m.goals, s);
  o.time_ns = m.time_ns;
}
a::Verdict from_wire(const swarmform_wire_Verdict& o) {
  return {o.step,
          o.last,
          StepMode{o.breaking, o.stalls},
          ints(o.cell_counts),
          ints(o.robots),
          motions(o.states),
          points(o.goals),
          o.time_ns};
}

void to_wire(const a::Heartbeat& m, swarmform_wire_Heartbeat& o, Scratch&) {
  o.role = static_cast<int32_t>(m.role);
  o.id = m.id;
  o.step = m.step;
  o.beat = m.beat;
  o.state = static_cast<int32_t>(m.state);
  o.host = lend(m.host);
}
a::Heartbeat from_wire(const swarmform_wire_Heartbeat& o) {
  return {static_cast<a::Role>(o.role),      o.id,        o.step, o.beat,
          static_cast<a::Liveness>(o.state), text(o.host)};
}

// ------------------------------------------------------------------ topics

template <class Msg>
struct Traits;
#define SWARMFORM_WIRE(MSG, WIRE)                                                         \
  template <>                                                                             \
  struct Traits<a::MSG> {                                                                 \
    using Wire = swarmform_wire_##WIRE;                                                   \
    static const dds_topic_descriptor_t* desc() { return &swarmform_wire_##WIRE##_desc; } \
  };
SWARMFORM_WIRE(Config, RunConfig)
SWARMFORM_WIRE(Hello, Hello)
SWARMFORM_WIRE(GroupingMsg, Grouping)
SWARMFORM_WIRE(PlanMsg, GroupPlan)
SWARMFORM_WIRE(Control, RunControl)
SWARMFORM_WIRE(Command, Command)
SWARMFORM_WIRE(States, RobotStates)
SWARMFORM_WIRE(Verdict, Verdict)
SWARMFORM_WIRE(Heartbeat, Heartbeat)
#undef SWARMFORM_WIRE

void check(dds_return_t rc, const std::string& what) {
  if (rc < 0)
    throw std::runtime_error(fmt::format("Cyclone DDS: {}: {}", what, dds_strretcode(rc)));
}

dds_qos_t* make_qos(TopicQos t) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q,
                      t.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, t.depth);
  // Cyclone keeps historical data (for readers matched late) by this setting, not by the
  // history above; its default of one sample per key loses step 0 once step 1 is written.
  dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, t.depth, kMaxInstances * t.depth,
                              kMaxInstances, t.depth);
  dds_qset_resource_limits(q, kMaxInstances * t.depth, kMaxInstances, t.depth);
  const dds_data_representation_id_t xcdr1[] = {DDS_DATA_REPRESENTATION_XCDR1};
  dds_qset_data_representation(q, 1, xcdr1);
  dds_qset_ignorelocal(q, DDS_IGNORELOCAL_PARTICIPANT);  // never hear ourselves
  return q;
}

// One topic, with a writer and a reader as the process needs them.
template <class Msg>
class CycloneTopic {
 public:
  using Wire = typename Traits<Msg>::Wire;
  using Message = Msg;
  CycloneTopic(dds_entity_t participant, Inbox& inbox, std::string name)
      : inbox_(inbox), participant_(participant), name_(std::move(name)) {
    topic_ = dds_create_topic(participant, Traits<Msg>::desc(), name_.c_str(), nullptr, nullptr);
    check(topic_, fmt::format("create topic {}", name_));
  }
  // Adds the endpoints asked for that are not there yet, delivering as `d` says (topics.hpp).
  void open(bool read, bool write, Delivery d = Delivery::kReliable) {
    dds_qos_t* qos = make_qos(TopicOf<Msg>::qos);
    if (d != Delivery::kReliable) {
      dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
    }
    if (write && writer_ <= 0) {
      writer_ = dds_create_writer(participant_, topic_, qos, nullptr);
      if (dds_instance_handle_t h = 0; writer_ > 0 && dds_get_instance_handle(writer_, &h) >= 0)
        own_.store(h);
    }
    if (read && reader_ <= 0) {
      dds_listener_t* listener = dds_create_listener(this);
      dds_lset_data_available(listener, &CycloneTopic::on_data_available);
      if (d == Delivery::kLatest) dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
      reader_ = dds_create_reader(participant_, topic_, qos, listener);  // copies the listener
      dds_delete_listener(listener);
    }
    dds_delete_qos(qos);
    if (write) check(writer_, fmt::format("create writer on {}", name_));
    if (read) check(reader_, fmt::format("create reader on {}", name_));
  }
  bool writes() const { return writer_ > 0; }
  void write(const Msg& m) {
    if (writer_ <= 0)
      throw std::logic_error(fmt::format("this process's role does not write {}", name_));
    Wire out{};
    Scratch scratch;
    to_wire(m, out, scratch);
    check(dds_write(writer_, &out), fmt::format("write on {}", name_));
  }

 private:
  static void on_data_available(dds_entity_t reader, void* arg) {
    auto* self = static_cast<CycloneTopic*>(arg);
    constexpr int kBatch = 32;
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    for (;;) {
      samples[0] = nullptr;  // loan
      const int n = dds_take(reader, samples, infos, kBatch, kBatch);
      if (n <= 0) return;
      for (int i = 0; i < n; ++i)
        // Never our own (ignorelocal says so too; a clean-clone CI run once saw a bus hear
        // itself, as Fast DDS checks the writer as well).
        if (infos[i].valid_data && infos[i].publication_handle != self->own_.load())
          self->inbox_.push(from_wire(*static_cast<const Wire*>(samples[i])));
      dds_return_loan(reader, samples, n);
    }
  }
  Inbox& inbox_;
  dds_entity_t participant_;
  std::string name_;
  dds_entity_t topic_ = 0, writer_ = 0, reader_ = 0;
  std::atomic<dds_instance_handle_t> own_{0};  // the writer's handle, read by the listener
};

// A domain may be created once per process; several buses on one domain (tests) share it.
struct Domains {
  std::mutex mutex;
  std::map<int, std::pair<dds_entity_t, int>> open;  // domain -> handle, users
};
Domains& domains() {
  static Domains d;
  return d;
}

// Loss (docs/dds-notes.md, "Loss"): a reader asks again for what it missed at once rather
// than 100 ms later, and a writer repeats its heartbeat every few ms while samples are
// unacknowledged: a lock step waits for every sample, so each lost datagram's delay is a
// step's. Real networks only: loopback does not lose datagrams, and there the heartbeats
// cost a third of the rate of ZZU with 36 processes (150 against 100 steps/s).
constexpr const char* kLossTuning =
    "<NackDelay>0ms</NackDelay><AutoReschedNackDelay>10ms</AutoReschedNackDelay>"
    "<HeartbeatInterval min=\"1ms\" minsched=\"2ms\" max=\"100ms\">5ms</HeartbeatInterval>";

std::string config_xml(const NetworkSpec& n) {
  std::string peers;
  for (const auto& p : n.peers) peers += fmt::format("<Peer address=\"{}\"/>", p);
  // Loopback has a 64 KiB MTU: a 100 KB States sample goes in 2 datagrams instead of 80
  // fragments of Cyclone's default 1344 bytes (about 10 % more steps/s at 2,000 robots,
  // docs/results.md). On a real network the defaults stay, sized for its MTU.
  const std::string sizes =
      n.address.starts_with("127.")
          ? "<MaxMessageSize>65500B</MaxMessageSize><FragmentSize>62000B</FragmentSize>"
          : "";
  return fmt::format(
      "<CycloneDDS><Domain Id=\"any\">"
      "<General><Interfaces><NetworkInterface address=\"{}\"/></Interfaces>"
      "<AllowMulticast>false</AllowMulticast>{}</General>"
      "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
      "<MaxAutoParticipantIndex>{}</MaxAutoParticipantIndex>"
      "<Peers>{}</Peers><LeaseDuration>6s</LeaseDuration><SPDPInterval>1s</SPDPInterval></"
      "Discovery>"
      "<Internal><SocketReceiveBufferSize max=\"{}B\"/>{}</Internal>"
      "<Tracing><Verbosity>none</Verbosity></Tracing>"
      "</Domain></CycloneDDS>",
      n.address, sizes, n.max_participants_per_host, peers, kSocketBufferBytes,
      n.address.starts_with("127.") ? "" : kLossTuning);
}

// DDS-Security with the builtin plugins of Debian's build (docs/security-research.md 4): all
// 15 properties or none. A library name without a folder is found where Debian puts them.
dds_qos_t* security_qos(const SecuritySpec& s) {
  // Its crypto plugin fetches AES-GCM by name for every message (crypto_cache.hpp): a tenth
  // of the CPU of a secured ZZU run in libcrypto, 8 % more secured steps/s with the caches.
  enable_crypto_caches();
  const IdentityFiles f = identity_files(s.dir, s.identity, Vendor::kCycloneDds);
  auto uri = [](const std::string& path) { return "file:" + path; };
  dds_qos_t* q = dds_create_qos();
  auto prop = [q](const char* name, const std::string& value) {
    dds_qset_prop(q, name, value.c_str());
  };
  struct Plugin {
    const char *kind, *library, *entry;
  };
  for (const Plugin& p : {Plugin{"auth", "dds_security_auth", "authentication"},
                          Plugin{"crypto", "dds_security_crypto", "crypto"},
                          Plugin{"access", "dds_security_ac", "access_control"}}) {
    prop(fmt::format("dds.sec.{}.library.path", p.kind).c_str(), p.library);
    prop(fmt::format("dds.sec.{}.library.init", p.kind).c_str(), fmt::format("init_{}", p.entry));
    prop(fmt::format("dds.sec.{}.library.finalize", p.kind).c_str(),
         fmt::format("finalize_{}", p.entry));
  }
  prop("dds.sec.auth.identity_ca", uri(f.ca));
  prop("dds.sec.auth.identity_certificate", uri(f.cert));
  prop("dds.sec.auth.private_key", uri(f.key));
  prop("dds.sec.access.permissions_ca", uri(f.ca));
  prop("dds.sec.access.governance", uri(f.governance));
  prop("dds.sec.access.permissions", uri(f.permissions));
  return q;
}

class CycloneBus : public TopicBus<CycloneTopic> {
 public:
  explicit CycloneBus(const BusOptions& o) : TopicBus(o), domain_(o.domain) {
    {
      std::lock_guard lock(domains().mutex);
      auto& [handle, users] = domains().open[domain_];
      if (users == 0) {
        handle =
            dds_create_domain(static_cast<dds_domainid_t>(domain_), config_xml(o.network).c_str());
        if (handle < 0) {
          domains().open.erase(domain_);
          check(handle, fmt::format("create domain {}", domain_));
        }
      }
      ++users;
    }
    dds_qos_t* qos = o.security.on() ? security_qos(o.security) : nullptr;
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain_), qos, nullptr);
    if (qos) dds_delete_qos(qos);
    if (participant_ < 0) {
      release_domain();
      check(participant_,
            fmt::format("create participant on domain {}{}", domain_,
                        o.security.on() ? " (DDS-Security refused the identity)" : ""));
    }
    if (o.security.on()) {
      dds_guid_t guid;
      check(dds_get_guid(participant_, &guid), "get the participant's GUID");
      const auto want = guid_prefix_of(
          identity_files(o.security.dir, o.security.identity, Vendor::kCycloneDds).cert);
      if (!std::equal(want.begin(), want.end(), guid.v)) {
        dds_delete(participant_);
        release_domain();
        throw std::runtime_error("Cyclone DDS: the participant runs without DDS-Security");
      }
    }
    open_topics(o, [this]<class M>(std::type_identity<M>, const std::string& name) {
      return std::make_unique<CycloneTopic<M>>(participant_, inbox_, name);
    });
  }
  ~CycloneBus() override {
    dds_delete(participant_);  // readers and their listeners go first
    release_domain();
  }

 private:
  void release_domain() {
    std::lock_guard lock(domains().mutex);
    auto it = domains().open.find(domain_);
    if (it == domains().open.end() || --it->second.second > 0) return;
    dds_delete(it->second.first);
    domains().open.erase(it);
  }
  int domain_;
  dds_entity_t participant_ = 0;
};

}  // namespace

std::unique_ptr<DdsBus> open_cyclone_bus(const BusOptions& options) {
  return std::make_unique<CycloneBus>(options);
}

}  // namespace swarmform::transport
