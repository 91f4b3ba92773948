/* fcs-cyclone-fault: fault commands from Cyclone DDS. Publishes each --command on fcs/fault_command
 * (reliable, transient-local: an actuator_bank that starts later still gets them), then prints
 * actuator_bank's acknowledgements from fcs/surface_health and its final counters from
 * fcs/service_status.
 *   fcs-cyclone-fault --domain N [--name NAME] [--timeout-s S] --command SPEC [--command SPEC...]
 * SPEC: key=value pairs separated by commas; keys: surface, id, type (none, stuck, hardover, float,
 * loss_of_effectiveness, bias, rate_degradation, deadzone_growth, backlash_growth, oscillation, or
 * the enum's number), at_s, duration_s, angle_rad (stuck at that angle), direction (latched, upper,
 * lower), factor, bias_rad, growth_rad, mode (liquid, solid), amplitude_rad, frequency_hz. Values
 * are taken as given (nan too): refusing bad ones is actuator_bank's job.
 * Output, one line each:
 *   published surface=S command_id=ID
 *   ack surface=S command_id=ID refused=0|1 step=K detail=...   (first health sample echoing ID)
 *   final actuator_bank state=N rejected_non_finite=... (all seven counters)
 * Exits 0 once actuator_bank reports a final state (FINISHED, FAILED, STOPPED); 1 on timeout
 * (default 120 s); 2 on bad arguments. */
#include "cyclone_bus.h"

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_COMMANDS 16
#define TAKE_BATCH 16

static const char* const fault_types[] = {"none",
                                          "stuck",
                                          "hardover",
                                          "float",
                                          "loss_of_effectiveness",
                                          "bias",
                                          "rate_degradation",
                                          "deadzone_growth",
                                          "backlash_growth",
                                          "oscillation"};
static const char* const directions[] = {"latched", "upper", "lower"};
static const char* const modes[] = {"liquid", "solid"};

static void usage(void) {
  fprintf(stderr, "usage: %s --domain N [--name NAME] [--timeout-s S] --command SPEC [--command SPEC...]\n",
          fcs_program);
  exit(2);
}

/* A name of `names`, or a number (an enum value the IDL may not define). */
static int enum_value(const char* key, const char* value, const char* const* names, int count) {
  for (int i = 0; i < count; ++i)
    if (strcmp(value, names[i]) == 0) return i;
  return (int)fcs_arg_long(key, value);
}

static fcs_msg_FaultCommand parse_command(const char* spec) {
  fcs_msg_FaultCommand c;
  memset(&c, 0, sizeof c);
  char* copy = strdup(spec);
  for (char *save = NULL, *item = strtok_r(copy, ",", &save); item != NULL; item = strtok_r(NULL, ",", &save)) {
    char* eq = strchr(item, '=');
    if (eq == NULL) {
      fprintf(stderr, "%s: --command: '%s' is not key=value\n", fcs_program, item);
      exit(2);
    }
    *eq = '\0';
    const char *k = item, *v = eq + 1;
    if (strcmp(k, "surface") == 0) {
      /* Cyclone writes at most the IDL's bound (string<32>). */
      if (strlen(v) >= sizeof c.surface) {
        fprintf(stderr, "%s: --command: surface '%s' longer than its IDL bound\n", fcs_program, v);
        exit(2);
      }
      strcpy(c.surface, v);
    } else if (strcmp(k, "id") == 0)
      c.command_id = (uint64_t)fcs_arg_long(k, v);
    else if (strcmp(k, "type") == 0)
      c.type = (fcs_msg_FaultType)enum_value(k, v, fault_types, 10);
    else if (strcmp(k, "at_s") == 0)
      c.activation_time_s = fcs_arg_double(k, v);
    else if (strcmp(k, "duration_s") == 0)
      c.duration_s = fcs_arg_double(k, v);
    else if (strcmp(k, "angle_rad") == 0) {
      c.stuck_at_given_angle = true;
      c.stuck_angle_rad = fcs_arg_double(k, v);
    } else if (strcmp(k, "direction") == 0)
      c.hardover_direction = (fcs_msg_HardoverDirection)enum_value(k, v, directions, 3);
    else if (strcmp(k, "factor") == 0)
      c.factor = fcs_arg_double(k, v);
    else if (strcmp(k, "bias_rad") == 0)
      c.bias_rad = fcs_arg_double(k, v);
    else if (strcmp(k, "growth_rad") == 0)
      c.growth_rad = fcs_arg_double(k, v);
    else if (strcmp(k, "mode") == 0)
      c.oscillation_mode = (fcs_msg_OscillationMode)enum_value(k, v, modes, 2);
    else if (strcmp(k, "amplitude_rad") == 0)
      c.oscillation_amplitude_rad = fcs_arg_double(k, v);
    else if (strcmp(k, "frequency_hz") == 0)
      c.oscillation_frequency_hz = fcs_arg_double(k, v);
    else {
      fprintf(stderr, "%s: --command: unknown key '%s'\n", fcs_program, k);
      exit(2);
    }
  }
  free(copy);
  if (c.surface[0] == '\0' || c.command_id == 0) {
    fprintf(stderr, "%s: --command '%s': needs surface= and id= (> 0)\n", fcs_program, spec);
    exit(2);
  }
  return c;
}

int main(int argc, char** argv) {
  fcs_program = "fcs-cyclone-fault";
  long domain = -1;
  const char* name = "fcs-cyclone-fault";
  double timeout_s = 120.0;
  fcs_msg_FaultCommand commands[MAX_COMMANDS];
  bool acked[MAX_COMMANDS] = {false};
  int n_commands = 0;
  for (int i = 1; i < argc; i += 2) {
    const char* a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : NULL;
    if (v == NULL) usage();
    if (fcs_common_option(a, v, &domain, &name, &timeout_s)) continue;
    if (strcmp(a, "--command") == 0 && n_commands < MAX_COMMANDS)
      commands[n_commands++] = parse_command(v);
    else
      usage();
  }
  if (domain < 0 || n_commands == 0) usage();

  const dds_entity_t participant = fcs_participant((int)domain, name);
  const dds_entity_t health = fcs_reader(participant, FCS_SURFACE_HEALTH);
  const dds_entity_t status = fcs_reader(participant, FCS_SERVICE_STATUS);
  const dds_entity_t writer = fcs_writer(participant, FCS_FAULT_COMMAND);
  for (int i = 0; i < n_commands; ++i) {
    const dds_return_t rc = dds_write(writer, &commands[i]);
    if (rc < 0) fcs_die("dds_write fcs/fault_command", rc);
    printf("published surface=%s command_id=%" PRIu64 "\n", commands[i].surface, commands[i].command_id);
  }
  fflush(stdout);

  /* Wakes on any sample present in either reader (all are taken before waiting again). */
  const dds_entity_t readers[2] = {health, status};
  const dds_entity_t waitset = fcs_waitset(participant, readers, 2);

  const dds_time_t deadline = dds_time() + (dds_duration_t)(timeout_s * 1e9);
  fcs_msg_SurfaceHealth h[TAKE_BATCH];
  fcs_msg_ServiceStatus s[TAKE_BATCH];
  void *hp[TAKE_BATCH], *sp[TAKE_BATCH];
  dds_sample_info_t info[TAKE_BATCH];
  for (int i = 0; i < TAKE_BATCH; ++i) {
    hp[i] = &h[i];
    sp[i] = &s[i];
  }
  for (;;) {
    dds_return_t n;
    while ((n = dds_take(health, hp, info, TAKE_BATCH, TAKE_BATCH)) != 0) {
      if (n < 0) fcs_die("dds_take fcs/surface_health", n);
      for (dds_return_t i = 0; i < n; ++i) {
        if (!info[i].valid_data) continue;
        for (int c = 0; c < n_commands; ++c) {
          if (acked[c] || h[i].last_command_id != commands[c].command_id ||
              strcmp(h[i].surface, commands[c].surface) != 0)
            continue;
          acked[c] = true;
          printf("ack surface=%s command_id=%" PRIu64 " refused=%d step=%" PRId64 " detail=%s\n", h[i].surface,
                 h[i].last_command_id, h[i].last_command_refused ? 1 : 0, h[i].step, h[i].detail);
        }
      }
      fflush(stdout);
    }
    while ((n = dds_take(status, sp, info, TAKE_BATCH, TAKE_BATCH)) != 0) {
      if (n < 0) fcs_die("dds_take fcs/service_status", n);
      for (dds_return_t i = 0; i < n; ++i) {
        const fcs_msg_ServiceStatus* x = &s[i];
        if (!info[i].valid_data || !fcs_final_status(x, "actuator_bank")) continue;
        printf("final actuator_bank state=%d rejected_non_finite=%" PRIu64 " rejected_out_of_range=%" PRIu64
               " rejected_stale=%" PRIu64 " rejected_duplicate=%" PRIu64 " rejected_out_of_sequence=%" PRIu64
               " rejected_malformed=%" PRIu64 " rejected_unexpected_writer=%" PRIu64 "\n",
               (int)x->state, x->rejected_non_finite, x->rejected_out_of_range, x->rejected_stale,
               x->rejected_duplicate, x->rejected_out_of_sequence, x->rejected_malformed,
               x->rejected_unexpected_writer);
        fflush(stdout);
        dds_delete(participant);
        return 0;
      }
    }
    const dds_return_t woken = dds_waitset_wait_until(waitset, NULL, 0, deadline);
    if (woken < 0) fcs_die("dds_waitset_wait_until", woken);
    if (woken == 0 && dds_time() >= deadline) {
      fprintf(stderr, "%s: no final status of actuator_bank within %g s\n", fcs_program, timeout_s);
      dds_delete(participant);
      return 1;
    }
  }
}
