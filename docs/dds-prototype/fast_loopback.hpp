// Loopback-only Fast DDS 2.9 participant configuration (programmatic, no XML files).
#pragma once
#include <cstdlib>
#include <memory>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

namespace swarmdds {

// Must run before the first DomainParticipantFactory use: the factory loads XML
// profiles lazily (./DEFAULT_FASTRTPS_PROFILES.xml and $FASTRTPS_DEFAULT_PROFILES_FILE),
// and ROS_DISCOVERY_SERVER would silently turn the participant into a discovery client.
inline void fast_sanitize_environment()
{
    setenv("SKIP_DEFAULT_XML_FILE", "1", 1);
    unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
    unsetenv("ROS_DISCOVERY_SERVER");
    unsetenv("ROS_SUPER_CLIENT");
    unsetenv("FASTDDS_ENVIRONMENT_FILE");
}

inline eprosima::fastdds::dds::DomainParticipantQos fast_loopback_participant_qos(const char* name)
{
    using namespace eprosima::fastdds::dds;
    using eprosima::fastrtps::rtps::Locator_t;
    using eprosima::fastrtps::rtps::IPLocator;
    using eprosima::fastrtps::Duration_t;

    fast_sanitize_environment();

    DomainParticipantQos qos = PARTICIPANT_QOS_DEFAULT;
    qos.name(name);

    // Transports: no builtin (UDPv4 on all interfaces + SHM), only UDPv4 bound to 127.0.0.1.
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.clear();
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList = {"127.0.0.1"};
    udp->maxInitialPeersRange = 32;  // default 4: the 5th participant on the host is never contacted
    if (const char* t = std::getenv("SWARM_TEST_FAST_PEERS_RANGE"))  // test hook only (NOTES.md)
        udp->maxInitialPeersRange = static_cast<uint32_t>(std::atoi(t));
    qos.transport().user_transports.push_back(udp);

    Locator_t lo;              // port 0 => Fast DDS fills in the well-known port
    lo.kind = LOCATOR_KIND_UDPv4;
    IPLocator::setIPv4(lo, 127, 0, 0, 1);
    lo.port = 0;

    auto& wire = qos.wire_protocol();
    auto& b = wire.builtin;
    b.metatrafficUnicastLocatorList.clear();
    b.metatrafficUnicastLocatorList.push_back(lo);
    b.metatrafficMulticastLocatorList.clear();  // stays empty because unicast is set
    b.initialPeersList.clear();                 // port 0 => ports of participant ids 0..maxInitialPeersRange-1
    b.initialPeersList.push_back(lo);
    b.avoid_builtin_multicast = true;
    wire.default_unicast_locator_list.clear();
    wire.default_unicast_locator_list.push_back(lo);
    wire.default_multicast_locator_list.clear();

    // Liveliness of remote participants: a killed process is dropped after <= 2 s.
    b.discovery_config.leaseDuration = Duration_t(2, 0);
    b.discovery_config.leaseDuration_announcementperiod = Duration_t(0, 500000000);
    b.discovery_config.initial_announcements.count = 5;
    b.discovery_config.initial_announcements.period = Duration_t(0, 100000000);
    return qos;
}

// Reliable + transient-local, keep last 1 per instance (key = agent), no data sharing (/dev/shm).
template <class Q>
inline void fast_state_qos_common(Q& q)
{
    using namespace eprosima::fastdds::dds;
    q.reliability().kind = RELIABLE_RELIABILITY_QOS;
    q.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
    q.history().kind = KEEP_LAST_HISTORY_QOS;
    q.history().depth = 1;
    // Default ResourceLimits allow only 10 instances (keys): an 11th agent's samples are
    // silently rejected by a Fast DDS reader (and writes of an 11th key fail).
    q.resource_limits().max_instances = 4096;
    q.resource_limits().max_samples_per_instance = 1;  // == history depth
    q.resource_limits().max_samples = 4096;
    q.resource_limits().allocated_samples = 16;
    q.data_sharing().off();
}

inline eprosima::fastdds::dds::DataWriterQos fast_state_writer_qos()
{
    eprosima::fastdds::dds::DataWriterQos q = eprosima::fastdds::dds::DATAWRITER_QOS_DEFAULT;
    fast_state_qos_common(q);
    // Default heartbeat period is 3 s: a late-joining *Cyclone* reader drops the first heartbeat
    // (it arrives before Cyclone has matched the writer) and only gets the transient-local
    // history ~3 s later. 100 ms makes it arrive within ~0.1 s.
    q.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100000000);
    return q;
}

inline eprosima::fastdds::dds::DataReaderQos fast_state_reader_qos()
{
    eprosima::fastdds::dds::DataReaderQos q = eprosima::fastdds::dds::DATAREADER_QOS_DEFAULT;
    fast_state_qos_common(q);
    return q;
}

} // namespace swarmdds
