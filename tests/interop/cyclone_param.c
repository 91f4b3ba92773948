/* fcs-cyclone-param: parameter requests from Cyclone DDS, past fcs-param's own checks. Once
 * --readers readers of fcs/parameter_request have matched (the services that own parameters),
 * publishes each --request on it, then prints every fcs/parameter_ack answering one of them until
 * the plant reports a final state. (Published before the services start, transient-local, the first
 * of several requests did not reach Fast DDS 2.9.1's late-joining readers.)
 *   fcs-cyclone-param --domain N [--name NAME] [--timeout-s S] [--readers K] --request SPEC [--request SPEC...]
 * SPEC: key=value pairs separated by commas; keys: id (> 0), key (the parameter), type (number,
 * integer, numbers, name, or the enum's number), value (a number, nan too), values (numbers
 * separated by ';'), name, unit, at_step (default -1: the next step). Values are taken as given:
 * refusing bad ones is the services' job.
 * Output, one line each:
 *   published key=K request_id=ID
 *   ack request_id=ID service=S key=K outcome=scheduled|applied|refused step=K reason=...
 *   final plant state=N
 * Exits 0 once the plant reports a final state (FINISHED, FAILED, STOPPED); 1 on timeout (default
 * 120 s); 2 on bad arguments. --readers defaults to 4 (plant, guidance, controller, allocator). */
#include "cyclone_bus.h"

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_REQUESTS 16
#define TAKE_BATCH 16

static const char* const types[] = {"number", "integer", "numbers", "name"};
static const char* const outcomes[] = {"scheduled", "applied", "refused"};

static void usage(void) {
  fprintf(stderr,
          "usage: %s --domain N [--name NAME] [--timeout-s S] [--readers K] --request SPEC [--request SPEC...]\n",
          fcs_program);
  exit(2);
}

/* Copies `value` into a bounded IDL string field, or exits 2 naming it. */
static void copy_bounded(char* field, size_t size, const char* key, const char* value) {
  if (strlen(value) >= size) {
    fprintf(stderr, "%s: --request: %s '%s' longer than its IDL bound\n", fcs_program, key, value);
    exit(2);
  }
  strcpy(field, value);
}

static fcs_msg_ParameterRequest parse_request(const char* spec) {
  fcs_msg_ParameterRequest r;
  memset(&r, 0, sizeof r);
  r.at_step = -1;
  char* copy = strdup(spec);
  for (char *save = NULL, *item = strtok_r(copy, ",", &save); item != NULL; item = strtok_r(NULL, ",", &save)) {
    char* eq = strchr(item, '=');
    if (eq == NULL) {
      fprintf(stderr, "%s: --request: '%s' is not key=value\n", fcs_program, item);
      exit(2);
    }
    *eq = '\0';
    const char *k = item, *v = eq + 1;
    if (strcmp(k, "id") == 0) {
      r.request_id = (uint64_t)fcs_arg_long(k, v);
    } else if (strcmp(k, "key") == 0) {
      copy_bounded(r.key, sizeof r.key, k, v);
    } else if (strcmp(k, "type") == 0) {
      int t = -1;
      for (int i = 0; i < 4; ++i)
        if (strcmp(v, types[i]) == 0) t = i;
      r.setting.type = (fcs_msg_ParameterType)(t >= 0 ? t : (int)fcs_arg_long(k, v));
    } else if (strcmp(k, "value") == 0) {
      r.setting.value = fcs_arg_double(k, v);
    } else if (strcmp(k, "values") == 0) {
      char* list = strdup(v);
      for (char *s2 = NULL, *x = strtok_r(list, ";", &s2); x != NULL && r.setting.count < 8;
           x = strtok_r(NULL, ";", &s2))
        r.setting.values[r.setting.count++] = fcs_arg_double(k, x);
      free(list);
    } else if (strcmp(k, "name") == 0) {
      copy_bounded(r.setting.name, sizeof r.setting.name, k, v);
    } else if (strcmp(k, "unit") == 0) {
      copy_bounded(r.setting.unit, sizeof r.setting.unit, k, v);
    } else if (strcmp(k, "at_step") == 0) {
      r.at_step = fcs_arg_long(k, v);
    } else {
      fprintf(stderr, "%s: --request: unknown key '%s'\n", fcs_program, k);
      exit(2);
    }
  }
  free(copy);
  if (r.key[0] == '\0' || r.request_id == 0) {
    fprintf(stderr, "%s: --request '%s': needs key= and id= (> 0)\n", fcs_program, spec);
    exit(2);
  }
  return r;
}

int main(int argc, char** argv) {
  fcs_program = "fcs-cyclone-param";
  long domain = -1;
  const char* name = "fcs-cyclone-param";
  double timeout_s = 120.0;
  long readers_wanted = 4;
  fcs_msg_ParameterRequest requests[MAX_REQUESTS];
  int n_requests = 0;
  for (int i = 1; i < argc; i += 2) {
    const char* a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : NULL;
    if (v == NULL) usage();
    if (fcs_common_option(a, v, &domain, &name, &timeout_s)) continue;
    if (strcmp(a, "--readers") == 0)
      readers_wanted = fcs_arg_long(a, v);
    else if (strcmp(a, "--request") == 0 && n_requests < MAX_REQUESTS)
      requests[n_requests++] = parse_request(v);
    else
      usage();
  }
  if (domain < 0 || n_requests == 0) usage();

  const dds_entity_t participant = fcs_participant((int)domain, name);
  const dds_entity_t acks = fcs_reader(participant, FCS_PARAMETER_ACK);
  const dds_entity_t status = fcs_reader(participant, FCS_SERVICE_STATUS);
  const dds_entity_t writer = fcs_writer(participant, FCS_PARAMETER_REQUEST);
  const dds_time_t deadline = dds_time() + (dds_duration_t)(timeout_s * 1e9);
  for (;;) {
    dds_publication_matched_status_t m;
    const dds_return_t rc = dds_get_publication_matched_status(writer, &m);
    if (rc < 0) fcs_die("dds_get_publication_matched_status", rc);
    if ((long)m.current_count >= readers_wanted) break;
    if (dds_time() >= deadline) {
      fprintf(stderr, "%s: %" PRIu32 " of %ld readers of fcs/parameter_request matched within %g s\n", fcs_program,
              m.current_count, readers_wanted, timeout_s);
      dds_delete(participant);
      return 1;
    }
    dds_sleepfor(DDS_MSECS(5));
  }
  for (int i = 0; i < n_requests; ++i) {
    const dds_return_t rc = dds_write(writer, &requests[i]);
    if (rc < 0) fcs_die("dds_write fcs/parameter_request", rc);
    printf("published key=%s request_id=%" PRIu64 "\n", requests[i].key, requests[i].request_id);
  }
  fflush(stdout);

  /* Wakes on any sample present in either reader (all are taken before waiting again). */
  const dds_entity_t readers[2] = {acks, status};
  const dds_entity_t waitset = fcs_waitset(participant, readers, 2);

  fcs_msg_ParameterAck a[TAKE_BATCH];
  fcs_msg_ServiceStatus s[TAKE_BATCH];
  void *ap[TAKE_BATCH], *sp[TAKE_BATCH];
  dds_sample_info_t info[TAKE_BATCH];
  for (int i = 0; i < TAKE_BATCH; ++i) {
    ap[i] = &a[i];
    sp[i] = &s[i];
  }
  for (;;) {
    dds_return_t n;
    while ((n = dds_take(acks, ap, info, TAKE_BATCH, TAKE_BATCH)) != 0) {
      if (n < 0) fcs_die("dds_take fcs/parameter_ack", n);
      for (dds_return_t i = 0; i < n; ++i) {
        if (!info[i].valid_data) continue;
        for (int r = 0; r < n_requests; ++r) {
          if (a[i].request_id != requests[r].request_id) continue;
          const int o = (int)a[i].outcome;
          printf("ack request_id=%" PRIu64 " service=%s key=%s outcome=%s step=%" PRId64 " reason=%s\n",
                 a[i].request_id, a[i].service, a[i].key, o >= 0 && o < 3 ? outcomes[o] : "?", a[i].step, a[i].reason);
        }
      }
      fflush(stdout);
    }
    while ((n = dds_take(status, sp, info, TAKE_BATCH, TAKE_BATCH)) != 0) {
      if (n < 0) fcs_die("dds_take fcs/service_status", n);
      for (dds_return_t i = 0; i < n; ++i) {
        const fcs_msg_ServiceStatus* x = &s[i];
        if (!info[i].valid_data || !fcs_final_status(x, "plant")) continue;
        printf("final plant state=%d\n", (int)x->state);
        fflush(stdout);
        dds_delete(participant);
        return 0;
      }
    }
    const dds_return_t woken = dds_waitset_wait_until(waitset, NULL, 0, deadline);
    if (woken < 0) fcs_die("dds_waitset_wait_until", woken);
    if (woken == 0 && dds_time() >= deadline) {
      fprintf(stderr, "%s: no final status of the plant within %g s\n", fcs_program, timeout_s);
      dds_delete(participant);
      return 1;
    }
  }
}
