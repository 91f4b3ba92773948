// The tables of fcs/config/schema.hpp, one per file kind of fcs_config: each key with its type,
// unit, range, presence, meaning and the field it fills. The order of the keys is the order in
// which error messages list the keys known in a mapping.
#include "fcs/bus/bus_table.hpp"
#include "fcs/config/bridge.hpp"
#include "fcs/config/inventory.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/config/services.hpp"
#include "fcs/fdir.hpp"
#include "fcs/node/fields.hpp"
#include "fcs/types.hpp"
#include "table.hpp"

namespace fcs::config::schema::table {

namespace {

using detail::field;
using detail::lens;
using detail::preset_into;

std::vector<std::string> state_names() { return {kStateNames.begin(), kStateNames.end()}; }

// ---------------------------------------------------------------- config/services.yaml

std::vector<Key> services_top_keys() {
  const auto at = [](auto member) { return field(member); };
  return {
      file("qos_profiles_file", "QoS profile file")
          .means("the Fast DDS QoS profile XML (reliability, history, deadlines, the liveliness "
                 "lease), relative to this file; FASTRTPS_DEFAULT_PROFILES_FILE overrides it")
          .to(at(&ServicesConfig::qos_profiles_file)),
      whole("default_domain_id", 0, 232)
          .means("DDS domain id when --domain is not given (the RTPS port mapping runs "
                 "out above 232)")
          .to(at(&ServicesConfig::default_domain_id)),
      number("status_period_ms", "ms")
          .greater(0)
          .means("service_status publishing period; it also asserts "
                 "liveliness (the lease is in the QoS XML)")
          .to(at(&ServicesConfig::status_period_ms)),
      number("match_timeout_s", "s")
          .greater(0)
          .means("startup: every endpoint matched and every service READY "
                 "within this")
          .to(at(&ServicesConfig::match_timeout_s)),
      number("lockstep_step_timeout_ms", "ms")
          .greater(0)
          .means("lockstep: a step not complete by then is a stall "
                 "(the plant exits 3)")
          .to(at(&ServicesConfig::lockstep_step_timeout_ms)),
      number("finish_timeout_ms", "ms")
          .greater(0)
          .means("plant: how long to wait for every service to answer "
                 "FINISHED")
          .to(at(&ServicesConfig::finish_timeout_ms)),
      number("final_status_ack_timeout_ms", "ms")
          .greater(0)
          .means("a service's last status: how long to wait for "
                 "the others to acknowledge it")
          .to(at(&ServicesConfig::final_status_ack_timeout_ms)),
      number("failsafe_hold_ms", "ms")
          .at_least(0)
          .means("actuator_bank: hold the last command this long after a "
                 "missed surface_command deadline, then slew to the "
                 "fail-safe positions")
          .to(at(&ServicesConfig::failsafe_hold_ms)),
      number("fault_ack_timeout_s", "s")
          .greater(0)
          .means("fcs-fault: how long to wait for actuator_bank's "
                 "acknowledgement")
          .to(at(&ServicesConfig::fault_ack_timeout_s)),
      number("fault_settle_ms", "ms")
          .at_least(0)
          .optional("300")
          .means("fcs-fault: once the first actuator_bank (or every surface's health) is seen, how long it listens "
                 "for more before it decides (which run, what to list)")
          .to(at(&ServicesConfig::fault_settle_ms)),
      number("fault_delivery_timeout_ms", "ms")
          .greater(0)
          .optional("1000")
          .means("fcs-fault: how long it waits for every reader of fcs/fault_command (observers too) to "
                 "acknowledge the command before it exits")
          .to(at(&ServicesConfig::fault_delivery_timeout_ms)),
      whole("rejection_log_limit", 0)
          .means("per topic and reason: rejected samples are logged one by one up to "
                 "this many, then only counted")
          .to(at(&ServicesConfig::rejection_log_limit)),
      whole("input_gap_log_limit", 0)
          .means("realtime, per input topic: gaps (a deadline missed, then the return) "
                 "are logged one by one up to this many, then only counted")
          .to(at(&ServicesConfig::input_gap_log_limit)),
      whole("input_gap_event_limit", 0)
          .means("realtime, per input topic: the first this many of the logged gaps also go out "
                 "on fcs/event (input_lost, input_returned)")
          .to(at(&ServicesConfig::input_gap_event_limit)),
      number("silence_confirm_ms", "ms")
          .at_least(0)
          .means("a peer's service_status lease lapsed: it is declared "
                 "silent only if not back within this")
          .to(at(&ServicesConfig::silence_confirm_ms)),
      number("surface_state_hold_after_ms", "ms")
          .at_least(0)
          .means("allocator, realtime: surface_state missing "
                 "this long (actuator_bank lost, not late) -> "
                 "repeat the command the surfaces last answered")
          .to(at(&ServicesConfig::surface_state_hold_after_ms)),
      whole("realtime_fifo_priority", 0, 99)
          .means("realtime mode: every thread of a service runs SCHED_FIFO at "
                 "this priority (0: the normal scheduler); needs root or "
                 "CAP_SYS_NICE, else the service says so and runs normally")
          .to(at(&ServicesConfig::realtime_fifo_priority)),
  };
}

std::vector<Key> services_section_keys() {
  const auto limits = field(&ServicesConfig::limits);
  const auto controller = field(&ServicesConfig::controller);
  const auto launch = field(&ServicesConfig::launch);
  const auto monitor = field(&ServicesConfig::monitor);
  const auto statistics = field(&ServicesConfig::statistics);
  const auto refly = field(&ServicesConfig::refly);
  return {
      section("sample_limits").means("a loop sample beyond these is rejected as out of range"),
      number("sample_limits.angle_abs_max_rad", "rad")
          .greater(0)
          .means("alpha, beta, alpha_ref, beta_ref, u, gamma")
          .to(limits.then(&SampleLimits::angle_abs_max_rad)),
      number("sample_limits.rate_abs_max_rad_s", "rad/s")
          .greater(0)
          .means("p, q, r, p_ref")
          .to(limits.then(&SampleLimits::rate_abs_max_rad_s)),
      number("sample_limits.angular_acceleration_abs_max_rad_s2", "rad/s^2")
          .greater(0)
          .means("v, v_L, v_N, "
                 "v_Delta")
          .to(limits.then(&SampleLimits::angular_acceleration_abs_max_rad_s2)),
      section("controller").means("fcs-controller and its hot standby (deploy/launch.sh --standby-controller)"),
      whole("controller.ownership_strength_primary", 1)
          .means("the primary's ownership strength on "
                 "fcs/virtual_command (EXCLUSIVE: readers take the "
                 "live writer of the highest strength); >= 1, so that "
                 "a writer left at the DDS default 0 outranks neither")
          .to(controller.then(&ControllerRedundancy::ownership_strength_primary)),
      whole("controller.ownership_strength_standby", 1)
          .means("the hot standby's ownership strength")
          .to(controller.then(&ControllerRedundancy::ownership_strength_standby)),
      whole("controller.weight_log_period_steps", 1, kMaxInteger, "steps")
          .means("both instances log ||W_hat|| and v at every step that is a multiple of this (the shadow check)")
          .to(controller.then(&ControllerRedundancy::weight_log_period_steps)),
      section("launch").means("deploy/launch.sh's own timing (it asks `fcs-config get services` for these)"),
      number("launch.exit_timeout_s", "s")
          .greater(0)
          .means("after the plant exits, how long the others get to "
                 "exit on their own")
          .to(launch.then(&LaunchTimings::exit_timeout_s)),
      number("launch.stop_timeout_s", "s")
          .greater(0)
          .means("after SIGTERM, how long before SIGKILL")
          .to(launch.then(&LaunchTimings::stop_timeout_s)),
      number("launch.discovery_server_start_timeout_s", "s")
          .greater(0)
          .optional("5")
          .means("--hosts with a discovery server: how long the server gets to report it is running")
          .to(launch.then(&LaunchTimings::discovery_server_start_timeout_s)),
      whole("launch.restart_limit", 0, 100)
          .optional("3")
          .means("realtime: how many times in one run a service other than the plant that dies is restarted "
                 "(0: never, as with --no-restart)")
          .to(launch.then(&LaunchTimings::restart_limit)),
      number("launch.restart_backoff_ms", "ms")
          .at_least(0)
          .optional("200")
          .means("realtime: how long after a service's death its first restart comes; each further restart of "
                 "it waits twice as long")
          .to(launch.then(&LaunchTimings::restart_backoff_ms)),
      whole("launch.waiting_report_period_s", 1, kMaxInteger, "s")
          .optional("5")
          .means("until every service is READY: how often the launcher says it is still waiting, and for what")
          .to(launch.then(&LaunchTimings::waiting_report_period_s)),
      section("statistics").means("run-long loop statistics (latency, tick lateness) in fixed memory"),
      number("statistics.quantile_relative_error")
          .greater(0)
          .means("the p50 and p99 of loop latency and tick lateness in metrics.json are within this fraction of "
                 "the exact nearest-rank value (a log histogram; below 1)")
          .to(statistics.then(&StatisticsSettings::quantile_relative_error)),
      whole("statistics.latency_window_steps", 1, kMaxInteger, "steps")
          .means("plant: publish times kept for this many steps; a surface state of an older step is flown but "
                 "its latency not measured (metrics.json loop_latency_unmeasured)")
          .to(statistics.then(&StatisticsSettings::latency_window_steps)),
      section("monitor").optional().means("fcs-monitor's timing"),
      number("monitor.discovery_s", "s")
          .greater(0)
          .defaults_to("3")
          .means("--once: how long to listen before "
                 "printing the snapshot")
          .to(monitor.then(&MonitorTimings::discovery_s)),
      number("monitor.refresh_period_ms", "ms")
          .greater(0)
          .defaults_to("500")
          .means("live table: time between "
                 "redraws")
          .to(monitor.then(&MonitorTimings::refresh_period_ms)),
      whole("monitor.events_shown", 1, 10000)
          .defaults_to("10")
          .means("how many of the latest fcs/event samples it shows")
          .to(monitor.then(&MonitorTimings::events_shown)),
      number("monitor.stale_after_ms", "ms")
          .greater(0)
          .optional("600")
          .means("a service whose latest status is older than this, while its status writer is not declared "
                 "lost yet, is shown stale (a few status_period_ms)")
          .to(monitor.then(&MonitorTimings::stale_after_ms)),
      number("monitor.secure_wait_s", "s")
          .at_least(0)
          .optional("20")
          .means("--once with --keystore: after discovery_s, how much longer it waits at most for every "
                 "participant discovered to authenticate and for the status of each authenticated service")
          .to(monitor.then(&MonitorTimings::secure_wait_s)),
      section("refly").optional().means("fcs-refly: where a re-flight of a realtime recording parts from it "
                                        "(lockstep recordings are compared bit for bit)"),
      number("refly.part_angle_tolerance_deg", "deg")
          .greater(0)
          .optional("0.05")
          .means("the flights part at the first step where alpha, beta, a command u or a deflection gamma "
                 "differs by more than this")
          .to_degrees(refly.then(&ReflyTolerances::part_angle_tolerance_deg)),
      number("refly.part_rate_tolerance_deg_s", "deg/s")
          .greater(0)
          .optional("0.1")
          .means("... or p, q or r by more than this")
          .to_degrees(refly.then(&ReflyTolerances::part_rate_tolerance_deg_s)),
  };
}

FileSchema services_schema() {
  FileSchema s{FileKind::kServices,
               "services",
               "config/services.yaml",
               "The distributed run's timing and validation choices, read by every service and by "
               "deploy/launch.sh (`launch.*`, through `fcs-config get services`). The QoS itself is the XML file "
               "it names.",
               services_top_keys(),
               {},
               [](const std::string& path) { load_services_config(path); }};
  for (Key& k : services_section_keys()) s.keys.push_back(std::move(k));
  s.rules = {
      {"controller.ownership_strength_primary",
       "greater than `controller.ownership_strength_standby`, or the standby's commands would outrank the "
       "primary's"},
      {"launch.stop_timeout_s",
       "longer than `final_status_ack_timeout_ms`, or services are killed while saying "
       "goodbye"},
  };
  return s;
}

// ---------------------------------------------------------------- config/scenarios/*.yaml

// The scenario's presets: each file loaded into its part of the Scenario, the name kept where the
// Scenario keeps one.
template <class Sub>
detail::PresetSpec<Scenario, Sub> scenario_preset(FileKind kind, Sub Scenario::*part, Sub (*load)(const std::string&)) {
  return preset_into<Scenario, Sub>(kind, field(part),
                                    [load](const std::string& file, const std::string&) { return load(file); });
}

std::vector<Key> scenario_top_keys() {
  const auto x0 = field(&Scenario::initial_state);
  return {
      text("name").means("the run's name (metrics.json and the services' logs carry it)").to(field(&Scenario::name)),
      text("description").optional().means("free text"),
      preset("aircraft", "aircraft")
          .means("the aircraft model, `config/aircraft/<name>.yaml`")
          .to(scenario_preset(FileKind::kAircraft, &Scenario::aircraft, &load_aircraft)),
      preset("actuator", "actuators")
          .means("the actuator preset, `config/actuators/<name>.yaml`")
          .to(scenario_preset(FileKind::kActuator, &Scenario::actuator, &load_actuator_preset)
                  .named(field(&Scenario::actuator_preset_name))),
      preset("allocator", "allocators")
          .tunable()
          .means("the control allocator, `config/allocators/<name>.yaml`")
          .to(scenario_preset(FileKind::kAllocator, &Scenario::allocator, &load_allocator)
                  .named(field(&Scenario::allocator).then(&AllocatorConfig::name))),
      choice("reconfiguration", named_by(&reconfiguration_name,
                                         {Reconfiguration::kNone, Reconfiguration::kTruth, Reconfiguration::kDetected}))
          .means("what the allocator flies around faults from: none; truth, the health the actuator bank "
                 "reports of the faults it injects; detected, the FDIR's diagnosis from measurements "
                 "(fcs/surface_diagnosis). A surface's column of Z is scaled by its effectiveness, a stuck or "
                 "hard-over one is fixed at its position")
          .to(field(&Scenario::allocator).then(&AllocatorConfig::reconfiguration)),
      preset("fdir", "fdir")
          .optional()
          .means("fault detection from measurements, `config/fdir/<name>.yaml` (docs/FDIR.md); absent: "
                 "no FDIR in the run")
          .to(scenario_preset(FileKind::kFdir, &Scenario::fdir, &load_fdir)
                  .named(field(&Scenario::fdir).then(&FdirConfig::name))),
      preset("controller", "controllers")
          .means("the controller, `config/controllers/<name>.yaml`")
          .to(scenario_preset(FileKind::kController, &Scenario::controller, &load_controller)
                  .named(field(&Scenario::controller).then(&ControllerConfig::name))),
      number("duration_s", "s").greater(0).means("length of the run").to(field(&Scenario::duration_s)),
      number("step_s", "s").greater(0).means("the loop's time step dt").to(field(&Scenario::step_s)),
      section("initial_state").means("x(0)"),
      number("initial_state.alpha_deg", "deg").means("angle of attack").to_rad(x0.item(0)),
      number("initial_state.beta_deg", "deg").means("sideslip").to_rad(x0.item(1)),
      number("initial_state.p_deg_s", "deg/s").means("roll rate").to_rad(x0.item(2)),
      number("initial_state.q_deg_s", "deg/s").means("pitch rate").to_rad(x0.item(3)),
      number("initial_state.r_deg_s", "deg/s").means("yaw rate").to_rad(x0.item(4)),
  };
}

std::vector<Key> scenario_reference_keys() {
  const std::string step = "{channel, value_deg | value_deg_s, start_s, end_s}";
  // ReferenceProfile keeps its steps behind an accessor: a step is changed on a copy put back.
  const auto steps = lens<Scenario, std::vector<ReferenceStep>>(
      [](const Scenario& s) -> const std::vector<ReferenceStep>& { return s.reference.steps(); },
      [](Scenario& s, std::vector<ReferenceStep> v) { s.reference = ReferenceProfile(std::move(v)); });
  const auto each = steps.entry(0);
  return {
      list("reference", "a list of steps " + step, "a mapping " + step)
          .means("the reference r = [alpha_ref, beta_ref, p_ref]: the sum of the steps active at t (start_s <= t "
                 "< end_s), 0 elsewhere")
          .to(steps),
      choice("reference[].channel", indexed({kReferenceNames.begin(), kReferenceNames.end()}))
          .means("the reference this step adds to")
          .to(each.then(&ReferenceStep::axis)),
      number("reference[].value_deg", "deg")
          .tunable()
          .when("channel", {"alpha", "beta"})
          .means("the step's height")
          .to_rad(each.then(&ReferenceStep::value)),
      number("reference[].value_deg_s", "deg/s")
          .tunable()
          .when("channel", {"p"})
          .means("the step's height")
          .to_rad(each.then(&ReferenceStep::value)),
      number("reference[].start_s", "s")
          .at_least(0)
          .means("when the step starts")
          .to(each.then(&ReferenceStep::start_s)),
      number("reference[].end_s", "s").means("when the step ends").to(each.then(&ReferenceStep::end_s)),
  };
}

std::vector<Key> scenario_fault_keys() {
  const std::vector<std::string> growth = {"deadzone_growth", "backlash_growth"};
  const auto fault = field(&Scenario::faults).entry(0);
  const auto spec = fault.then(&ScheduledFault::spec);
  return {
      list("faults", "a list of faults {surface, type, at_s, ...} (or [])", "a mapping {surface, type, at_s, ...}")
          .means("faults actuator_bank injects during the run (docs/FAULTS.md)")
          .to(field(&Scenario::faults)),
      choice("faults[].surface", indexed(surface_names()))
          .means("the surface that fails")
          .to(fault.then(&ScheduledFault::surface)),
      choice("faults[].type", named_by(&fault_type_name, {FaultType::kStuck, FaultType::kHardover, FaultType::kFloat,
                                                          FaultType::kLossOfEffectiveness, FaultType::kBias,
                                                          FaultType::kRateDegradation, FaultType::kDeadzoneGrowth,
                                                          FaultType::kBacklashGrowth, FaultType::kOscillation}))
          .means("what happens to it")
          .to(spec.then(&FaultSpec::type)),
      text("faults[].id")
          .optional()
          .means("echoed on surface_health; absent: `<file>:faults[<i>]`")
          .to(spec.then(&FaultSpec::id)),
      number("faults[].at_s", "s").at_least(0).means("when the fault starts").to(spec.then(&FaultSpec::activation_s)),
      number("faults[].duration_s", "s")
          .at_least(0)
          .optional("0")
          .means("how long it lasts (0: to the end)")
          .to(spec.then(&FaultSpec::duration_s)),
      number("faults[].angle_deg", "deg")
          .optional()
          .when("type", {"stuck"})
          .means("stuck at this angle; absent: "
                 "at its position at onset")
          .to_rad(spec.then(&FaultSpec::angle_rad)),
      choice("faults[].direction", named<HardoverDirection>({{"latched", HardoverDirection::kLatched},
                                                             {"upper", HardoverDirection::kUpper},
                                                             {"lower", HardoverDirection::kLower}}))
          .optional("latched")
          .when("type", {"hardover"})
          .means("the limit it runs to (latched: the side of the command at onset)")
          .to(spec.then(&FaultSpec::hardover)),
      number("faults[].factor")
          .when("type", {"loss_of_effectiveness", "rate_degradation"})
          .means("loss_of_effectiveness: the remaining effectiveness k; rate_degradation: the fraction of the rate "
                 "limit left")
          .to(spec.then(&FaultSpec::factor)),
      number("faults[].bias_deg", "deg")
          .when("type", {"bias"})
          .means("added to the surface's deflection")
          .to_rad(spec.then(&FaultSpec::bias_rad)),
      number("faults[].growth_deg", "deg")
          .when("type", growth)
          .means("added width of the dead zone or backlash")
          .to_rad(spec.then(&FaultSpec::growth_rad)),
      number("faults[].amplitude_deg", "deg")
          .when("type", {"oscillation"})
          .means("amplitude of the oscillation")
          .to_rad(spec.then(&FaultSpec::amplitude_rad)),
      number("faults[].frequency_hz", "Hz")
          .greater(0)
          .when("type", {"oscillation"})
          .means("its frequency")
          .to(spec.then(&FaultSpec::frequency_hz)),
      choice("faults[].mode",
             named<OscillationMode>({{"liquid", OscillationMode::kLiquid}, {"solid", OscillationMode::kSolid}}))
          .when("type", {"oscillation"})
          .means("liquid: added to the deflection; solid: replaces it")
          .to(spec.then(&FaultSpec::oscillation)),
  };
}

// Run-time parameter changes the run makes at step boundaries, as fcs-param would (docs/PARAMETERS.md).
std::vector<Key> scenario_parameter_change_keys() {
  const auto change = field(&Scenario::parameter_changes).entry(0);
  return {
      list("parameter_changes", "a list of changes {step, key, value} (or [])", "a mapping {step, key, value}")
          .optional("[]")
          .means("run-time parameters set during the run: each in force from the boundary before its step, "
                 "applied by the service that owns the key")
          .to(field(&Scenario::parameter_changes)),
      whole("parameter_changes[].step", 0, 1000000000)
          .means("the step from which the value is in force")
          .to(change.then(&ParameterChange::step)),
      text("parameter_changes[].key")
          .means("a key tunable at run time, by its path from the scenario (`controller.k1`, "
                 "`reference[0].value_deg`)")
          .to(change.then(&ParameterChange::key)),
      key("parameter_changes[].value", Type::kValue).means("its new value, in the key's unit, as its file writes it"),
  };
}

std::vector<Rule> scenario_rules() {
  return {
      {"aircraft, actuator, allocator, controller, fdir",
       "a preset name (no path separators) of an existing file `<kind>/<name>.yaml` next to the scenario's "
       "directory"},
      {"reconfiguration", "`detected` needs an `fdir` preset in `active` mode"},
      {"fdir",
       "a preset with `response.allocator`, or with `park` or `switch_allocator` actions, needs "
       "`reconfiguration: detected`"},
      {"step_s", "no longer than `duration_s`"},
      {"duration_s", "a whole number of steps of `step_s`, at most 1e9 steps"},
      {"reference[].end_s", "after `start_s`"},
      {"faults[].at_s", "within the run: before `duration_s`"},
      {"faults[].id", "unique among the faults of the file"},
      {"faults[]",
       "acceptable for the surface's limits: a stuck angle within them; loss_of_effectiveness factor in [0, 1], "
       "rate_degradation factor in (0, 1]; bias, growth (>= 0) and amplitude (>= 0) no larger than the surface's "
       "travel"},
      {"parameter_changes[].step", "within the run (before the last step's end), in step order"},
      {"parameter_changes[].key, value",
       "a key tunable at run time in this run (its preset present, its `when` holding, its list entry there), and a "
       "value of its type, within its range, that the component it tunes accepts (docs/PARAMETERS.md)"},
  };
}

FileSchema scenario_schema() {
  FileSchema s{FileKind::kScenario,
               "scenario",
               "config/scenarios/*.yaml",
               "One run: the presets it combines (each resolved as `<scenario dir>/../<kind>/<name>.yaml`), "
               "its timing, initial state, reference and scheduled faults.",
               scenario_top_keys(),
               scenario_rules(),
               [](const std::string& path) { load_scenario(path); }};
  for (Key& k : scenario_reference_keys()) s.keys.push_back(std::move(k));
  for (Key& k : scenario_fault_keys()) s.keys.push_back(std::move(k));
  for (Key& k : scenario_parameter_change_keys()) s.keys.push_back(std::move(k));
  return s;
}

// ---------------------------------------------------------------- presets

FileSchema aircraft_schema() {
  const std::string each = "surfaces.<surface>";
  const auto limits = field(&AircraftModel::limits).entry(0);
  return {FileKind::kAircraft,
          "aircraft",
          "config/aircraft/*.yaml",
          "The linearised model x_dot = M x + Z_gamma gamma + f_delta(x) + Z_gamma d(x, gamma, t), x = [alpha, "
          "beta, p, q, r], and the surfaces' limits (paper eq. 45-49).",
          {
              text("name").optional().means("the model's name"),
              text("description").optional().means("free text"),
              matrix("M_si", kStates, kStates, "SI")
                  .means("state matrix M (eq. 47), x in rad and rad/s")
                  .to(field(&AircraftModel::M)),
              matrix("Z_gamma_si", kStates, kSurfaces, "SI")
                  .means("control effectiveness Z_gamma (eq. 47), gamma "
                         "in rad")
                  .entries({"row", "surface"}, {state_names(), surface_names()})
                  .to(field(&AircraftModel::Z_gamma)),
              named_sections("surfaces", "surface", surface_names()).means("one entry per surface (eq. 46)"),
              number(each + ".position_min_deg", "deg")
                  .means("lower position limit")
                  .to_rad(limits.then(&SurfaceLimits::position_min_rad)),
              number(each + ".position_max_deg", "deg")
                  .means("upper position limit")
                  .to_rad(limits.then(&SurfaceLimits::position_max_rad)),
              number(each + ".rate_limit_deg_s", "deg/s")
                  .greater(0)
                  .means("rate limit")
                  .to_rad(limits.then(&SurfaceLimits::rate_limit_rad_s)),
              number(each + ".failsafe_position_deg", "deg")
                  .means("where actuator_bank slews the surface when "
                         "commands stop")
                  .to_rad(limits.then(&SurfaceLimits::failsafe_position_rad)),
              section("uncertainty_f_delta")
                  .means("f_delta(x) = gain [0, sin^2 beta, sin alpha cos p, cos^2 q, "
                         "yaw_factor sin^2(q r)] (eq. 49)"),
              flag("uncertainty_f_delta.enabled")
                  .means("whether the plant adds f_delta")
                  .to(field(&AircraftModel::uncertainty_enabled)),
              number("uncertainty_f_delta.gain").means("gain of f_delta").to(field(&AircraftModel::f_delta_gain)),
              number("uncertainty_f_delta.yaw_factor")
                  .means("factor of the yaw-rate row")
                  .to(field(&AircraftModel::f_delta_yaw_factor)),
              section("disturbance_d")
                  .means("d = gain_rad [w0 sin t, w1 cos alpha, w2 sin^2 t, w3 cos^2 t, w4 0] "
                         "per surface (eq. 49)"),
              flag("disturbance_d.enabled")
                  .means("whether the plant adds d")
                  .to(field(&AircraftModel::disturbance_enabled)),
              number("disturbance_d.gain_rad", "rad")
                  .at_least(0)
                  .means("gain of d")
                  .to(field(&AircraftModel::disturbance_gain_rad)),
              numbers("disturbance_d.weights", kSurfaces)
                  .means("w, one per surface")
                  .entries({"surface"}, {surface_names()})
                  .to(field(&AircraftModel::disturbance_weights)),
          },
          {{each + ".position_max_deg", "greater than `position_min_deg`"},
           {each + ".failsafe_position_deg", "within [position_min_deg, position_max_deg]"}},
          [](const std::string& path) { load_aircraft(path); }};
}

FileSchema actuator_schema() {
  return {FileKind::kActuator,
          "actuator",
          "config/actuators/*.yaml",
          "The actuators' input nonlinearity gamma = phi(u) (eq. 6-10) and lag, the same for every surface.",
          {
              text("description").optional().means("free text"),
              choice("nonlinearity", named<NonlinearityKind>({{"none", NonlinearityKind::kNone},
                                                              {"dead_zone", NonlinearityKind::kDeadZone},
                                                              {"backlash", NonlinearityKind::kBacklash}}))
                  .means("the input nonlinearity")
                  .to(field(&ActuatorPreset::kind)),
              number("slope", "").greater(0).means("phi (eq. 6)").to(field(&ActuatorPreset::slope)),
              number("lag_time_constant_s", "s")
                  .at_least(0)
                  .means("first-order lag (0: none)")
                  .to(field(&ActuatorPreset::lag_time_constant_s)),
              number("dead_zone_right_rad", "rad")
                  .greater(0)
                  .when("nonlinearity", {"dead_zone"})
                  .means("z_r (eq. 7)")
                  .to(field(&ActuatorPreset::deadzone_right_rad)),
              number("dead_zone_left_rad", "rad")
                  .greater(0)
                  .when("nonlinearity", {"dead_zone"})
                  .means("z_l (eq. 7): the band is (-z_l, z_r)")
                  .to(field(&ActuatorPreset::deadzone_left_rad)),
              number("backlash_right_rad", "rad")
                  .greater(0)
                  .when("nonlinearity", {"backlash"})
                  .means("Z_r (eq. 10)")
                  .to(field(&ActuatorPreset::backlash_right_rad)),
              number("backlash_left_rad", "rad")
                  .bound(Op::kLess, 0, "Z_l < 0, eq. 10")
                  .when("nonlinearity", {"backlash"})
                  .means("Z_l (eq. 10)")
                  .to(field(&ActuatorPreset::backlash_left_rad)),
              number("backlash_initial_output_rad", "rad")
                  .when("nonlinearity", {"backlash"})
                  .means("the backlash's output at t = 0")
                  .to(field(&ActuatorPreset::backlash_initial_output_rad)),
          },
          {},
          [](const std::string& path) { load_actuator_preset(path); }};
}

FileSchema allocator_schema() {
  const std::vector<std::string> wls = {"wls"};
  const auto w = field(&AllocatorConfig::wls);
  return {FileKind::kAllocator,
          "allocator",
          "config/allocators/*.yaml",
          "The control allocator: u from the virtual command v, Z u = v within the surfaces' position and rate "
          "limits.",
          {
              text("description").optional().means("free text"),
              choice("type",
                     named<AllocatorKind>({{"pseudo_inverse", AllocatorKind::kPseudoInverse},
                                           {"redistributed_pseudo_inverse", AllocatorKind::kRedistributedPseudoInverse},
                                           {"wls", AllocatorKind::kWls}}))
                  .means("the method")
                  .to(field(&AllocatorConfig::kind)),
              numbers("weights_B", kSurfaces)
                  .bound(Op::kGreater, 0, "")
                  .tunable()
                  .means("B's diagonal (A6); also W = B^-2 in "
                         "the controller design (eq. 16)")
                  .to(field(&AllocatorConfig::B_diagonal)),
              section("wls")
                  .when("type", wls)
                  .means("min ||W_u (u - u_d)||^2 + gamma ||W_v (Z u - v)||^2 in the "
                         "position and rate box, by active set"),
              numbers("wls.W_u", kSurfaces)
                  .bound(Op::kGreater, 0, "")
                  .tunable()
                  .means("weights on u - u_d (1/rad)")
                  .to(w.then(&WlsParameters::W_u_diagonal)),
              numbers("wls.W_v", kAxes)
                  .bound(Op::kGreater, 0, "")
                  .tunable()
                  .means("weights on Z u - v, roll, pitch, yaw "
                         "(s^2/rad)")
                  .to(w.then(&WlsParameters::W_v_diagonal)),
              number("wls.gamma")
                  .greater(0)
                  .tunable()
                  .means("priority of Z u = v over u near u_d")
                  .to(w.then(&WlsParameters::gamma)),
              numbers("wls.u_desired_deg", kSurfaces, "deg")
                  .tunable()
                  .means("u_d, one per surface")
                  .to_rad(w.then(&WlsParameters::u_desired)),
              whole("wls.max_iterations", 1)
                  .means("active-set iterations per allocation")
                  .to(w.then(&WlsParameters::max_iterations)),
          },
          {},
          [](const std::string& path) { load_allocator(path); }};
}

std::string watchable_topic_list() {
  std::string out;
  for (std::string_view t : node::watchable_topics()) out += (out.empty() ? "" : ", ") + std::string(t);
  return out;
}

// An allocator preset an fdir file names, kept with its name.
std::optional<AllocatorConfig> named_allocator(const std::string& file, const std::string& name) {
  AllocatorConfig a = load_allocator(file);
  a.name = name;
  return a;
}

// The watch and action tables (after cFS's Limit Checker: watchpoints feeding actionpoints).
std::vector<Key> fdir_table_keys() {
  const std::string watch = "{name, topic, field, comparison, limit*, persistence_steps, stale_age_ms, action}";
  const auto w = field(&FdirConfig::watches).entry(0);
  const auto a = field(&FdirConfig::actions).entry(0);
  const auto limit = w.then(&FdirWatch::limit);
  return {
      list("watches", "a list of watches " + watch + " (or [])", "a mapping " + watch)
          .optional("[]")
          .means("limit checks on fields of the loop topics, each step after the residual test")
          .to(field(&FdirConfig::watches)),
      text("watches[].name").means("names the watch in events and logs").to(w.then(&FdirWatch::name)),
      text("watches[].topic")
          .means("the topic whose newest sample the watch reads (`fcs/aircraft_state`, ...)")
          .to(w.then(&FdirWatch::topic)),
      text("watches[].field")
          .means("the field, as fcs_dictionary.json names it (`x[0]`, `residual_rad[2]`)")
          .to(w.then(&FdirWatch::field)),
      choice("watches[].comparison", named_by<WatchComparison>(&comparison_name, kWatchComparisons))
          .means("fails a step when value > limit, >=, <, <=, or |value| > limit")
          .to(w.then(&FdirWatch::comparison)),
      number("watches[].limit").optional().tunable().means("the limit of a field without a unit").to(limit),
      number("watches[].limit_rad", "rad").optional().tunable().means("the limit of a field in rad").to(limit),
      number("watches[].limit_deg", "deg")
          .optional()
          .tunable()
          .means("the limit of a field in rad, given in degrees")
          .to_rad(limit),
      number("watches[].limit_rad_s", "rad/s").optional().tunable().means("the limit of a field in rad/s").to(limit),
      number("watches[].limit_deg_s", "deg/s")
          .optional()
          .tunable()
          .means("the limit of a field in rad/s, given in deg/s")
          .to_rad(limit),
      number("watches[].limit_rad_s2", "rad/s^2")
          .optional()
          .tunable()
          .means("the limit of a field in rad/s^2")
          .to(limit),
      number("watches[].limit_s", "s").optional().tunable().means("the limit of a field in s").to(limit),
      whole("watches[].persistence_steps", 1, kMaxInteger, "steps")
          .tunable()
          .means("failing steps in a row that fire it")
          .to(w.then(&FdirWatch::persistence_steps)),
      number("watches[].stale_age_ms", "ms")
          .at_least(0)
          .means("a sample older than this (sim time, against the step judged) is stale: the watch neither "
                 "fails nor passes")
          .to(w.then(&FdirWatch::stale_age_ms)),
      text("watches[].action").means("the action it fires, by name"),
      list("actions", "a list of actions {name, type, ...} (or [])", "a mapping {name, type, ...}")
          .optional("[]")
          .means("what firing watches do")
          .to(field(&FdirConfig::actions)),
      text("actions[].name").means("what watches call it").to(a.then(&FdirAction::name)),
      choice("actions[].type", named<FdirActionType>({{"event", FdirActionType::kEvent},
                                                      {"reconfigure", FdirActionType::kReconfigure},
                                                      {"park", FdirActionType::kPark},
                                                      {"switch_allocator", FdirActionType::kSwitchAllocator}}))
          .means("event: raise fcs/event watch_fired; in active mode, through the diagnosis the allocator reads "
                 "(reconfiguration: detected), for the rest of the run: reconfigure isolates a surface with a "
                 "condition the allocator flies around, park has the allocator hold a surface at its fail-safe "
                 "position, switch_allocator switches the allocator preset")
          .to(a.then(&FdirAction::type)),
      choice("actions[].severity", named_by<fcs::Severity>(&fcs::severity_name, fcs::kSeverities))
          .means("the event's severity")
          .to(a.then(&FdirAction::severity)),
      choice("actions[].surface", indexed(surface_names()))
          .when("type", {"reconfigure", "park"})
          .means("the surface it isolates or parks")
          .to(a.then(&FdirAction::surface)),
      choice("actions[].condition", named_by(&condition_name, {SurfaceCondition::kStuck, SurfaceCondition::kFloating}))
          .when("type", {"reconfigure"})
          .means("stuck: fixed where it is when the action fires; floating: no effect")
          .to(a.then(&FdirAction::condition)),
      preset("actions[].allocator", "allocators")
          .when("type", {"switch_allocator"})
          .means("the allocator preset switched to, `config/allocators/<name>.yaml`")
          .to(preset_into<FdirConfig, std::optional<AllocatorConfig>>(FileKind::kAllocator,
                                                                      a.then(&FdirAction::allocator), named_allocator)),
      number("actions[].cooldown_ms", "ms")
          .at_least(0)
          .means("after firing, the action does not fire again for this long (sim time)")
          .to(a.then(&FdirAction::cooldown_ms)),
  };
}

FileSchema fdir_schema() {
  const auto d = field(&FdirConfig::detection);
  FileSchema s{
      FileKind::kFdir,
      "fdir",
      "config/fdir/*.yaml",
      "Fault detection, isolation and response from measurements (fcs-fdir, docs/FDIR.md): each surface's "
      "measured position against its healthy actuator model, thresholds and persistence, the watch and "
      "action tables, and what the run does once a fault is detected.",
      {
          text("description").optional().means("free text"),
          choice("mode", named_by(&fdir_mode_name, {FdirMode::kActive, FdirMode::kPassive, FdirMode::kDisabled}))
              .means("active: the diagnosis may drive the allocator (reconfiguration: detected) and the "
                     "response; passive: reported only; disabled: no FDIR")
              .to(field(&FdirConfig::mode)),
          section("detection").means("the residual test, per surface"),
          number("detection.residual_threshold_deg", "deg")
              .tunable()
              .greater(0)
              .means("|measured - model| above this fails a step")
              .to_rad(d.then(&FdirDetection::residual_threshold_rad)),
          whole("detection.persistence_steps", 1, kMaxInteger, "steps")
              .tunable()
              .means("failing steps in a row before a detection")
              .to(d.then(&FdirDetection::persistence_steps)),
          whole("detection.recovery_steps", 1, kMaxInteger, "steps")
              .tunable()
              .means("steps in a row on which the surface matches its healthy model where the fault would "
                     "not, before a recovery")
              .to(d.then(&FdirDetection::recovery_steps)),
          number("detection.still_threshold_deg", "deg")
              .tunable()
              .at_least(0)
              .means("a surface that moved at most this in a step did not move")
              .to_rad(d.then(&FdirDetection::still_threshold_rad)),
          number("detection.zero_tolerance_deg", "deg")
              .tunable()
              .at_least(0)
              .means("a surface within this of 0 trails at zero (floating)")
              .to_rad(d.then(&FdirDetection::zero_tolerance_rad)),
          number("detection.stop_tolerance_deg", "deg")
              .tunable()
              .at_least(0)
              .means("within this of a limit: at the stop")
              .to_rad(d.then(&FdirDetection::stop_tolerance_rad)),
          number("detection.fit_tolerance")
              .tunable()
              .greater(0)
              .means("loss of effectiveness: the relative misfit of measured = k model allowed")
              .to(d.then(&FdirDetection::fit_tolerance)),
          number("detection.full_rate_fraction")
              .tunable()
              .greater(0)
              .means("a step moving at least this fraction of the rate limit moves at full rate (hard-over "
                     "slew); slower steady motion is a degraded rate")
              .to(d.then(&FdirDetection::full_rate_fraction)),
          section("response").optional().means("what the run does once a fault is detected (active mode)"),
          preset("response.allocator", "allocators")
              .optional()
              .means("switch the allocator to this preset at the first detection (needs reconfiguration: "
                     "detected)")
              .to(preset_into<FdirConfig, std::optional<AllocatorConfig>>(
                  FileKind::kAllocator, field(&FdirConfig::response_allocator), named_allocator)),
      },
      {{"detection.full_rate_fraction", "at most 1"},
       {"detection.fit_tolerance", "less than 1"},
       {"watches[].name, actions[].name", "unique in the file"},
       {"watches[].topic", "a topic of fcs_dictionary.json an fdir watch reads: " + watchable_topic_list()},
       {"watches[].field", "a field of that topic's IDL type (fcs_dictionary.json) marked watchable"},
       {"watches[].limit*",
        "exactly one, the one the field's unit takes: none `limit`, rad `limit_rad` or `limit_deg`, rad/s "
        "`limit_rad_s` or `limit_deg_s`, rad/s^2 `limit_rad_s2`, s `limit_s`"},
       {"watches[].action", "the name of an entry of `actions`"}},
      [](const std::string& path) { load_fdir(path); }};
  for (Key& k : fdir_table_keys()) s.keys.push_back(std::move(k));
  return s;
}

FileSchema controller_schema() {
  const std::vector<std::string> nn = {"adaptive_nn"};
  const auto a = field(&ControllerConfig::adaptive);
  return {FileKind::kController,
          "controller",
          "config/controllers/*.yaml",
          "The controller: the baseline v_L = G0^-1 r - k1 Z1^T P x, or the adaptive RBF neural network on top of "
          "it (eq. 22-31).",
          {
              text("description").optional().means("free text"),
              choice("type", named<ControllerKind>({{"adaptive_nn", ControllerKind::kAdaptiveNn},
                                                    {"baseline", ControllerKind::kBaseline}}))
                  .means("the controller")
                  .to(field(&ControllerConfig::kind)),
              number("k1").greater(0).tunable().means("linear gain (eq. 22)").to(field(&ControllerConfig::k1)),
              numbers("riccati_J_diagonal", kStates)
                  .bound(Op::kGreater, 0, "J positive definite")
                  .means("J of the Riccati equation, diagonal (A7)")
                  .to(field(&ControllerConfig::J_diagonal)),
              number("riccati_max_relative_residual")
                  .greater(0)
                  .means("the design refuses a P with a larger "
                         "relative residual")
                  .to(field(&ControllerConfig::max_riccati_relative_residual)),
              number("k2")
                  .at_least(0)
                  .tunable()
                  .when("type", nn)
                  .means("robust gain (rad/s^2)")
                  .to(a.then(&AdaptiveNnParameters::k2)),
              number("adaptation_gain_Gamma")
                  .at_least(0)
                  .tunable()
                  .when("type", nn)
                  .means("Gamma = this times I")
                  .to(a.then(&AdaptiveNnParameters::adaptation_gain)),
              section("rbf").when("type", nn).means("the RBF network (A8)"),
              whole("rbf.nodes", 2).means("number of nodes").to(a.then(&AdaptiveNnParameters::rbf_nodes)),
              number("rbf.center_min").means("lowest centre").to(a.then(&AdaptiveNnParameters::rbf_center_min)),
              number("rbf.center_max").means("highest centre").to(a.then(&AdaptiveNnParameters::rbf_center_max)),
              number("rbf.width_b").greater(0).means("width b").to(a.then(&AdaptiveNnParameters::rbf_width_b)),
              choice("robust_term",
                     named<RobustTerm>({{"sign", RobustTerm::kSign}, {"saturation", RobustTerm::kSaturation}}))
                  .when("type", nn)
                  .means("v_Delta: -k2 sign(eta) or -k2 "
                         "sat(eta / delta)")
                  .to(a.then(&AdaptiveNnParameters::robust_term)),
              number("boundary_layer_delta")
                  .greater(0)
                  .tunable()
                  .when("type", nn)
                  .means("delta of sat(eta / delta) (A9)")
                  .to(a.then(&AdaptiveNnParameters::boundary_layer_delta)),
          },
          {{"rbf.center_max", "greater than `rbf.center_min`"}},
          [](const std::string& path) { load_controller(path); }};
}

// ---------------------------------------------------------------- config/bridge.yaml

FileSchema bridge_schema() {
  const auto at = [](auto member) { return field(member); };
  const auto dash = field(&BridgeConfig::dashboard);
  constexpr long long kMaxBytes = 1000000000;
  return {FileKind::kBridge,
          "bridge",
          "config/bridge.yaml",
          "fcs-bridge (docs/BRIDGE.md), the Foxglove WebSocket server, and its dashboard page. Every bound "
          "protects the loop: the DDS side only ever appends to a bounded queue and never waits for a client.",
          {
              whole("bus_queue_max_samples", 1)
                  .means("DDS listeners -> websocket thread; full: the oldest sample is dropped")
                  .to(at(&BridgeConfig::bus_queue_max_samples)),
              whole("client_queue_max_messages", 1)
                  .means("per client, waiting to be handed to the socket; full: the oldest is dropped")
                  .to(at(&BridgeConfig::client_queue_max_messages)),
              whole("client_queue_max_bytes", 1, kMaxBytes)
                  .means("and at most this many bytes of them")
                  .to(at(&BridgeConfig::client_queue_max_bytes)),
              whole("socket_buffer_max_bytes", 1, kMaxBytes)
                  .means("per client: hand websocketpp no more while it has this much unsent")
                  .to(at(&BridgeConfig::socket_buffer_max_bytes)),
              whole("socket_send_buffer_bytes", 1, kMaxBytes)
                  .means("per client: the TCP socket's kernel send buffer (SO_SNDBUF, fixed)")
                  .to(at(&BridgeConfig::socket_send_buffer_bytes)),
              number("dispatch_period_ms", "ms")
                  .greater(0)
                  .means("the websocket thread takes the bus queue and fills the sockets this often")
                  .to(at(&BridgeConfig::dispatch_period_ms)),
              number("time_period_ms", "ms")
                  .greater(0)
                  .means("sim time (time message, opcode 0x02) to each client at most this often")
                  .to(at(&BridgeConfig::time_period_ms)),
              number("drop_status_period_ms", "ms")
                  .greater(0)
                  .means("a client that lost messages is told so at most this often")
                  .to(at(&BridgeConfig::drop_status_period_ms)),
              number("stall_report_ms", "ms")
                  .greater(0)
                  .means("the bridge got no CPU this long (its dispatch that late): every client is told, as it is "
                         "of steps missing on the bus (its DDS threads starved too)")
                  .to(at(&BridgeConfig::stall_report_ms)),
              section("dashboard").means("web/dashboard, sent as serverInfo metadata `dashboard.<key>`"),
              number("dashboard.redraw_rate_hz", "Hz")
                  .greater(0)
                  .means("plots are redrawn from the buffer at most this often")
                  .to(dash.then(&DashboardConfig::redraw_rate_hz)),
              number("dashboard.table_refresh_hz", "Hz")
                  .greater(0)
                  .means("the tables (services, health, rates, sim time) at most this often")
                  .to(dash.then(&DashboardConfig::table_refresh_hz)),
              number("dashboard.history_s", "s")
                  .greater(0)
                  .means("sim time shown by the plots")
                  .to(dash.then(&DashboardConfig::history_s)),
              number("dashboard.line_gap_s", "s")
                  .greater(0)
                  .means("plot samples further apart than this are not joined (the gap shows dropped messages)")
                  .to(dash.then(&DashboardConfig::line_gap_s)),
              number("dashboard.rate_window_s", "s")
                  .greater(0)
                  .means("message rates per topic: counted over this wall-clock window")
                  .to(dash.then(&DashboardConfig::rate_window_s)),
              number("dashboard.status_alive_timeout_s", "s")
                  .greater(0)
                  .means("a service whose last status is older than this shows as not alive")
                  .to(dash.then(&DashboardConfig::status_alive_timeout_s)),
              whole("dashboard.events_shown", 1)
                  .means("the events table keeps the newest this many fcs/event samples")
                  .to(dash.then(&DashboardConfig::events_shown)),
          },
          {},
          [](const std::string& path) { load_bridge_config(path); }};
}

// ---------------------------------------------------------------- config/hosts/*.yaml

std::vector<std::string> placeable_services() {
  std::vector<std::string> out(bus::kServiceNames.begin(), bus::kServiceNames.end());
  out.emplace_back(bus::name::kControllerStandby);
  out.emplace_back(bus::name::kFdir);
  return out;
}

FileSchema hosts_schema() {
  const auto host = field(&Inventory::hosts).entry(0);
  return {FileKind::kHosts,
          "hosts",
          "config/hosts/*.yaml",
          "A host inventory (deploy/launch.sh --hosts FILE, docs/DEPLOY.md): which host runs which service, at "
          "which address, through which command prefix, and where the discovery server and the recorder run. "
          "`fcs-config hosts FILE` prints it as the launcher reads it.",
          {
              list("hosts", "a non-empty list of hosts", "a mapping with name, address, services (and prefix)", 1)
                  .means("the hosts, each running some of the services")
                  .to(field(&Inventory::hosts)),
              text("hosts[].name")
                  .means("the host's name (letters, digits, '-', '_', '.')")
                  .to(host.then(&InventoryHost::name)),
              text("hosts[].address")
                  .means("its IPv4 address (the services' --interface)")
                  .to(host.then(&InventoryHost::address)),
              text("hosts[].prefix")
                  .optional()
                  .means("runs a program there: `ip netns exec NS`, `ssh HOST`; absent: here")
                  .to(host.then(&InventoryHost::prefix)),
              names("hosts[].services", placeable_services(), "a list of service names")
                  .means("the services it runs: the five on one host each, controller_standby and fdir on at most one")
                  .to(host.then(&InventoryHost::services)),
              section("discovery_server").optional().means("a Fast DDS discovery server; absent: static peers"),
              text("discovery_server.host").means("the host it runs on").to(field(&Inventory::server_host)),
              whole("discovery_server.port", 1, 65535).means("its UDP port").to(field(&Inventory::server_port)),
              text("recorder")
                  .optional()
                  .means("the host fcs-record runs on; absent: the plant's")
                  .to(field(&Inventory::recorder_host)),
          },
          {{"hosts[].name", "unique, at most 64 letters, digits, '-', '_' or '.'"},
           {"hosts[].address", "an IPv4 address, unique"},
           {"hosts[].services",
            "each service on one host; plant, guidance, controller, allocator and actuator_bank on "
            "one each"},
           {"discovery_server.host, recorder", "the name of a host of the list"}},
          [](const std::string& path) { load_inventory(path); }};
}

}  // namespace

std::vector<FileSchema> builtin_schemas() {
  return {services_schema(),   scenario_schema(), aircraft_schema(), actuator_schema(), allocator_schema(),
          controller_schema(), fdir_schema(),     bridge_schema(),   hosts_schema()};
}

}  // namespace fcs::config::schema::table
