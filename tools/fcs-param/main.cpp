// fcs-param: read and set the run-time parameters of a running FCS loop (docs/PARAMETERS.md).
//   list / get KEY: the values in force, from fcs/parameter_value (each owning service publishes them).
//   set KEY=VALUE [--at-step K]: checked against the schema's type, unit and range here first (a bad
//   one: exit 2, nothing sent), then fcs/parameter_request -> the service owning the key checks it
//   against the run and answers on fcs/parameter_ack: scheduled (lockstep, --at-step K ahead),
//   applied (with the step it is in force from) or refused (with the reason).
//   Exit codes: 0 scheduled, applied or listed; 1 no service answered, or it refused; 2 bad arguments.
#include "fcs/cli.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/config/parameters.hpp"
#include "fcs/config/services.hpp"
#include "fcs/dds/bus.hpp"
#include "fcs/dds/topics.hpp"
#include "fcs/fault_args.hpp"
#include "fcs/io/json.hpp"
#include "fcs/node/parameters.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

namespace fcs::dds {
namespace {

using namespace std::chrono_literals;

struct Usage {
  std::string reason;
};

// How long fcs-param waits, and for what (--timeout-s, fault_settle_ms, fault_delivery_timeout_ms: the
// operator tools' waits of the services config; monitor.discovery_s: list's discovery window).
struct Waits {
  double timeout_s = 0.0;
  double settle_ms = 0.0;
  double delivery_ms = 0.0;
  double discovery_s = 0.0;
};

using fcs::io::json_string;

// A value as JSON: a number, a list of numbers or a string.
std::string json_value(const TunableValue& v) {
  return v.type == TunableValue::Type::kName ? json_string(v.name) : v.text();
}

const char* outcome_name(bus::ParameterOutcome o) {
  switch (o) {
    case bus::ParameterOutcome::PARAMETER_SCHEDULED:
      return "scheduled";
    case bus::ParameterOutcome::PARAMETER_APPLIED:
      return "applied";
    case bus::ParameterOutcome::PARAMETER_REFUSED:
      break;
  }
  return "refused";
}

// Without --run: the one run whose plant is on the domain (the plant answers for every run).
bool join_run(Bus& bus, EventQueue& events, const Waits& w) {
  if (bus.options().run != kAnyRun) return true;
  try {
    bus.set_run(find_run(bus, events, name::kPlant, w.timeout_s, w.settle_ms));
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "fcs-param: %s\n", e.what());
    return false;
  }
  return true;
}

Clock::time_point after_s(double s) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

// Publishes the request and waits for the owning service's answer. 0: scheduled or applied.
int set(const ParticipantOptions& p, const Waits& w, const bus::ParameterRequest& request, bool json) {
  EventQueue events;
  Bus bus(p, events);
  if (!join_run(bus, events, w)) return 1;
  std::optional<bus::ParameterAck> answer;
  bus.reader<bus::ParameterAck>(topic::kParameterAck, profile::kEventReader, {}, Dispatch::kQueued,
                                [&](const bus::ParameterAck& a, const SampleMeta&) {
                                  if (a.request_id == request.request_id) answer = a;
                                });
  auto& writer = bus.writer<bus::ParameterRequest>(topic::kParameterRequest, profile::kEventWriter, {});
  if (!writer.write(request))
    std::fprintf(stderr, "fcs-param: writing the request for %s failed\n", request.key.c_str());
  const auto until = after_s(w.timeout_s);
  while (!answer && Clock::now() < until) {
    EventQueue::Event e;
    if (events.pop_until(std::min(until, Clock::now() + 50ms), e)) e();
  }
  int rc = 0;
  if (!answer) {
    std::fprintf(stderr, "fcs-param: no service answered request %llu for %s on domain %d within %.1f s\n",
                 static_cast<unsigned long long>(request.request_id), request.key.c_str(), p.domain_id, w.timeout_s);
    rc = 1;
  } else {
    const bus::ParameterAck& a = *answer;
    const bool refused = a.outcome == bus::ParameterOutcome::PARAMETER_REFUSED;
    rc = refused ? 1 : 0;
    if (json) {
      std::printf(
          "{\"request_id\": %llu, \"key\": %s, \"service\": %s, \"outcome\": \"%s\", \"step\": %lld, "
          "\"sim_time_s\": %.17g, \"value\": %s, \"reason\": %s}\n",
          static_cast<unsigned long long>(a.request_id), json_string(a.key).c_str(), json_string(a.service).c_str(),
          outcome_name(a.outcome), static_cast<long long>(a.step), a.sim_time_s,
          json_value(node::tunable_value_of(a.setting)).c_str(), json_string(a.reason).c_str());
    } else if (refused) {
      std::fprintf(stderr, "fcs-param: %s refused %s: %s\n", a.service.c_str(), a.key.c_str(), a.reason.c_str());
    } else {
      std::printf("%s: %s by %s from step %lld (t = %.3f s): %s\n", a.key.c_str(), outcome_name(a.outcome),
                  a.service.c_str(), static_cast<long long>(a.step), a.sim_time_s, a.reason.c_str());
    }
  }
  std::fflush(stdout);
  if (!writer.wait_for_acknowledgments(std::chrono::milliseconds(std::llround(w.delivery_ms)))) {
    std::fprintf(stderr, "fcs-param: not every reader of fcs/parameter_request acknowledged it within %.0f ms\n",
                 w.delivery_ms);
  }
  bus.shutdown();
  events.close();
  return rc;
}

// The services of the run that read parameter requests (each announces its keys): all that any run
// has, or those discovered within the discovery window (a run without fdir) or the timeout.
std::vector<std::string> key_owners(Bus& bus, EventQueue& events, const Waits& w) {
  const auto until = after_s(std::min(w.timeout_s, w.discovery_s));
  const bus::TopicInfo& requests = bus::topic_info(topic::kParameterRequest);
  std::size_t possible = 0;
  for (const auto service : bus::kAllServiceNames) possible += requests.ever_consumed_by(service) ? 1 : 0;
  std::vector<std::string> owners;
  while (Clock::now() < until && owners.size() < possible) {
    EventQueue::Event e;
    if (events.pop_until(std::min(until, Clock::now() + 20ms), e)) e();
    owners.clear();
    for (const auto& who : bus.discovered()) {
      if (who.run != bus.options().run || who.role != role_name(Role::kService)) continue;
      if (requests.ever_consumed_by(who.name)) owners.push_back(who.name);
    }
  }
  return owners;
}

// The values in force (only `key` when given), in the order the services announced them: once the
// reader matched every owner of keys discovered in the run, what they announce within settle_ms.
int list(const ParticipantOptions& p, const Waits& w, const std::string& key, bool json) {
  EventQueue events;
  Bus bus(p, events);
  if (!join_run(bus, events, w)) return 1;
  std::vector<bus::ParameterValue> values;
  auto& reader = bus.reader<bus::ParameterValue>(topic::kParameterValue, profile::kParameterValueReader,
                                                 key_owners(bus, events, w), Dispatch::kQueued,
                                                 [&](const bus::ParameterValue& v, const SampleMeta&) {
                                                   if (!key.empty() && v.key != key) return;
                                                   for (bus::ParameterValue& x : values) {
                                                     if (x.key == v.key) {
                                                       x = v;
                                                       return;
                                                     }
                                                   }
                                                   values.push_back(v);
                                                 });
  const auto until = after_s(w.timeout_s);
  std::optional<Clock::time_point> settle;
  while (Clock::now() < until && !(settle && Clock::now() > *settle)) {
    EventQueue::Event e;
    if (events.pop_until(std::min(until, Clock::now() + 50ms), e)) e();
    if (reader.matched() && !values.empty() && !settle) settle = node::after_ms(Clock::now(), w.settle_ms);
  }
  bus.shutdown();
  events.close();
  if (values.empty()) {
    std::fprintf(stderr, "fcs-param: no service announced %s on domain %d within %.1f s\n",
                 key.empty() ? "its parameters" : key.c_str(), p.domain_id, w.timeout_s);
    return 1;
  }
  if (json) std::printf("[");
  for (std::size_t i = 0; i < values.size(); ++i) {
    const bus::ParameterValue& v = values[i];
    const TunableValue value = node::tunable_value_of(v.setting);
    if (json) {
      std::printf(
          "%s\n {\"key\": %s, \"service\": %s, \"value\": %s, \"unit\": %s, \"range\": %s, \"step\": %lld, "
          "\"request_id\": %llu}",
          i == 0 ? "" : ",", json_string(v.key).c_str(), json_string(v.service).c_str(), json_value(value).c_str(),
          json_string(value.unit).c_str(), json_string(v.range).c_str(), static_cast<long long>(v.step),
          static_cast<unsigned long long>(v.request_id));
    } else {
      const std::string since = v.step < 0 ? "since the start" : "since step " + std::to_string(v.step);
      std::printf("%-40s %-24s %-8s %-12s %-28s %s\n", v.key.c_str(), value.text().c_str(), value.unit.c_str(),
                  v.service.c_str(), v.range.c_str(), since.c_str());
    }
  }
  if (json) std::printf("\n]\n");
  std::fflush(stdout);
  return 0;
}

}  // namespace
}  // namespace fcs::dds

int main(int argc, char** argv) {
  using namespace fcs::dds;
  CLI::App app{"fcs-param: read and set the run-time parameters of a running FCS loop (docs/PARAMETERS.md)"};
  app.require_subcommand(1);
  std::string scenario = FCS_DEFAULT_SCENARIO;  // for the services config
  double timeout_s = 0.0;
  bool json = false;
  int domain = 0;
  std::string get_key, assignment;
  std::int64_t at_step = -1;
  ParticipantOptions participant = participant_options("fcs-param", 0, Role::kTool);
  participant.identity = "operator";  // its enclave in a keystore, unless --identity
  auto* list_cmd = app.add_subcommand("list", "print every run-time parameter of the run with its value in force");
  auto* get_cmd = app.add_subcommand("get", "print one parameter's value in force");
  auto* set_cmd = app.add_subcommand("set", "set a parameter; exits 0 once the service owning it accepts it");
  get_cmd->add_option("KEY", get_key, "the key, by its path from the scenario (controller.k1)")->required();
  set_cmd->add_option("KEY=VALUE", assignment, "controller.k1=2.5, allocator.weights_B=1,1,2,1,1, allocator=wls")
      ->required();
  set_cmd->add_option("--at-step", at_step,
                      "lockstep: the step from which it is in force (default: the next step, as in realtime)");
  for (auto* c : {list_cmd, get_cmd, set_cmd}) {
    c->add_option("--domain", domain, "DDS domain id (default: the services config's default_domain_id)");
    c->add_option("--scenario", scenario, "a scenario YAML beside the services config to use");
    c->add_option("--timeout-s", timeout_s,
                  "how long to wait for the services (s; default fault_ack_timeout_s of config/services.yaml)");
    c->add_flag("--json", json, "print JSON");
    add_network_options(*c, participant, true);  // without --run: the one run whose plant is on the domain
  }
  if (const auto code = fcs::tools::parse_command_line(app, argc, argv, "fcs-param")) return *code;
  try {
    const auto services = fcs::config::load_services_config(fcs::config::default_services_config_path(scenario));
    load_qos_profiles(services.qos_profiles_file);
    bool domain_given = false, timeout_given = false, run_given = std::getenv("FCS_RUN") != nullptr;
    for (auto* c : {list_cmd, get_cmd, set_cmd}) {
      domain_given = domain_given || c->count("--domain") > 0;
      timeout_given = timeout_given || c->count("--timeout-s") > 0;
      run_given = run_given || c->count("--run") > 0;
    }
    participant.domain_id = domain_given ? domain : services.default_domain_id;
    if (!timeout_given) timeout_s = services.fault_ack_timeout_s;
    if (!(timeout_s > 0.0)) throw Usage{"--timeout-s must be > 0"};
    participant.finds_run = !run_given;
    check_participant_options(participant);
    if (!run_given) participant.run = kAnyRun;  // narrowed to the one run there is (join_run)
    const Waits waits{timeout_s, services.fault_settle_ms, services.fault_delivery_timeout_ms,
                      services.monitor.discovery_s};
    if (list_cmd->parsed()) return list(participant, waits, "", json);
    if (get_cmd->parsed()) {
      if (!fcs::config::schema_key(get_key)) throw Usage{"unknown key '" + get_key + "'"};
      return list(participant, waits, get_key, json);
    }
    // set: the request is checked against the schema before anything joins the bus.
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0) throw Usage{"set takes KEY=VALUE, got '" + assignment + "'"};
    if (at_step < -1) throw Usage{"--at-step must be a step (>= 0), got " + std::to_string(at_step)};
    fcs::bus::ParameterRequest r;
    r.request_id = fcs::tools::new_command_id();
    r.key = assignment.substr(0, eq);
    const fcs::TunableValue value = fcs::config::tunable_value_of_text(r.key, assignment.substr(eq + 1));
    if (std::string why = fcs::config::check_tunable(r.key, value); !why.empty()) throw Usage{why};
    r.setting = fcs::node::setting_sample(value);
    r.at_step = at_step;
    return set(participant, waits, r, json);
  } catch (const Usage& u) {
    std::fprintf(stderr, "fcs-param: %s\n", u.reason.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs-param: %s\n", e.what());
    return 2;
  }
}
