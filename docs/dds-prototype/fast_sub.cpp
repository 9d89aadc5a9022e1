// Fast DDS 2.9 subscriber of swarmform::RobotStates (loopback only).
// usage: fast_sub [-d domain] [-n samples] [-t timeout_s] [-u]   (-u: exit when all publishers are lost)
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>
#include <unistd.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include "fast_loopback.hpp"
#include "swarmPubSubTypes.h"

using namespace eprosima::fastdds::dds;
static double now_s()
{
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

struct Listener : DataReaderListener
{
    std::atomic<int> matched{0}, max_matched{0};
    std::atomic<bool> lost{false};
    void on_subscription_matched(DataReader*, const SubscriptionMatchedStatus& s) override
    {
        printf("SUB t=%.3f matched current=%d change=%d\n", now_s(), s.current_count, s.current_count_change);
        matched = s.current_count;
        if (s.current_count > max_matched) max_matched = s.current_count;
        if (s.current_count == 0 && max_matched > 0) lost = true;
    }
    void on_liveliness_changed(DataReader*, const LivelinessChangedStatus& s) override
    {
        printf("SUB t=%.3f liveliness alive=%d not_alive=%d\n", now_s(), s.alive_count, s.not_alive_count);
    }
    void on_requested_incompatible_qos(DataReader*, const RequestedIncompatibleQosStatus& s) override
    {
        printf("SUB t=%.3f INCOMPATIBLE QOS policy=%d\n", now_s(), (int)s.last_policy_id);
    }
};

int main(int argc, char** argv)
{
    setvbuf(stdout, nullptr, _IOLBF, 0);
    int domain = 150, want = 5;
    double timeout = 10;
    bool until_lost = false;
    for (int c; (c = getopt(argc, argv, "d:n:t:u")) != -1;)
    {
        switch (c)
        {
            case 'd': domain = atoi(optarg); break;
            case 'n': want = atoi(optarg); break;
            case 't': timeout = atof(optarg); break;
            case 'u': until_lost = true; break;
            default: return 2;
        }
    }
    if (timeout > 19) timeout = 19;
    const double t0 = now_s();
    auto* factory = DomainParticipantFactory::get_instance();
    DomainParticipant* part = factory->create_participant(domain, swarmdds::fast_loopback_participant_qos("fast_sub"));
    if (!part) { fprintf(stderr, "create_participant failed\n"); return 1; }
    TypeSupport type(new swarmform::RobotStatesPubSubType());
    type.register_type(part);
    Topic* topic = part->create_topic("swarmform_robot_states", type.get_type_name(), TOPIC_QOS_DEFAULT);
    Subscriber* sub = part->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
    DataReaderQos rq = swarmdds::fast_state_reader_qos();
    Listener listener;
    DataReader* rd = sub->create_datareader(topic, rq, &listener, StatusMask::subscription_matched() << StatusMask::liveliness_changed() << StatusMask::requested_incompatible_qos());
    if (!topic || !sub || !rd) { fprintf(stderr, "entity creation failed\n"); return 1; }
    printf("SUB pid=%d t=%.3f type=%s\n", getpid(), now_s(), type.get_type_name().c_str());

    int got = 0;
    bool first = true;
    swarmform::RobotStates msg;
    SampleInfo info;
    while (now_s() - t0 < timeout)
    {
        if (until_lost && listener.lost) { printf("SUB t=%.3f LOST all publishers\n", now_s()); break; }
        if (!until_lost && got >= want) break;
        if (!rd->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 20000000))) continue;
        while (rd->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK)
        {
            if (!info.valid_data) continue;
            ++got;
            if (first) printf("SUB t=%.3f first sample after %.3f s\n", now_s(), now_s() - t0);
            first = false;
            if (!until_lost || got % 10 == 1)
            {
                const auto& s = msg.states();
                printf("SUB got agent=%d step=%d n=%zu", msg.agent(), msg.step(), s.size());
                if (!s.empty())
                    printf(" last={robot=%d step=%d x=%.2f y=%.2f vx=%.2f vy=%.2f}", s.back().robot(), s.back().step(),
                            s.back().x(), s.back().y(), s.back().vx(), s.back().vy());
                printf("\n");
            }
        }
    }
    bool ok = until_lost ? listener.lost.load() : got >= want;
    printf("SUB done t=%.3f received=%d ok=%d\n", now_s(), got, ok);
    rd->set_listener(nullptr);
    part->delete_contained_entities();
    factory->delete_participant(part);
    return ok ? 0 : 1;
}
