/* Cyclone DDS 0.10 (C API) publisher of swarmform::RobotStates (loopback only).
   usage: cyc_pub [-d domain] [-a agent] [-n count(0=until -D)] [-k states] [-p period_ms]
                  [-w wait_match_s] [-L linger_s] [-D max_duration_s] */
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>
#include "dds/dds.h"
#include "cyc_loopback.h"
#include "swarm.h"

int main(int argc, char **argv)
{
  setvbuf(stdout, NULL, _IOLBF, 0);
  int domain = 150, agent = 2, count = 5, nstates = 3, period_ms = 100;
  double wait_match = 5, linger = 1, max_dur = 20;
  for (int c; (c = getopt(argc, argv, "d:a:n:k:p:w:L:D:")) != -1;) {
    switch (c) {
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
  if (max_dur > 19) max_dur = 19;
  const double t0 = swarm_now();
  dds_entity_t pp = swarm_cyc_loopback_participant((dds_domainid_t)domain);
  if (pp < 0) return 1;
  dds_qos_t *q = swarm_cyc_state_qos();
  dds_entity_t tp = dds_create_topic(pp, &swarmform_RobotStates_desc, "swarmform_robot_states", q, NULL);
  dds_entity_t wr = dds_create_writer(pp, tp, q, NULL);
  dds_delete_qos(q);
  if (tp < 0 || wr < 0) { fprintf(stderr, "topic/writer: %s\n", dds_strretcode(tp < 0 ? tp : wr)); return 1; }
  char tname[256] = "", ttype[256] = "";
  dds_get_name(tp, tname, sizeof tname);
  dds_get_type_name(tp, ttype, sizeof ttype);
  printf("PUB pid=%d t=%.3f type=%s topic=%s\n", (int)getpid(), swarm_now(), ttype, tname);

  dds_publication_matched_status_t st;
  while (swarm_now() - t0 < wait_match) {
    dds_get_publication_matched_status(wr, &st);
    if (st.current_count > 0) break;
    dds_sleepfor(DDS_MSECS(10));
  }
  dds_get_publication_matched_status(wr, &st);
  printf("PUB t=%.3f elapsed=%.3f matched=%u\n", swarm_now(), swarm_now() - t0, st.current_count);

  swarmform_RobotState *buf = calloc((size_t)(nstates > 0 ? nstates : 1), sizeof *buf);
  swarmform_RobotStates msg = { .agent = agent };
  msg.states._buffer = buf;
  msg.states._length = msg.states._maximum = (uint32_t)nstates;
  msg.states._release = false;
  for (int i = 0; count == 0 || i < count; ++i) {
    if (swarm_now() - t0 > max_dur) break;
    msg.step = i;
    for (int r = 0; r < nstates; ++r)
      buf[r] = (swarmform_RobotState){ .robot = r, .step = i, .x = r + 0.5, .y = -r - 0.25, .vx = 0.1 * r, .vy = i * 1.0 };
    dds_return_t rc = dds_write(wr, &msg);
    if (rc != DDS_RETCODE_OK) fprintf(stderr, "write: %s\n", dds_strretcode(rc));
    else if (count != 0 || i % 10 == 0) printf("PUB t=%.3f wrote agent=%d step=%d states=%d\n", swarm_now(), agent, i, nstates);
    dds_sleepfor(DDS_MSECS(period_ms));
  }
  dds_wait_for_acks(wr, (dds_duration_t)(linger * 1e9));
  dds_sleepfor((dds_duration_t)(linger * 1e9));
  free(buf);
  dds_delete(DDS_CYCLONEDDS_HANDLE);
  printf("PUB done t=%.3f\n", swarm_now());
  return 0;
}
