// Fast DDS 2.9 publisher of swarmform::RobotStates on "swarmform_robot_states" (loopback only).
// usage: fast_pub [-d domain] [-a agent] [-n count(0=until -D)] [-k states] [-p period_ms]
//                 [-w wait_match_s] [-L linger_s] [-D max_duration_s]
#include <chrono>
#include <cstdio>
#include <thread>
#include <unistd.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include "fast_loopback.hpp"
#include "swarmPubSubTypes.h"

using namespace eprosima::fastdds::dds;
static double now_s()
{
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

int main(int argc, char** argv)
{
    setvbuf(stdout, nullptr, _IOLBF, 0);
    int domain = 150, agent = 1, count = 5, nstates = 3, period_ms = 100;
    double wait_match = 5, linger = 1, max_dur = 20;
    for (int c; (c = getopt(argc, argv, "d:a:n:k:p:w:L:D:")) != -1;)
    {
        switch (c)
        {
            case 'd': domain = atoi(optarg); break;
            case 'a': agent = atoi(optarg); break;
            case 'n': count = atoi(optarg); break;
            case 'k': nstates = atoi(optarg); break;
            case 'p': period_ms = atoi(optarg); break;
            case 'w': wait_match = atof(optarg); break;
            case 'L': linger = atof(optarg); break;
            case 'D': max_dur = atof(optarg); break;
            default: return 2;
        }
    }
    if (max_dur > 19) max_dur = 19;  // never run longer than 20 s
    const double t0 = now_s();

    auto* factory = DomainParticipantFactory::get_instance();
    DomainParticipant* part = factory->create_participant(domain, swarmdds::fast_loopback_participant_qos("fast_pub"));
    if (!part) { fprintf(stderr, "create_participant failed\n"); return 1; }
    TypeSupport type(new swarmform::RobotStatesPubSubType());
    type.register_type(part);
    Topic* topic = part->create_topic("swarmform_robot_states", type.get_type_name(), TOPIC_QOS_DEFAULT);
    Publisher* pub = part->create_publisher(PUBLISHER_QOS_DEFAULT);
    DataWriterQos wq = swarmdds::fast_state_writer_qos();
    DataWriter* wr = pub->create_datawriter(topic, wq);
    if (!topic || !pub || !wr) { fprintf(stderr, "entity creation failed\n"); return 1; }
    printf("PUB pid=%d t=%.3f type=%s topic=%s\n", getpid(), now_s(), type.get_type_name().c_str(), topic->get_name().c_str());

    PublicationMatchedStatus st;
    while (now_s() - t0 < wait_match)
    {
        wr->get_publication_matched_status(st);
        if (st.current_count > 0) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    wr->get_publication_matched_status(st);
    printf("PUB t=%.3f elapsed=%.3f matched=%d\n", now_s(), now_s() - t0, st.current_count);

    swarmform::RobotStates msg;
    msg.agent(agent);
    for (int i = 0; count == 0 || i < count; ++i)
    {
        if (now_s() - t0 > max_dur) break;
        msg.step(i);
        msg.states().clear();
        for (int r = 0; r < nstates; ++r)
        {
            swarmform::RobotState s;
            s.robot(r); s.step(i); s.x(r + 0.5); s.y(-r - 0.25); s.vx(0.1 * r); s.vy(i * 1.0);
            msg.states().push_back(s);
        }
        if (!wr->write(&msg)) fprintf(stderr, "write failed\n");
        else if (count != 0 || i % 10 == 0) printf("PUB t=%.3f wrote agent=%d step=%d states=%d\n", now_s(), agent, i, nstates);
        std::this_thread::sleep_for(std::chrono::milliseconds(period_ms));
    }
    wr->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(linger));
    std::this_thread::sleep_for(std::chrono::duration<double>(linger));
    part->delete_contained_entities();
    factory->delete_participant(part);
    printf("PUB done t=%.3f\n", now_s());
    return 0;
}
