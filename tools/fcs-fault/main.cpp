// fcs-fault: inject, clear and list surface faults on a running FCS loop (SPEC §4).
//   inject/clear: validate locally (tools/fault-args, shared with fcs-bridge: the same validate_fault as
//   actuator_bank) -> fcs/fault_command -> wait for actuator_bank's acknowledgement on fcs/surface_health
//   (last_command_id == our command_id).
//   Exit codes: 0 acknowledged (or listed), 1 no actuator_bank answered / it refused, 2 bad arguments.
#include "fcs/cli.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/config/services.hpp"
#include "fcs/dds/bus.hpp"
#include "fcs/dds/topics.hpp"
#include "fcs/fault.hpp"
#include "fcs/fault_args.hpp"
#include "fcs/node/samples.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fcs::dds {
namespace {

using namespace std::chrono_literals;

struct Options {
  std::string scenario = FCS_DEFAULT_SCENARIO;  // for the surfaces' limits and the services config
  double timeout_s = 0.0;                       // --timeout-s; default: fault_ack_timeout_s of the services config
  bool all = false;
  tools::FaultArgs fault;  // --surface, --type and the fault's parameters
  ParticipantOptions participant =
      participant_options("fcs-fault", 0, Role::kTool);  // --interface, --peers, ..., --run
};

struct Usage {
  std::string reason;
};

void print_health(const msg::SurfaceHealth& h) {
  std::printf(
      "%-13s fault=%-21s command_id=%llu effectiveness=%.3f position_fixed=%d fixed_position_deg=%.3f "
      "position_deg=%.3f failsafe=%d step=%lld detail=%s\n",
      h.surface().c_str(), node::fault_type_msg_name(static_cast<bus::FaultType>(h.active_fault())),
      static_cast<unsigned long long>(h.fault_command_id()), h.effectiveness(), h.position_fixed() ? 1 : 0,
      h.fixed_position_rad() * kDegPerRad, h.position_rad() * kDegPerRad, h.failsafe() ? 1 : 0,
      static_cast<long long>(h.step()), h.detail().c_str());
  std::fflush(stdout);
}

// Without --run (p.run kAnyRun): the one run whose actuator_bank is on the domain, found on `bus`
// itself, so that its endpoints match every participant already discovered (an observer that
// records the command, too). Returns false (said why) when there is no such single run.
// How long fcs-fault waits, and for what (--timeout-s, fault_settle_ms, fault_delivery_timeout_ms).
struct Waits {
  double timeout_s = 0.0;
  double settle_ms = 0.0;
  double delivery_ms = 0.0;
};

bool join_run(Bus& bus, EventQueue& events, const Waits& w) {
  if (bus.options().run != kAnyRun) return true;
  try {
    bus.set_run(find_run(bus, events, name::kActuatorBank, w.timeout_s, w.settle_ms));
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "fcs-fault: %s\n", e.what());
    return false;
  }
  return true;
}

// Publishes the commands and waits for an acknowledgement of each. 0: all accepted.
int send(const ParticipantOptions& p, const Waits& w, const std::vector<bus::FaultCommand>& commands) {
  const int domain = p.domain_id;
  const double timeout_s = w.timeout_s;
  EventQueue events;
  Bus bus(p, events);
  if (!join_run(bus, events, w)) return 1;
  std::map<std::string, msg::SurfaceHealth> acks;  // surface -> its acknowledgement
  std::map<std::string, std::uint64_t> wanted;
  for (const auto& c : commands) wanted[c.surface] = c.command_id;
  bus.reader<msg::SurfaceHealth>(topic::kSurfaceHealth, profile::kSurfaceKeyedReader, {}, Dispatch::kQueued,
                                 [&](const msg::SurfaceHealth& h, const SampleMeta&) {
                                   const auto it = wanted.find(h.surface().to_string());
                                   if (it != wanted.end() && h.last_command_id() == it->second) acks[it->first] = h;
                                 });
  auto& writer = bus.writer<bus::FaultCommand>(topic::kFaultCommand, profile::kSurfaceKeyedWriter, {});
  for (const auto& c : commands) {
    if (!writer.write(c))
      std::fprintf(stderr, "fcs-fault: writing the fault command for %s failed\n", c.surface.c_str());
  }
  const auto until =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  while (acks.size() < wanted.size() && Clock::now() < until) {
    EventQueue::Event e;
    if (events.pop_until(std::min(until, Clock::now() + 50ms), e)) e();
  }
  int rc = 0;
  if (acks.empty()) {
    std::fprintf(stderr, "fcs-fault: no actuator_bank answered on domain %d within %.1f s\n", domain, timeout_s);
    rc = 1;
  } else {
    for (const auto& [surface, id] : wanted) {
      const auto it = acks.find(surface);
      if (it == acks.end()) {
        std::fprintf(stderr, "fcs-fault: %s: no acknowledgement of command %llu\n", surface.c_str(),
                     static_cast<unsigned long long>(id));
        rc = 1;
      } else if (it->second.last_command_refused()) {
        std::fprintf(stderr, "fcs-fault: %s: actuator_bank refused: %s\n", surface.c_str(),
                     it->second.detail().c_str());
        rc = 1;
      } else {
        std::printf("%s: acknowledged: %s\n", surface.c_str(), it->second.detail().c_str());
      }
    }
  }
  std::fflush(stdout);
  // Every matched reader (an observer recording the command too) has the samples before the
  // transient-local writer goes away with this process.
  if (!writer.wait_for_acknowledgments(std::chrono::milliseconds(std::llround(w.delivery_ms)))) {
    std::fprintf(stderr, "fcs-fault: not every reader of fcs/fault_command acknowledged the command within %.0f ms\n",
                 w.delivery_ms);
  }
  bus.shutdown();
  events.close();
  return rc;
}

int list(const ParticipantOptions& p, const Waits& w) {
  const int domain = p.domain_id;
  const double timeout_s = w.timeout_s;
  EventQueue events;
  Bus bus(p, events);
  if (!join_run(bus, events, w)) return 1;
  std::map<std::string, msg::SurfaceHealth> health;
  bus.reader<msg::SurfaceHealth>(
      topic::kSurfaceHealth, profile::kSurfaceKeyedReader, {}, Dispatch::kQueued,
      [&](const msg::SurfaceHealth& h, const SampleMeta&) { health[h.surface().to_string()] = h; });
  const auto until =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  std::optional<Clock::time_point> settle;
  while (Clock::now() < until && !(settle && Clock::now() > *settle)) {
    EventQueue::Event e;
    if (events.pop_until(std::min(until, Clock::now() + 50ms), e)) e();
    if (health.size() == kSurfaces && !settle) settle = fcs::node::after_ms(Clock::now(), w.settle_ms);
  }
  bus.shutdown();
  events.close();
  if (health.empty()) {
    std::fprintf(stderr, "fcs-fault: no actuator_bank answered on domain %d within %.1f s\n", domain, timeout_s);
    return 1;
  }
  for (const auto name : kSurfaceNames) {
    const auto it = health.find(std::string(name));
    if (it != health.end()) print_health(it->second);
  }
  return 0;
}

}  // namespace
}  // namespace fcs::dds

int main(int argc, char** argv) {
  using namespace fcs::dds;
  CLI::App app{"fcs-fault: inject, clear and list surface faults on a running FCS loop (SPEC §4)"};
  app.require_subcommand(1);
  Options o;
  int domain = 0;
  auto* inject =
      app.add_subcommand("inject", "inject a fault on one surface; exits 0 once actuator_bank acknowledges it");
  auto* clear = app.add_subcommand("clear", "clear the faults of a surface (or --all)");
  auto* list_cmd = app.add_subcommand("list", "print each surface's health");
  o.participant.identity = "operator";  // its enclave in a keystore, unless --identity
  for (auto* c : {inject, clear, list_cmd}) {
    c->add_option("--domain", domain, "DDS domain id (default: the services config's default_domain_id)");
    c->add_option("--scenario", o.scenario, "scenario YAML giving the surface limits and the services config");
    c->add_option("--timeout-s", o.timeout_s,
                  "how long to wait for actuator_bank (s; default fault_ack_timeout_s of config/services.yaml)");
    add_network_options(*c, o.participant, true);  // without --run: the one run whose actuator_bank is on the domain
  }
  inject->add_option("--surface", o.fault.surface, "surface name")->required();
  inject
      ->add_option("--type", o.fault.type,
                   "stuck|hardover|float|loss_of_effectiveness|bias|rate_degradation|deadzone_growth|backlash_growth|"
                   "oscillation")
      ->required();
  inject->add_option("--angle-deg", o.fault.angle_deg, "stuck: angle (deg); default the value at onset");
  inject->add_option("--direction", o.fault.direction, "hardover: latched|upper|lower");
  inject->add_option("--factor", o.fault.factor,
                     "loss_of_effectiveness: k in [0,1]; rate_degradation: fraction in (0,1]");
  inject->add_option("--bias-deg", o.fault.bias_deg, "bias: b (deg)");
  inject->add_option("--growth-deg", o.fault.growth_deg, "deadzone_growth/backlash_growth: added width (deg)");
  inject->add_option("--amplitude-deg", o.fault.amplitude_deg, "oscillation: amplitude (deg)");
  inject->add_option("--frequency-hz", o.fault.frequency_hz, "oscillation: frequency (Hz)");
  inject->add_option("--mode", o.fault.mode, "oscillation: liquid|solid");
  inject->add_option("--at-s", o.fault.at_s, "activation sim time (s)");
  inject->add_option("--duration-s", o.fault.duration_s, "duration (s); 0: until cleared");
  auto* surf = clear->add_option("--surface", o.fault.surface, "surface name");
  auto* all = clear->add_flag("--all", o.all, "every surface");
  surf->excludes(all);
  if (const auto code = fcs::tools::parse_command_line(app, argc, argv, "fcs-fault")) return *code;
  try {
    const fcs::Scenario scenario = fcs::config::load_scenario(o.scenario);
    const auto services = fcs::config::load_services_config(fcs::config::default_services_config_path(o.scenario));
    load_qos_profiles(services.qos_profiles_file);
    bool domain_given = false;
    for (auto* c : {inject, clear, list_cmd}) domain_given = domain_given || c->count("--domain") > 0;
    if (!domain_given) domain = services.default_domain_id;
    bool timeout_given = false;
    for (auto* c : {inject, clear, list_cmd}) timeout_given = timeout_given || c->count("--timeout-s") > 0;
    if (!timeout_given) o.timeout_s = services.fault_ack_timeout_s;
    if (!(o.timeout_s > 0.0)) throw Usage{"--timeout-s must be > 0"};
    o.participant.domain_id = domain;
    bool run_given = false;
    for (auto* c : {inject, clear, list_cmd}) run_given = run_given || c->count("--run") > 0;
    run_given = run_given || std::getenv("FCS_RUN") != nullptr;
    o.participant.finds_run = !run_given;
    check_participant_options(o.participant);
    // The command is checked before anything joins the bus.
    std::vector<fcs::bus::FaultCommand> commands;
    const std::uint64_t id = fcs::tools::new_command_id();
    if (clear->parsed()) {
      if (!o.all && o.fault.surface.empty()) throw Usage{"clear needs --surface NAME or --all"};
      commands = fcs::tools::clear_commands(o.fault.surface, o.all, id);
    } else if (inject->parsed()) {
      o.fault.direction_given = inject->count("--direction") > 0;
      o.fault.mode_given = inject->count("--mode") > 0;
      commands.push_back(fcs::tools::inject_command(o.fault, scenario.aircraft.limits, id));
    }
    if (!run_given) o.participant.run = kAnyRun;  // narrowed to the one run there is (join_run)
    const Waits waits{o.timeout_s, services.fault_settle_ms, services.fault_delivery_timeout_ms};
    if (list_cmd->parsed()) return list(o.participant, waits);
    return send(o.participant, waits, commands);
  } catch (const Usage& u) {
    std::fprintf(stderr, "fcs-fault: %s\n", u.reason.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs-fault: %s\n", fcs::tools::with_scenario_hint(e.what(), o.scenario).c_str());
    return 2;
  }
}
