/* talus-cyclone-probe: another vendor's DDS (Eclipse Cyclone DDS) against a running Talus
 * system. Types come from idl/ through Cyclone's own idlc, nothing from Fast DDS or Talus.
 *
 * Reads talus/left/sensor_sample and talus/safety/status for a while and checks what it
 * decodes; then sends an OPERATOR_ESTOP on talus/operator/request and waits for the
 * supervisor's OperatorResponse and for SafetyStatus ESTOPPED. Prints one line per check;
 * exit 0 when every check passed, 1 when one failed, 2 on a usage or DDS error.
 * `--topics` prints the topic names it uses; the interop test compares them with
 * services/src/topics.cpp, the one place they are defined. */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dds/dds.h"
#include "OperatorRequest.h"
#include "SafetyStatus.h"
#include "SensorSample.h"

#define BATCH 64

/* As services/src/topics.cpp names them (checked by tests/interop through --topics). */
static const char* const kSampleTopic = "talus/left/sensor_sample";
static const char* const kStatusTopic = "talus/safety/status";
static const char* const kRequestTopic = "talus/operator/request";
static const char* const kResponseTopic = "talus/operator/response";

static int failures = 0;

static void check(int ok, const char* what) {
  printf("%s: %s\n", ok ? "ok" : "FAILED", what);
  if (!ok) ++failures;
}

static dds_entity_t must(dds_entity_t e, const char* what) {
  if (e < 0) {
    fprintf(stderr, "talus-cyclone-probe: %s: %s\n", what, dds_strretcode(-e));
    exit(2);
  }
  return e;
}

static dds_qos_t* qos(dds_reliability_kind_t rel, dds_durability_kind_t dur, int32_t depth) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, rel, DDS_SECS(1));
  dds_qset_durability(q, dur);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  return q;
}

/* --endpoints: every endpoint Cyclone accepted from discovery, from every participant whose
 * name starts with "talus", for `seconds`. Cyclone drops an endpoint whose discovery data it
 * finds invalid (it never appears here), so the interop test compares this list with what
 * Fast DDS itself discovers. One line per endpoint: "<writer|reader> <participant> <topic>". */
#define MAX_SEEN 512
typedef struct {
  dds_guid_t key, participant;
  int writer;
  char topic[128];
} seen_endpoint;
typedef struct {
  dds_guid_t key;
  char name[128];
} seen_participant;
static seen_endpoint endpoints[MAX_SEEN];
static seen_participant participants[MAX_SEEN];
static int n_endpoints = 0, n_participants = 0;

static int same_guid(const dds_guid_t* a, const dds_guid_t* b) { return memcmp(a->v, b->v, sizeof a->v) == 0; }

static void take_endpoints(dds_entity_t rd, int writer) {
  void* ptrs[BATCH] = {NULL};
  dds_sample_info_t infos[BATCH];
  const int k = dds_take(rd, ptrs, infos, BATCH, BATCH);
  for (int i = 0; i < k; ++i) {
    const dds_builtintopic_endpoint_t* e = ptrs[i];
    if (!infos[i].valid_data || n_endpoints >= MAX_SEEN) continue;
    int known = 0;
    for (int j = 0; j < n_endpoints; ++j) known |= same_guid(&endpoints[j].key, &e->key);
    if (known) continue;
    seen_endpoint* s = &endpoints[n_endpoints++];
    s->key = e->key;
    s->participant = e->participant_key;
    s->writer = writer;
    snprintf(s->topic, sizeof s->topic, "%s", e->topic_name);
  }
  if (k > 0) dds_return_loan(rd, ptrs, k);
}

static void take_participants(dds_entity_t rd) {
  void* ptrs[BATCH] = {NULL};
  dds_sample_info_t infos[BATCH];
  const int k = dds_take(rd, ptrs, infos, BATCH, BATCH);
  for (int i = 0; i < k; ++i) {
    const dds_builtintopic_participant_t* p = ptrs[i];
    char* name = NULL;
    if (!infos[i].valid_data || n_participants >= MAX_SEEN || !dds_qget_entity_name(p->qos, &name)) continue;
    seen_participant* s = &participants[n_participants++];
    s->key = p->key;
    snprintf(s->name, sizeof s->name, "%s", name);
    dds_free(name);
  }
  if (k > 0) dds_return_loan(rd, ptrs, k);
}

static int list_endpoints(dds_domainid_t domain, double seconds) {
  const dds_entity_t p = must(dds_create_participant(domain, NULL, NULL), "participant");
  const dds_entity_t r_part = must(dds_create_reader(p, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, NULL, NULL), "reader");
  const dds_entity_t r_pub = must(dds_create_reader(p, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, NULL, NULL), "reader");
  const dds_entity_t r_sub = must(dds_create_reader(p, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, NULL, NULL), "reader");
  const dds_time_t end = dds_time() + (dds_time_t)(seconds * 1e9);
  while (dds_time() < end) {
    take_participants(r_part);
    take_endpoints(r_pub, 1);
    take_endpoints(r_sub, 0);
    dds_sleepfor(DDS_MSECS(20));
  }
  for (int i = 0; i < n_endpoints; ++i) {
    const char* name = NULL;
    for (int j = 0; j < n_participants; ++j) {
      if (same_guid(&participants[j].key, &endpoints[i].participant)) name = participants[j].name;
    }
    if (!name || strncmp(name, "talus", 5) != 0) continue;
    printf("%s %s %s\n", endpoints[i].writer ? "writer" : "reader", name, endpoints[i].topic);
  }
  dds_delete(p);
  return 0;
}

int main(int argc, char** argv) {
  if (argc == 2 && strcmp(argv[1], "--topics") == 0) {
    printf("%s\n%s\n%s\n%s\n", kSampleTopic, kStatusTopic, kRequestTopic, kResponseTopic);
    return 0;
  }
  if (argc == 4 && strcmp(argv[1], "--endpoints") == 0) {
    return list_endpoints((dds_domainid_t)atoi(argv[2]), atof(argv[3]));
  }
  if (argc != 3) {
    fprintf(stderr, "usage: talus-cyclone-probe <domain> <seconds of samples> | --topics | --endpoints <domain> <seconds>\n");
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const double seconds = atof(argv[2]);
  const dds_entity_t p = must(dds_create_participant(domain, NULL, NULL), "participant");

  /* QoS as config/fastdds_profiles.xml offers them: samples best effort, status reliable +
   * transient local, operator topics reliable. */
  dds_qos_t* be = qos(DDS_RELIABILITY_BEST_EFFORT, DDS_DURABILITY_VOLATILE, BATCH);
  dds_qos_t* rel = qos(DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_VOLATILE, BATCH);
  dds_qos_t* tl = qos(DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_TRANSIENT_LOCAL, BATCH);
  const dds_entity_t t_sample =
      must(dds_create_topic(p, &talus_msg_SensorSample_desc, kSampleTopic, NULL, NULL), "topic");
  const dds_entity_t t_status =
      must(dds_create_topic(p, &talus_msg_SafetyStatus_desc, kStatusTopic, NULL, NULL), "topic");
  const dds_entity_t t_req =
      must(dds_create_topic(p, &talus_msg_OperatorRequest_desc, kRequestTopic, NULL, NULL), "topic");
  const dds_entity_t t_resp =
      must(dds_create_topic(p, &talus_msg_OperatorResponse_desc, kResponseTopic, NULL, NULL), "topic");
  const dds_entity_t r_sample = must(dds_create_reader(p, t_sample, be, NULL), "reader");
  const dds_entity_t r_status = must(dds_create_reader(p, t_status, tl, NULL), "reader");
  const dds_entity_t r_resp = must(dds_create_reader(p, t_resp, rel, NULL), "reader");
  const dds_entity_t w_req = must(dds_create_writer(p, t_req, rel, NULL), "writer");

  static talus_msg_SensorSample samples[BATCH];
  static talus_msg_SafetyStatus statuses[BATCH];
  static talus_msg_OperatorResponse responses[BATCH];
  void* ptrs[BATCH];
  dds_sample_info_t infos[BATCH];

  /* 1. Sensor samples and safety status, decoded by Cyclone. */
  uint64_t n = 0, status_n = 0, last_seq = 0, out_of_order = 0, bad = 0;
  int state = -1;
  double heel = NAN;
  const dds_time_t end = dds_time() + (dds_time_t)(seconds * 1e9);
  while (dds_time() < end) {
    for (int i = 0; i < BATCH; ++i) ptrs[i] = &samples[i];
    int k = dds_take(r_sample, ptrs, infos, BATCH, BATCH);
    for (int i = 0; i < k; ++i) {
      if (!infos[i].valid_data) continue;
      const talus_msg_SensorSample* s = &samples[i];
      if (n && s->sequence_number <= last_seq) ++out_of_order;
      if (s->device_id != talus_msg_DEVICE_LEFT || s->device_kind != talus_msg_DEVICE_KIND_SERIES_ELASTIC ||
          !isfinite(s->heel_position_m) || fabs(s->heel_position_m) >= 0.086 || s->publish_time_ns <= 0) {
        ++bad;
      }
      last_seq = s->sequence_number;
      heel = s->heel_position_m;
      ++n;
    }
    for (int i = 0; i < BATCH; ++i) ptrs[i] = &statuses[i];
    k = dds_take(r_status, ptrs, infos, BATCH, BATCH);
    for (int i = 0; i < k; ++i) {
      if (!infos[i].valid_data) continue;
      state = (int)statuses[i].state;
      ++status_n;
    }
    dds_sleepfor(DDS_MSECS(2));
  }
  printf("sensor samples: %" PRIu64 " (last sequence %" PRIu64 ", heel %.5f m), out of order %" PRIu64
         ", implausible %" PRIu64 "; safety status: %" PRIu64 ", state %d\n",
         n, last_seq, heel, out_of_order, bad, status_n, state);
  check(n >= (uint64_t)(seconds * 200), "sensor samples arrive (at least 20 % of 1 kHz)");
  check(out_of_order == 0, "sequence numbers increase");
  check(bad == 0, "every sample decodes to a plausible left SEA sample");
  check(status_n > 0 && state == talus_msg_SAFETY_STATE_DISARMED, "safety status decodes: DISARMED");

  /* 2. An e-stop from Cyclone, answered by the supervisor. */
  dds_publication_matched_status_t pm;
  for (int i = 0; i < 500; ++i) {
    dds_get_publication_matched_status(w_req, &pm);
    if (pm.current_count > 0) break;
    dds_sleepfor(DDS_MSECS(10));
  }
  check(pm.current_count > 0, "the supervisor's request reader matched the Cyclone writer");
  char origin[64];
  snprintf(origin, sizeof origin, "cyclone-probe:%d", (int)getpid());
  talus_msg_OperatorRequest req;
  memset(&req, 0, sizeof req);
  req.request_id = 4242;
  req.publish_time_ns = dds_time();
  req.command = talus_msg_OPERATOR_ESTOP;
  strcpy(req.operator_id, "cyclone");
  strcpy(req.origin, origin);
  strcpy(req.reason, "another vendor's e-stop");
  must(dds_write(w_req, &req), "write request");

  int answered = 0, accepted = 0, resulting = -1;
  state = -1;
  const dds_time_t deadline = dds_time() + DDS_SECS(10);
  dds_time_t next_resend = dds_time() + DDS_MSECS(250);
  while (dds_time() < deadline && !(answered && state == talus_msg_SAFETY_STATE_ESTOPPED)) {
    /* As Talus's own tools do (docs/safety.md): the same request again every 250 ms until it is
     * answered. Discovery is asymmetric: this writer may see the supervisor's reader before that
     * reader knows this writer, and Fast DDS drops data from a writer it has not matched yet. */
    if (!answered && dds_time() >= next_resend) {
      must(dds_write(w_req, &req), "write request again");
      next_resend = dds_time() + DDS_MSECS(250);
    }
    for (int i = 0; i < BATCH; ++i) ptrs[i] = &responses[i];
    int k = dds_take(r_resp, ptrs, infos, BATCH, BATCH);
    for (int i = 0; i < k; ++i) {
      if (!infos[i].valid_data || responses[i].request_id != req.request_id || strcmp(responses[i].origin, origin)) continue;
      answered = 1;
      accepted = responses[i].accepted;
      resulting = (int)responses[i].resulting_state;
      printf("response: %s, state %d, \"%s\"\n", accepted ? "accepted" : "refused", resulting, responses[i].reason);
    }
    for (int i = 0; i < BATCH; ++i) ptrs[i] = &statuses[i];
    k = dds_take(r_status, ptrs, infos, BATCH, BATCH);
    for (int i = 0; i < k; ++i) {
      if (infos[i].valid_data) state = (int)statuses[i].state;
    }
    dds_sleepfor(DDS_MSECS(5));
  }
  check(answered && accepted && resulting == talus_msg_SAFETY_STATE_ESTOPPED,
        "the supervisor answered the e-stop: accepted, ESTOPPED");
  check(state == talus_msg_SAFETY_STATE_ESTOPPED, "safety status: ESTOPPED");

  dds_delete_qos(be);
  dds_delete_qos(rel);
  dds_delete_qos(tl);
  dds_delete(p);
  printf("%s\n", failures ? "INTEROP FAILED" : "interop ok");
  return failures ? 1 : 0;
}
