/* Loopback-only Cyclone DDS 0.10 domain configuration, passed programmatically. */
#ifndef SWARM_CYC_LOOPBACK_H
#define SWARM_CYC_LOOPBACK_H
#include <stdio.h>
#include <stdlib.h>
#include "dds/dds.h"

/* XML text (no file). Domain Id="any" so the same text works for every domain id. */
#define SWARM_CYC_LOOPBACK_CONFIG \
  "<CycloneDDS><Domain Id=\"any\">" \
    "<General>" \
      "<Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>" \
      "<AllowMulticast>false</AllowMulticast>" \
    "</General>" \
    "<Discovery>" \
      "<ParticipantIndex>auto</ParticipantIndex>" \
      "<MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>" \
      "<Peers><Peer address=\"127.0.0.1\"/></Peers>" \
      "<LeaseDuration>2s</LeaseDuration>" \
      "<SPDPInterval>500ms</SPDPInterval>" \
    "</Discovery>" \
    "<Tracing><Verbosity>none</Verbosity></Tracing>" \
  "</Domain></CycloneDDS>"

/* Creates the domain explicitly with the loopback config (CYCLONEDDS_URI is not read
   for an explicitly created domain), then a participant on it. Returns participant or <0. */
static inline dds_entity_t swarm_cyc_loopback_participant(dds_domainid_t domain_id)
{
  dds_entity_t dom = dds_create_domain(domain_id, SWARM_CYC_LOOPBACK_CONFIG);
  if (dom < 0) {
    fprintf(stderr, "dds_create_domain(%d): %s\n", (int)domain_id, dds_strretcode(dom));
    return dom;
  }
  dds_entity_t pp = dds_create_participant(domain_id, NULL, NULL);
  if (pp < 0)
    fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(pp));
  return pp;
}

/* Reliable + transient-local, keep last 1 per instance, XCDR1 (what Fast DDS 2.9 speaks). */
static inline dds_qos_t *swarm_cyc_state_qos(void)
{
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  dds_data_representation_id_t rep[1] = { DDS_DATA_REPRESENTATION_XCDR1 };
  /* Test hook only (NOTES.md, interop matrix): SWARM_TEST_CYC_DATAREP=none|2 */
  const char *t = getenv("SWARM_TEST_CYC_DATAREP");
  if (t && t[0] == '2') rep[0] = DDS_DATA_REPRESENTATION_XCDR2;
  if (!(t && t[0] == 'n'))
    dds_qset_data_representation(q, 1, rep);
  return q;
}

static inline double swarm_now(void)
{
  return (double)dds_time() / 1e9;  /* wall clock, seconds since epoch */
}
#endif
