/* fcs-cyclone-observer: a Cyclone DDS reader of every FCS topic. Each sample goes to
 * OUT/<topic>.csv as decoded (doubles with 17 significant digits, so that they read back exactly),
 * for check_observed.py to compare with the run's trace.csv.
 *   fcs-cyclone-observer --domain N --out DIR [--name NAME] [--partition P] [--timeout-s S]
 * Prints "observing" once every reader exists. Exits 0 once every loop topic and fcs/service_status
 * has had a writer and every writer it matched is gone again (the run is over and the services have
 * deleted their endpoints); 1 when that has not happened within S seconds (default 120); 2 on bad
 * arguments. NAME (default fcs-cyclone-observer) is the participant name the services see:
 * "fcs-record" makes it the recorder that deploy/launch.sh --await-recorder waits for. P is the DDS
 * partition of its readers (a launched run's: fcs.run.<DIR/run_id>); without it, the run FCS_RUN names. */
#include "cyclone_bus.h"

#include <inttypes.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TAKE_BATCH 64

static volatile sig_atomic_t g_stop = 0;
static void on_signal(int sig) {
  (void)sig;
  g_stop = 1;
}

static void doubles(FILE* f, const double* v, int n) {
  for (int i = 0; i < n; ++i) fprintf(f, ",%.17g", v[i]);
}
static void bools(FILE* f, const bool* v, int n) {
  for (int i = 0; i < n; ++i) fprintf(f, ",%d", v[i] ? 1 : 0);
}
/* Strings are the last column or quoted: they may hold commas. */
static void quoted(FILE* f, const char* s) {
  fputs(",\"", f);
  for (; *s != '\0'; ++s) {
    if (*s == '"') fputc('"', f);
    fputc(*s, f);
  }
  fputc('"', f);
}

static const char* const headers[FCS_OBSERVED_COUNT] = {
    [FCS_AIRCRAFT_STATE] = "step,sim_time_s,x0,x1,x2,x3,x4,publish_time_ns",
    [FCS_REFERENCE] = "step,sim_time_s,r0,r1,r2",
    [FCS_VIRTUAL_COMMAND] =
        "step,sim_time_s,v0,v1,v2,v_linear0,v_linear1,v_linear2,v_nn0,v_nn1,v_nn2,"
        "v_robust0,v_robust1,v_robust2,eta0,eta1,eta2,xr0,xr1,xr2,xr3,xr4,weight_norm,r0,r1,r2",
    [FCS_SURFACE_COMMAND] =
        "step,sim_time_s,u0,u1,u2,u3,u4,allocation_error,sat0,sat1,sat2,sat3,sat4,"
        "r0,r1,r2,v0,v1,v2",
    [FCS_SURFACE_STATE] =
        "step,sim_time_s,gamma0,gamma1,gamma2,gamma3,gamma4,failsafe,eff0,eff1,eff2,eff3,eff4,"
        "fixed0,fixed1,fixed2,fixed3,fixed4,fixed_pos0,fixed_pos1,fixed_pos2,fixed_pos3,fixed_pos4,"
        "r0,r1,r2,v0,v1,v2,u0,u1,u2,u3,u4",
    [FCS_SURFACE_HEALTH] =
        "surface,step,sim_time_s,active_fault,fault_command_id,effectiveness,position_fixed,"
        "fixed_position_rad,failsafe,failsafe_position_rad,position_rad,last_command_id,"
        "last_command_refused,detail",
    [FCS_FAULT_COMMAND] =
        "surface,command_id,type,activation_time_s,duration_s,stuck_at_given_angle,stuck_angle_rad,"
        "hardover_direction,factor,bias_rad,growth_rad,oscillation_mode,oscillation_amplitude_rad,"
        "oscillation_frequency_hz",
    [FCS_SERVICE_STATUS] =
        "service,state,mode,deadline_misses_requested,deadline_misses_offered,rejected_non_finite,"
        "rejected_out_of_range,rejected_stale,rejected_duplicate,rejected_out_of_sequence,"
        "rejected_malformed,rejected_unexpected_writer,steps_processed,last_step,last_sim_time_s,"
        "detail",
};

static void write_row(FILE* f, enum fcs_topic_id id, const void* sample) {
  switch (id) {
    case FCS_AIRCRAFT_STATE: {
      const fcs_msg_AircraftState* s = sample;
      fprintf(f, "%" PRId64 ",%.17g", s->step, s->sim_time_s);
      doubles(f, s->x, 5);
      fprintf(f, ",%" PRId64, s->publish_time_ns);
      break;
    }
    case FCS_REFERENCE: {
      const fcs_msg_Reference* s = sample;
      fprintf(f, "%" PRId64 ",%.17g", s->step, s->sim_time_s);
      doubles(f, s->r, 3);
      break;
    }
    case FCS_VIRTUAL_COMMAND: {
      const fcs_msg_VirtualCommand* s = sample;
      fprintf(f, "%" PRId64 ",%.17g", s->step, s->sim_time_s);
      doubles(f, s->v, 3);
      doubles(f, s->v_linear, 3);
      doubles(f, s->v_nn, 3);
      doubles(f, s->v_robust, 3);
      doubles(f, s->eta, 3);
      doubles(f, s->reference_state, 5);
      doubles(f, &s->weight_norm, 1);
      doubles(f, s->r, 3);
      break;
    }
    case FCS_SURFACE_COMMAND: {
      const fcs_msg_SurfaceCommand* s = sample;
      fprintf(f, "%" PRId64 ",%.17g", s->step, s->sim_time_s);
      doubles(f, s->u, 5);
      doubles(f, &s->allocation_error, 1);
      bools(f, s->saturated, 5);
      doubles(f, s->r, 3);
      doubles(f, s->v, 3);
      break;
    }
    case FCS_SURFACE_STATE: {
      const fcs_msg_SurfaceState* s = sample;
      fprintf(f, "%" PRId64 ",%.17g", s->step, s->sim_time_s);
      doubles(f, s->gamma, 5);
      bools(f, &s->failsafe, 1);
      doubles(f, s->effectiveness, 5);
      bools(f, s->position_fixed, 5);
      doubles(f, s->fixed_position_rad, 5);
      doubles(f, s->r, 3);
      doubles(f, s->v, 3);
      doubles(f, s->u, 5);
      break;
    }
    case FCS_SURFACE_HEALTH: {
      const fcs_msg_SurfaceHealth* s = sample;
      fprintf(f, "%s,%" PRId64 ",%.17g,%d,%" PRIu64, s->surface, s->step, s->sim_time_s, (int)s->active_fault,
              s->fault_command_id);
      doubles(f, &s->effectiveness, 1);
      bools(f, &s->position_fixed, 1);
      doubles(f, &s->fixed_position_rad, 1);
      bools(f, &s->failsafe, 1);
      doubles(f, &s->failsafe_position_rad, 1);
      doubles(f, &s->position_rad, 1);
      fprintf(f, ",%" PRIu64 ",%d", s->last_command_id, s->last_command_refused ? 1 : 0);
      quoted(f, s->detail);
      break;
    }
    case FCS_FAULT_COMMAND: {
      const fcs_msg_FaultCommand* s = sample;
      fprintf(f, "%s,%" PRIu64 ",%d", s->surface, s->command_id, (int)s->type);
      doubles(f, &s->activation_time_s, 1);
      doubles(f, &s->duration_s, 1);
      bools(f, &s->stuck_at_given_angle, 1);
      doubles(f, &s->stuck_angle_rad, 1);
      fprintf(f, ",%d", (int)s->hardover_direction);
      doubles(f, &s->factor, 1);
      doubles(f, &s->bias_rad, 1);
      doubles(f, &s->growth_rad, 1);
      fprintf(f, ",%d", (int)s->oscillation_mode);
      doubles(f, &s->oscillation_amplitude_rad, 1);
      doubles(f, &s->oscillation_frequency_hz, 1);
      break;
    }
    case FCS_SERVICE_STATUS: {
      const fcs_msg_ServiceStatus* s = sample;
      fprintf(f,
              "%s,%d,%s,%" PRIu64 ",%" PRIu64 ",%" PRIu64 ",%" PRIu64 ",%" PRIu64 ",%" PRIu64 ",%" PRIu64 ",%" PRIu64
              ",%" PRIu64 ",%" PRIu64 ",%" PRId64,
              s->service, (int)s->state, s->mode, s->deadline_misses_requested, s->deadline_misses_offered,
              s->rejected_non_finite, s->rejected_out_of_range, s->rejected_stale, s->rejected_duplicate,
              s->rejected_out_of_sequence, s->rejected_malformed, s->rejected_unexpected_writer,
              s->loop.steps_processed, s->loop.last_step);
      doubles(f, &s->loop.last_sim_time_s, 1);
      quoted(f, s->detail);
      break;
    }
    case FCS_PARAMETER_REQUEST:
    case FCS_PARAMETER_ACK:
    case FCS_TOPIC_COUNT:
      break;
  }
  fputc('\n', f);
}

struct observed {
  dds_entity_t reader;
  FILE* out;
  void* buffer; /* TAKE_BATCH samples */
  uint64_t samples;
  uint32_t writers_seen; /* total_count of the subscription-matched status */
  uint32_t writers_now;
};

static void take_all(struct observed* o, enum fcs_topic_id id) {
  const size_t size = fcs_topics[id].descriptor->m_size;
  void* ptrs[TAKE_BATCH];
  dds_sample_info_t infos[TAKE_BATCH];
  for (int i = 0; i < TAKE_BATCH; ++i) ptrs[i] = (char*)o->buffer + (size_t)i * size;
  for (;;) {
    const dds_return_t n = dds_take(o->reader, ptrs, infos, TAKE_BATCH, TAKE_BATCH);
    if (n < 0) fcs_die("dds_take", n);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue; /* instance disposed or unregistered: no sample */
      write_row(o->out, id, ptrs[i]);
      ++o->samples;
    }
    if (n < TAKE_BATCH) return;
  }
}

static void update_matches(struct observed* o, enum fcs_topic_id id) {
  dds_subscription_matched_status_t st;
  const dds_return_t rc = dds_get_subscription_matched_status(o->reader, &st);
  if (rc < 0) fcs_die("dds_get_subscription_matched_status", rc);
  if (st.total_count > o->writers_seen)
    printf("matched %s writers=%" PRIu32 "\n", fcs_topics[id].name, st.current_count);
  o->writers_seen = st.total_count;
  o->writers_now = st.current_count;
}

/* Every loop topic and the status topic had writers, and no writer of any topic is left. */
static bool run_over(const struct observed* obs) {
  for (int id = 0; id < FCS_OBSERVED_COUNT; ++id) {
    const bool required = fcs_topics[id].loop || id == FCS_SERVICE_STATUS;
    if (required && obs[id].writers_seen == 0) return false;
    if (obs[id].writers_now > 0) return false;
  }
  return true;
}

int main(int argc, char** argv) {
  fcs_program = "fcs-cyclone-observer";
  long domain = -1;
  const char* out_dir = NULL;
  const char* name = "fcs-cyclone-observer";
  double timeout_s = 120.0;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : NULL;
    if (v != NULL && strcmp(a, "--domain") == 0)
      domain = fcs_arg_long(a, v);
    else if (v != NULL && strcmp(a, "--out") == 0)
      out_dir = v;
    else if (v != NULL && strcmp(a, "--name") == 0)
      name = v;
    else if (v != NULL && strcmp(a, "--timeout-s") == 0)
      timeout_s = fcs_arg_double(a, v);
    else if (v != NULL && strcmp(a, "--partition") == 0)
      fcs_set_partition(v);
    else {
      fprintf(stderr, "usage: %s --domain N --out DIR [--name NAME] [--partition P] [--timeout-s S]\n", fcs_program);
      return 2;
    }
    ++i;
  }
  if (domain < 0 || out_dir == NULL) {
    fprintf(stderr, "usage: %s --domain N --out DIR [--name NAME] [--partition P] [--timeout-s S]\n", fcs_program);
    return 2;
  }
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);

  const dds_entity_t participant = fcs_participant((int)domain, name);
  const dds_entity_t waitset = dds_create_waitset(participant);
  if (waitset < 0) fcs_die("dds_create_waitset", waitset);
  struct observed obs[FCS_OBSERVED_COUNT];
  memset(obs, 0, sizeof obs);
  for (int id = 0; id < FCS_OBSERVED_COUNT; ++id) {
    struct observed* o = &obs[id];
    char path[4096];
    snprintf(path, sizeof path, "%s/%s.csv", out_dir, fcs_topics[id].file_stem);
    o->out = fopen(path, "w");
    if (o->out == NULL) {
      perror(path);
      return 1;
    }
    fprintf(o->out, "%s\n", headers[id]);
    o->buffer = calloc(TAKE_BATCH, fcs_topics[id].descriptor->m_size);
    if (o->buffer == NULL) fcs_die("out of memory", 0);
    o->reader = fcs_reader(participant, (enum fcs_topic_id)id);
    /* Wakes the waitset on data and on writers matching or leaving. */
    dds_return_t rc = dds_set_status_mask(o->reader, DDS_DATA_AVAILABLE_STATUS | DDS_SUBSCRIPTION_MATCHED_STATUS);
    if (rc < 0) fcs_die("dds_set_status_mask", rc);
    rc = dds_waitset_attach(waitset, o->reader, (dds_attach_t)id);
    if (rc < 0) fcs_die("dds_waitset_attach", rc);
  }
  printf("observing domain %ld as %s\n", domain, name);
  fflush(stdout);

  const dds_time_t deadline = dds_time() + (dds_duration_t)(timeout_s * 1e9);
  int rc = 1;
  while (!g_stop) {
    const dds_return_t woken = dds_waitset_wait_until(waitset, NULL, 0, deadline);
    if (woken < 0) fcs_die("dds_waitset_wait_until", woken);
    for (int id = 0; id < FCS_OBSERVED_COUNT; ++id) {
      uint32_t status = 0;
      dds_take_status(obs[id].reader, &status, DDS_DATA_AVAILABLE_STATUS | DDS_SUBSCRIPTION_MATCHED_STATUS);
      take_all(&obs[id], (enum fcs_topic_id)id);
      update_matches(&obs[id], (enum fcs_topic_id)id);
    }
    if (run_over(obs)) {
      rc = 0;
      break;
    }
    if (woken == 0 && dds_time() >= deadline) {
      fprintf(stderr, "%s: the run did not end within %g s\n", fcs_program, timeout_s);
      break;
    }
  }
  if (g_stop) fprintf(stderr, "%s: interrupted\n", fcs_program);
  for (int id = 0; id < FCS_OBSERVED_COUNT; ++id) {
    printf("topic %s samples=%" PRIu64 " writers_matched=%" PRIu32 "\n", fcs_topics[id].name, obs[id].samples,
           obs[id].writers_seen);
    fclose(obs[id].out);
    free(obs[id].buffer);
  }
  fflush(stdout);
  dds_delete(participant);
  return g_stop ? 1 : rc;
}
