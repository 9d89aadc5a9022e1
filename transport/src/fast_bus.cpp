// The Fast DDS 2.9 bus. Everything is configured in code, no XML: UDPv4 on one interface
// only (builtin transports, and with them shared memory, are off), unicast discovery with
// explicit peers, a 6 s participant lease (cleanup only), explicit resource limits and a 100 ms
// heartbeat. docs/dds-notes.md says why each setting is there.
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <optional>
#include <stdexcept>
#include <tuple>

#include "backends.hpp"
#include "inbox.hpp"
#include "swarmPubSubTypes.h"
#include "swarmform/transport/crypto_cache.hpp"
#include "swarmform/transport/keystore.hpp"
#include "topic_bus.hpp"
#include "topics.hpp"

namespace swarmform::transport {

namespace {

namespace dds = eprosima::fastdds::dds;
namespace w = swarmform::wire;
namespace a = swarmform::agents;
using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

// ------------------------------------------------------------------ plain values <-> wire

w::Point wire(const Vec2& p) {
  w::Point o;
  o.x(p.x());
  o.y(p.y());
  return o;
}
Vec2 plain(const w::Point& p) { return {p.x(), p.y()}; }
std::vector<w::Point> wire(const Points& ps) {
  std::vector<w::Point> o;
  o.reserve(ps.size());
  for (const auto& p : ps) o.push_back(wire(p));
  return o;
}
Points plain(const std::vector<w::Point>& ps) {
  Points o;
  o.reserve(ps.size());
  for (const auto& p : ps) o.push_back(plain(p));
  return o;
}

void to_wire(const a::Config& m, w::RunConfig& o) {
  o.run(0);
  o.scenario_name(m.scenario_name);
  o.scenario_yaml(m.scenario_yaml);
  o.seed(m.seed);
  o.method(enum_to_wire(m.method));
  o.clock(enum_to_wire(m.clock));
}
a::Config from_wire(const w::RunConfig& o) {
  return config_from_wire(o.scenario_name(), o.scenario_yaml(), o.seed(), o.method(), o.clock());
}

void to_wire(const a::Hello& m, w::Hello& o) {
  o.agent(m.agent);
  o.robots(m.robots);
  o.starts(wire(m.starts));
}
a::Hello from_wire(const w::Hello& o) { return {o.agent(), o.robots(), plain(o.starts())}; }

void to_wire(const a::GroupingMsg& m, w::Grouping& o) {
  o.run(0);
  o.group_of(m.group_of);
  o.starts(wire(m.starts));
  o.goals(wire(m.goals));
  o.start_ns(m.start_ns);
  o.agent_of(m.agent_of);
}
a::GroupingMsg from_wire(const w::Grouping& o) {
  return {o.group_of(), plain(o.starts()), plain(o.goals()), o.start_ns(), o.agent_of()};
}

void to_wire(const a::PlanMsg& m, w::GroupPlan& o) {
  o.group(m.group);
  o.robots(m.robots);
  o.goals(wire(m.goals));
}
a::PlanMsg from_wire(const w::GroupPlan& o) { return {o.group(), o.robots(), plain(o.goals())}; }

std::vector<w::Motion> wire(const std::vector<MovingDisk>& v) {
  std::vector<w::Motion> s(v.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    s[i].x(v[i].position.x());
    s[i].y(v[i].position.y());
    s[i].vx(v[i].velocity.x());
    s[i].vy(v[i].velocity.y());
  }
  return s;
}
std::vector<MovingDisk> plain(const std::vector<w::Motion>& v) {
  std::vector<MovingDisk> o;
  o.reserve(v.size());
  for (const auto& s : v) o.push_back(MovingDisk{{s.x(), s.y()}, {s.vx(), s.vy()}});
  return o;
}

void to_wire(const a::Control& m, w::RunControl& o) {
  o.run(0);
  o.step(m.step);
  o.stop(m.stop);
  o.formed(m.formed);
  o.failure(m.failure);
}
a::Control from_wire(const w::RunControl& o) {
  a::Control m;
  m.step = o.step();
  m.stop = o.stop();
  m.formed = o.formed();
  m.failure = o.failure();
  return m;
}

void to_wire(const a::Command& m, w::Command& o) {
  o.group(m.group);
  o.step(m.step);
  o.goal_index(m.goal_index);
  o.host(m.host);
  o.agent(m.agent);
  o.groups(m.groups);
}
a::Command from_wire(const w::Command& o) {
  return {o.step(), o.group(), o.goal_index(), o.host(), o.agent(), o.groups()};
}

void to_wire(const a::States& m, w::RobotStates& o) {
  o.agent(m.agent);
  o.step(m.step);
  o.robots(m.robots);
  o.states(wire(m.states));
  o.goals(wire(m.goals));
  o.group(m.group);
  o.cell(m.cell);
  o.time_ns(m.time_ns);
  o.goal_index(m.goal_index);
}
a::States from_wire(const w::RobotStates& o) {
  return {o.step(),  o.agent(), o.robots(),  plain(o.states()), plain(o.goals()),
          o.group(), o.cell(),  o.time_ns(), o.goal_index()};
}

void to_wire(const a::Verdict& m, w::Verdict& o) {
  o.run(0);
  o.step(m.step);
  o.last(m.last);
  o.breaking(m.next.breaking);
  o.stalls(m.next.stalls);
  o.cell_counts(m.cell_counts);
  o.robots(m.robots);
  o.states(wire(m.states));
  o.goals(wire(m.goals));
  o.time_ns(m.time_ns);
}
a::Verdict from_wire(const w::Verdict& o) {
  return {o.step(),         o.last(),   StepMode{o.breaking(), o.stalls()},
          o.cell_counts(),  o.robots(), plain(o.states()),
          plain(o.goals()), o.time_ns()};
}

void to_wire(const a::Heartbeat& m, w::Heartbeat& o) {
  o.role(static_cast<int>(m.role));
  o.id(m.id);
  o.step(m.step);
  o.beat(m.beat);
  o.state(static_cast<int>(m.state));
  o.host(m.host);
}
a::Heartbeat from_wire(const w::Heartbeat& o) {
  return {static_cast<a::Role>(o.role()),      o.id(),  o.step(), o.beat(),
          static_cast<a::Liveness>(o.state()), o.host()};
}

// ------------------------------------------------------------------ topics

template <class Msg>
struct Traits;
#define SWARMFORM_WIRE(MSG, WIRE)       \
  template <>                           \
  struct Traits<a::MSG> {               \
    using Wire = w::WIRE;               \
    using PubSub = w::WIRE##PubSubType; \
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

// The reliable writers' heartbeat period (see FastTopic::open): short on a real network,
// where datagrams get lost; on loopback, where they do not, the short period only costs
// (a third of the rate of ZZU with 36 processes, measured with Cyclone's equivalent).
constexpr std::uint32_t kLossyHeartbeatNs = 2'000'000;
constexpr std::uint32_t kLoopbackHeartbeatNs = 100'000'000;

template <class Q>
void common_qos(Q& q, TopicQos t) {
  q.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind =
      t.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = t.depth;
  q.resource_limits().max_instances = kMaxInstances;
  q.resource_limits().max_samples_per_instance = t.depth;
  q.resource_limits().max_samples = kMaxInstances * t.depth;
  q.resource_limits().allocated_samples = 16;
  q.data_sharing().off();  // no /dev/shm
}

template <class Q>
void best_effort(Q& q) {
  q.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = dds::VOLATILE_DURABILITY_QOS;
}

// One topic, with a writer and a reader as the process needs them. Fast DDS delivers a
// writer's samples to the readers of its own participant too; those are dropped here.
template <class Msg>
class FastTopic : public dds::DataReaderListener {
 public:
  using Wire = typename Traits<Msg>::Wire;
  using Message = Msg;
  FastTopic(dds::DomainParticipant* p, dds::Publisher* pub, dds::Subscriber* sub, Inbox& inbox,
            std::string name, std::uint32_t heartbeat_ns)
      : inbox_(inbox), pub_(pub), sub_(sub), name_(std::move(name)), heartbeat_ns_(heartbeat_ns) {
    dds::TypeSupport type(new typename Traits<Msg>::PubSub());
    type.register_type(p);  // once per participant; later calls for the same type are no-ops
    topic_ = p->create_topic(name_, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (!topic_) throw std::runtime_error(fmt::format("Fast DDS: cannot create topic {}", name_));
  }
  // Adds the endpoints asked for that are not there yet, delivering as `d` says (topics.hpp).
  void open(bool read, bool write, Delivery d = Delivery::kReliable) {
    if (write && !writer_) {
      dds::DataWriterQos wq = dds::DATAWRITER_QOS_DEFAULT;
      common_qos(wq, TopicOf<Msg>::qos);
      // Loss: a reader asks for a lost sample only when a heartbeat tells it what it missed,
      // so the heartbeat period is the delay of every lost datagram, and a lock step waits
      // for every sample: 100 ms made 5 % loss cost 95 % of the rate. Fast DDS sends the
      // periodic heartbeat only while samples are unacknowledged (docs/dds-notes.md).
      wq.reliable_writer_qos().times.heartbeatPeriod = Duration_t(0, heartbeat_ns_);
      wq.reliable_writer_qos().times.nackResponseDelay = Duration_t(0, 0);
      if (d == Delivery::kTwin) best_effort(wq);
      writer_ = pub_->create_datawriter(topic_, wq);
      if (!writer_)
        throw std::runtime_error(fmt::format("Fast DDS: cannot create a writer on {}", name_));
      own_ = writer_->get_instance_handle();
    }
    if (read && !reader_) {
      dds::DataReaderQos rq = dds::DATAREADER_QOS_DEFAULT;
      common_qos(rq, TopicOf<Msg>::qos);
      rq.reliable_reader_qos().times.heartbeatResponseDelay = Duration_t(0, 0);
      if (d != Delivery::kReliable) best_effort(rq);
      if (d == Delivery::kLatest) rq.history().depth = 1;
      reader_ = sub_->create_datareader(topic_, rq, this, dds::StatusMask::data_available());
      if (!reader_)
        throw std::runtime_error(fmt::format("Fast DDS: cannot create a reader on {}", name_));
    }
  }
  bool writes() const { return writer_ != nullptr; }
  void write(const Msg& m) {
    if (!writer_)
      throw std::logic_error(fmt::format("this process's role does not write {}", name_));
    Wire out;
    to_wire(m, out);
    if (writer_->write(&out) != true)
      throw std::runtime_error(fmt::format("Fast DDS: write on {} failed", name_));
  }
  void on_data_available(dds::DataReader* reader) override {
    Wire in;
    dds::SampleInfo info;
    while (reader->take_next_sample(&in, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data && (!writer_ || info.publication_handle != own_))
        inbox_.push(from_wire(in));
  }

 private:
  Inbox& inbox_;
  dds::Publisher* pub_;
  dds::Subscriber* sub_;
  std::string name_;
  std::uint32_t heartbeat_ns_;
  dds::Topic* topic_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
  dds::DataReader* reader_ = nullptr;
  dds::InstanceHandle_t own_;
};

// Must run before the factory first loads its profiles: a stray XML file in the working
// directory, or these variables, would change the transports and discovery.
void sanitize_environment() {
  setenv("SKIP_DEFAULT_XML_FILE", "1", 1);
  for (const char* v : {"FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE",
                        "ROS_DISCOVERY_SERVER", "ROS_SUPER_CLIENT", "FASTDDS_ENVIRONMENT_FILE"})
    unsetenv(v);
}

Locator_t locator(const std::string& address) {
  Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(l, address);
  l.port = 0;  // 0: the well-known ports of the domain
  return l;
}

// DDS-Security with the builtin plugins (docs/security-research.md 3). Without the auth
// plugin property Fast DDS runs unsecured and says nothing, so FastBus checks the GUID.
void add_security(dds::DomainParticipantQos& q, const SecuritySpec& s) {
  enable_crypto_caches();  // its plugin makes key objects per message (crypto_cache.hpp)
  const IdentityFiles f = identity_files(s.dir, s.identity, Vendor::kFastDds);
  auto uri = [](const std::string& path) { return "file://" + path; };  // the only form read
  auto& p = q.properties().properties();
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.ca));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.cert));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(f.key));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(f.ca));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

dds::DomainParticipantQos participant_qos(const BusOptions& o) {
  dds::DomainParticipantQos q = dds::PARTICIPANT_QOS_DEFAULT;
  q.name(o.name.empty() ? "swarmform" : o.name);
  q.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {o.network.address};
  udp->maxInitialPeersRange =
      static_cast<std::uint32_t>(o.network.max_participants_per_host);  // default 4!
  // The OS default (208 KiB) overflows when a step's samples arrive together at scale, and a
  // dropped packet costs a retransmit round; the kernel caps this at net.core.rmem_max.
  udp->receiveBufferSize = kSocketBufferBytes;
  q.transport().user_transports.push_back(udp);
  auto& wire = q.wire_protocol();
  auto& b = wire.builtin;
  b.metatrafficUnicastLocatorList.clear();
  b.metatrafficUnicastLocatorList.push_back(locator(o.network.address));
  b.metatrafficMulticastLocatorList.clear();
  b.initialPeersList.clear();
  for (const auto& p : o.network.peers) b.initialPeersList.push_back(locator(p));
  b.avoid_builtin_multicast = true;
  wire.default_unicast_locator_list.clear();
  wire.default_unicast_locator_list.push_back(locator(o.network.address));
  wire.default_multicast_locator_list.clear();
  // Loss is detected by the application's heartbeats (2 s); the DDS lease only cleans up. A
  // short lease expired spuriously on a loaded 2-core host, and Fast DDS 2.9.1 can abort
  // (PDP.cpp:1140) when a participant is dropped and found again at once.
  b.discovery_config.leaseDuration = Duration_t(6, 0);
  b.discovery_config.leaseDuration_announcementperiod = Duration_t(1, 0);
  b.discovery_config.initial_announcements.count = 5;
  b.discovery_config.initial_announcements.period = Duration_t(0, 100'000'000);
  if (o.security.on()) add_security(q, o.security);
  return q;
}

class FastBus : public TopicBus<FastTopic> {
 public:
  explicit FastBus(const BusOptions& o) : TopicBus(o) {
    sanitize_environment();
    auto* factory = dds::DomainParticipantFactory::get_instance();
    participant_ =
        factory->create_participant(static_cast<dds::DomainId_t>(o.domain), participant_qos(o));
    if (!participant_)
      throw std::runtime_error(
          fmt::format("Fast DDS: cannot create a participant on domain {}{}", o.domain,
                      o.security.on() ? " (DDS-Security refused the identity's files)" : ""));
    if (o.security.on()) {
      const auto& prefix = participant_->guid().guidPrefix.value;
      const auto want = guid_prefix_of(
          identity_files(o.security.dir, o.security.identity, Vendor::kFastDds).cert);
      if (!std::equal(want.begin(), want.end(), prefix)) {
        dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
        throw std::runtime_error("Fast DDS: the participant runs without DDS-Security");
      }
    }
    auto* pub = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    auto* sub = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (!pub || !sub) throw std::runtime_error("Fast DDS: cannot create publisher and subscriber");
    // Secured, every heartbeat is a protected submessage per reader: at 2 ms the 12 processes
    // of the three-namespace test spend two cores on them and their application heartbeats
    // fall silent (a process is "lost"); at 100 ms they run (docs/dds-notes.md, "Security").
    const std::uint32_t heartbeat = o.network.address.starts_with("127.") || o.security.on()
                                        ? kLoopbackHeartbeatNs
                                        : kLossyHeartbeatNs;
    open_topics(
        o, [this, pub, sub, heartbeat]<class M>(std::type_identity<M>, const std::string& name) {
          return std::make_unique<FastTopic<M>>(participant_, pub, sub, inbox_, name, heartbeat);
        });
  }
  ~FastBus() override {
    if (!participant_) return;
    participant_->delete_contained_entities();  // readers first: no listener call after this
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

 private:
  dds::DomainParticipant* participant_ = nullptr;
};

}  // namespace

std::unique_ptr<DdsBus> open_fast_bus(const BusOptions& options) {
  return std::make_unique<FastBus>(options);
}

}  // namespace swarmform::transport
