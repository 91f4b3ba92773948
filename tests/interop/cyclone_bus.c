#include "cyclone_bus.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char* fcs_program = "fcs-cyclone";

const struct fcs_topic_info fcs_topics[FCS_TOPIC_COUNT] = {
    [FCS_AIRCRAFT_STATE] = {"fcs/aircraft_state", "aircraft_state", &fcs_msg_AircraftState_desc, true, false, false,
                            false},
    [FCS_REFERENCE] = {"fcs/reference", "reference", &fcs_msg_Reference_desc, true, false, false, false},
    [FCS_VIRTUAL_COMMAND] = {"fcs/virtual_command", "virtual_command", &fcs_msg_VirtualCommand_desc, true, false, true,
                             false},
    [FCS_SURFACE_COMMAND] = {"fcs/surface_command", "surface_command", &fcs_msg_SurfaceCommand_desc, true, false, false,
                             false},
    [FCS_SURFACE_STATE] = {"fcs/surface_state", "surface_state", &fcs_msg_SurfaceState_desc, true, false, false, false},
    [FCS_SURFACE_HEALTH] = {"fcs/surface_health", "surface_health", &fcs_msg_SurfaceHealth_desc, false, true, false,
                            true},
    [FCS_FAULT_COMMAND] = {"fcs/fault_command", "fault_command", &fcs_msg_FaultCommand_desc, false, true, false, true},
    [FCS_SERVICE_STATUS] = {"fcs/service_status", "service_status", &fcs_msg_ServiceStatus_desc, false, true, false,
                            true},
    [FCS_PARAMETER_REQUEST] = {"fcs/parameter_request", "parameter_request", &fcs_msg_ParameterRequest_desc, false,
                               true, false, false},
    [FCS_PARAMETER_ACK] = {"fcs/parameter_ack", "parameter_ack", &fcs_msg_ParameterAck_desc, false, true, false, false},
};

void fcs_die(const char* what, dds_return_t rc) {
  fprintf(stderr, "%s: %s: %s\n", fcs_program, what, rc < 0 ? dds_strretcode(rc) : "failed");
  exit(1);
}

dds_entity_t fcs_participant(int domain, const char* name) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_entity_name(qos, name);
  const dds_entity_t p = dds_create_participant((dds_domainid_t)domain, qos, NULL);
  dds_delete_qos(qos);
  if (p < 0) fcs_die("cannot create a participant (is CYCLONEDDS_URI valid?)", p);
  return p;
}

static dds_entity_t topic_of(dds_entity_t participant, enum fcs_topic_id id) {
  const dds_entity_t t = dds_create_topic(participant, fcs_topics[id].descriptor, fcs_topics[id].name, NULL, NULL);
  if (t < 0) fcs_die(fcs_topics[id].name, t);
  return t;
}

/* What every FCS endpoint of the topic has in common. Plain CDR (XCDR1) is the only data
 * representation Fast DDS 2.9 reads and writes: stated, not left to Cyclone's default. */
static const char* g_partition = NULL;
void fcs_set_partition(const char* partition) { g_partition = partition; }

/* The run's DDS partition: the one fcs_set_partition named, else as the FCS participants take it:
 * none for run "default" (or no FCS_RUN), else "fcs.run.<FCS_RUN>" (deploy/launch.sh exports
 * FCS_RUN). On a reader's or writer's QoS, Cyclone gives the partition to the implicit subscriber or
 * publisher it creates. */
static void set_run_partition(dds_qos_t* qos) {
  if (g_partition != NULL) {
    dds_qset_partition1(qos, g_partition);
    return;
  }
  const char* run = getenv("FCS_RUN");
  if (run == NULL || *run == '\0' || strcmp(run, "default") == 0) return;
  char partition[96];
  snprintf(partition, sizeof partition, "fcs.run.%s", run);
  dds_qset_partition1(qos, partition);
}

static dds_qos_t* common_qos(enum fcs_topic_id id) {
  const struct fcs_topic_info* t = &fcs_topics[id];
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, t->transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  if (t->exclusive_ownership) dds_qset_ownership(qos, DDS_OWNERSHIP_EXCLUSIVE);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  set_run_partition(qos);
  return qos;
}

dds_entity_t fcs_reader(dds_entity_t participant, enum fcs_topic_id id) {
  dds_qos_t* qos = common_qos(id);
  /* Liveliness and deadline stay at their defaults (automatic, infinite): what every writer offers
   * satisfies them, in lockstep and realtime alike. */
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t r = dds_create_reader(participant, topic_of(participant, id), qos, NULL);
  dds_delete_qos(qos);
  if (r < 0) fcs_die(fcs_topics[id].name, r);
  return r;
}

dds_entity_t fcs_writer(dds_entity_t participant, enum fcs_topic_id id) {
  dds_qos_t* qos = common_qos(id);
  /* The keyed topics keep the last sample per key, as the services' writers do; the requests the
   * last 256, as fcs-param's writer. */
  if (fcs_topics[id].transient_local) dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, fcs_topics[id].keyed ? 1 : 256);
  const dds_entity_t w = dds_create_writer(participant, topic_of(participant, id), qos, NULL);
  dds_delete_qos(qos);
  if (w < 0) fcs_die(fcs_topics[id].name, w);
  return w;
}

dds_entity_t fcs_waitset(dds_entity_t participant, const dds_entity_t* readers, int n) {
  const dds_entity_t waitset = dds_create_waitset(participant);
  if (waitset < 0) fcs_die("dds_create_waitset", waitset);
  for (int i = 0; i < n; ++i) {
    const dds_entity_t data = dds_create_readcondition(readers[i], DDS_ANY_STATE);
    if (data < 0) fcs_die("dds_create_readcondition", data);
    const dds_return_t rc = dds_waitset_attach(waitset, data, (dds_attach_t)i);
    if (rc < 0) fcs_die("dds_waitset_attach", rc);
  }
  return waitset;
}

bool fcs_final_status(const fcs_msg_ServiceStatus* s, const char* service) {
  return strcmp(s->service, service) == 0 &&
         (s->state == fcs_msg_SERVICE_FINISHED || s->state == fcs_msg_SERVICE_FAILED ||
          s->state == fcs_msg_SERVICE_STOPPED);
}

bool fcs_common_option(const char* option, const char* value, long* domain, const char** name, double* timeout_s) {
  if (strcmp(option, "--domain") == 0)
    *domain = fcs_arg_long(option, value);
  else if (strcmp(option, "--name") == 0)
    *name = value;
  else if (strcmp(option, "--timeout-s") == 0)
    *timeout_s = fcs_arg_double(option, value);
  else
    return false;
  return true;
}

long fcs_arg_long(const char* option, const char* value) {
  char* end = NULL;
  errno = 0;
  const long v = strtol(value, &end, 10);
  if (errno != 0 || end == value || *end != '\0') {
    fprintf(stderr, "%s: %s: expected a whole number, got '%s'\n", fcs_program, option, value);
    exit(2);
  }
  return v;
}

double fcs_arg_double(const char* option, const char* value) {
  char* end = NULL;
  errno = 0;
  const double v = strtod(value, &end); /* also "nan", "inf" */
  if (errno != 0 || end == value || *end != '\0') {
    fprintf(stderr, "%s: %s: expected a number, got '%s'\n", fcs_program, option, value);
    exit(2);
  }
  return v;
}
