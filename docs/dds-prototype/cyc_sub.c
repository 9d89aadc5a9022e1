/* Cyclone DDS 0.10 (C API) subscriber of swarmform::RobotStates (loopback only).
   usage: cyc_sub [-d domain] [-n samples] [-t timeout_s] [-u]  (-u: exit when all publishers are lost) */
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>
#include "dds/dds.h"
#include "cyc_loopback.h"
#include "swarm.h"

int main(int argc, char **argv)
{
  setvbuf(stdout, NULL, _IOLBF, 0);
  int domain = 150, want = 5, until_lost = 0;
  double timeout = 10;
  for (int c; (c = getopt(argc, argv, "d:n:t:u")) != -1;) {
    switch (c) {
      case 'd': domain = atoi(optarg); break;
      case 'n': want = atoi(optarg); break;
      case 't': timeout = atof(optarg); break;
      case 'u': until_lost = 1; break;
      default: return 2;
    }
  }
  if (timeout > 19) timeout = 19;
  const double t0 = swarm_now();
  dds_entity_t pp = swarm_cyc_loopback_participant((dds_domainid_t)domain);
  if (pp < 0) return 1;
  dds_qos_t *q = swarm_cyc_state_qos();
  dds_entity_t tp = dds_create_topic(pp, &swarmform_RobotStates_desc, "swarmform_robot_states", q, NULL);
  dds_entity_t rd = dds_create_reader(pp, tp, q, NULL);
  dds_delete_qos(q);
  if (tp < 0 || rd < 0) { fprintf(stderr, "topic/reader: %s\n", dds_strretcode(tp < 0 ? tp : rd)); return 1; }
  char ttype[256] = "";
  dds_get_type_name(tp, ttype, sizeof ttype);
  printf("SUB pid=%d t=%.3f type=%s\n", (int)getpid(), swarm_now(), ttype);

  int got = 0, first = 1, lost = 0;
  uint32_t last_matched = 0, max_matched = 0;
  int32_t last_alive = 0, last_not_alive = 0;
  while (swarm_now() - t0 < timeout) {
    dds_subscription_matched_status_t ms;
    dds_liveliness_changed_status_t ls;
    dds_requested_incompatible_qos_status_t iq;
    dds_get_subscription_matched_status(rd, &ms);
    if (ms.current_count != last_matched) {
      printf("SUB t=%.3f matched current=%u\n", swarm_now(), ms.current_count);
      last_matched = ms.current_count;
      if (ms.current_count > max_matched) max_matched = ms.current_count;
      if (ms.current_count == 0 && max_matched > 0) lost = 1;
    }
    dds_get_liveliness_changed_status(rd, &ls);
    if ((int32_t)ls.alive_count != last_alive || (int32_t)ls.not_alive_count != last_not_alive) {
      printf("SUB t=%.3f liveliness alive=%u not_alive=%u\n", swarm_now(), ls.alive_count, ls.not_alive_count);
      last_alive = (int32_t)ls.alive_count; last_not_alive = (int32_t)ls.not_alive_count;
    }
    dds_get_requested_incompatible_qos_status(rd, &iq);
    if (iq.total_count_change) printf("SUB t=%.3f INCOMPATIBLE QOS policy=%d\n", swarm_now(), (int)iq.last_policy_id);
    if (until_lost && lost) { printf("SUB t=%.3f LOST all publishers\n", swarm_now()); break; }
    if (!until_lost && got >= want) break;

    void *samples[8] = { NULL };
    dds_sample_info_t infos[8];
    dds_return_t n = dds_take(rd, samples, infos, 8, 8);  /* NULL pointers => loaned samples */
    if (n < 0) { fprintf(stderr, "take: %s\n", dds_strretcode(n)); break; }
    for (int i = 0; i < n; i++) {
      if (!infos[i].valid_data) continue;
      const swarmform_RobotStates *m = samples[i];
      ++got;
      if (first) printf("SUB t=%.3f first sample after %.3f s\n", swarm_now(), swarm_now() - t0);
      first = 0;
      if (!until_lost || got % 10 == 1) {
        printf("SUB got agent=%d step=%d n=%u", m->agent, m->step, m->states._length);
        if (m->states._length) {
          const swarmform_RobotState *s = &m->states._buffer[m->states._length - 1];
          printf(" last={robot=%d step=%d x=%.2f y=%.2f vx=%.2f vy=%.2f}", s->robot, s->step, s->x, s->y, s->vx, s->vy);
        }
        printf("\n");
      }
    }
    if (n > 0) dds_return_loan(rd, samples, n);
    else dds_sleepfor(DDS_MSECS(10));
  }
  int ok = until_lost ? lost : got >= want;
  printf("SUB done t=%.3f received=%d ok=%d\n", swarm_now(), got, ok);
  dds_delete(DDS_CYCLONEDDS_HANDLE);
  return ok ? 0 : 1;
}
