// The tables of fcs/config/schema.hpp: one per file kind. The order of the keys is the order in
// which error messages list the keys known in a mapping.
#include "fcs/config/schema.hpp"

#include "fcs/fdir.hpp"
#include "fcs/node/fields.hpp"
#include "fcs/types.hpp"

#include <algorithm>
#include <stdexcept>

namespace fcs::config::schema {

namespace {

Key key(const std::string& path, Type type, const std::string& unit = "") {
  Key k;
  k.path = path;
  k.type = type;
  k.unit = unit;
  return k;
}
Key number(const std::string& path, const std::string& unit = "") { return key(path, Type::kNumber, unit); }
Key whole(const std::string& path, long long min_value, long long max_value = kMaxInteger,
          const std::string& unit = "") {
  Key k = key(path, Type::kInteger, unit);
  k.min_integer = min_value;
  k.max_integer = max_value;
  return k;
}
Key flag(const std::string& path) { return key(path, Type::kBool); }
Key text(const std::string& path) { return key(path, Type::kString); }
Key choice(const std::string& path, const std::vector<std::string>& values) {
  Key k = key(path, Type::kEnum);
  k.values = values;
  return k;
}
Key preset(const std::string& path, const std::string& dir) {
  Key k = key(path, Type::kPreset);
  k.noun = dir;
  return k;
}
Key numbers(const std::string& path, std::size_t n, const std::string& unit = "") {
  Key k = key(path, Type::kVector, unit);
  k.cols = n;
  return k;
}
Key matrix(const std::string& path, std::size_t rows, std::size_t cols, const std::string& unit = "") {
  Key k = key(path, Type::kMatrix, unit);
  k.rows = rows;
  k.cols = cols;
  return k;
}
Key section(const std::string& path) { return key(path, Type::kSection); }
Key named(const std::string& path, const std::string& noun, const std::vector<std::string>& names) {
  Key k = key(path, Type::kNamedSections);
  k.noun = noun;
  k.values = names;
  return k;
}
Key list(const std::string& path, const std::string& list_expected, const std::string& entry_expected) {
  Key k = key(path, Type::kList);
  k.list_expected = list_expected;
  k.entry_expected = entry_expected;
  return k;
}

std::vector<std::string> surface_names() { return {kSurfaceNames.begin(), kSurfaceNames.end()}; }
// The core's names, so that the schema restates none of them.
std::vector<std::string> comparison_names() {
  std::vector<std::string> out;
  out.reserve(kWatchComparisons);
  for (int i = 0; i < kWatchComparisons; ++i) out.emplace_back(comparison_name(static_cast<WatchComparison>(i)));
  return out;
}
std::vector<std::string> severity_names() {
  std::vector<std::string> out;
  out.reserve(node::kSeverities);
  for (int i = 0; i < node::kSeverities; ++i) out.emplace_back(node::severity_name(static_cast<node::Severity>(i)));
  return out;
}

// ---------------------------------------------------------------- config/services.yaml

std::vector<Key> services_top_keys() {
  return {
      text("qos_profiles_file")
          .means("the Fast DDS QoS profile XML (reliability, history, deadlines, the liveliness "
                 "lease), relative to this file; FASTRTPS_DEFAULT_PROFILES_FILE overrides it"),
      whole("default_domain_id", 0, 232)
          .means("DDS domain id when --domain is not given (the RTPS port mapping runs "
                 "out above 232)"),
      number("status_period_ms", "ms")
          .greater(0)
          .means("service_status publishing period; it also asserts "
                 "liveliness (the lease is in the QoS XML)"),
      number("match_timeout_s", "s")
          .greater(0)
          .means("startup: every endpoint matched and every service READY "
                 "within this"),
      number("lockstep_step_timeout_ms", "ms")
          .greater(0)
          .means("lockstep: a step not complete by then is a stall "
                 "(the plant exits 3)"),
      number("finish_timeout_ms", "ms")
          .greater(0)
          .means("plant: how long to wait for every service to answer "
                 "FINISHED"),
      number("final_status_ack_timeout_ms", "ms")
          .greater(0)
          .means("a service's last status: how long to wait for "
                 "the others to acknowledge it"),
      number("failsafe_hold_ms", "ms")
          .at_least(0)
          .means("actuator_bank: hold the last command this long after a "
                 "missed surface_command deadline, then slew to the "
                 "fail-safe positions"),
      number("fault_ack_timeout_s", "s")
          .greater(0)
          .means("fcs-fault: how long to wait for actuator_bank's "
                 "acknowledgement"),
      number("fault_settle_ms", "ms")
          .at_least(0)
          .optional("300")
          .means("fcs-fault: once the first actuator_bank (or every surface's health) is seen, how long it listens "
                 "for more before it decides (which run, what to list)"),
      number("fault_delivery_timeout_ms", "ms")
          .greater(0)
          .optional("1000")
          .means("fcs-fault: how long it waits for every reader of fcs/fault_command (observers too) to "
                 "acknowledge the command before it exits"),
      whole("rejection_log_limit", 0)
          .means("per topic and reason: rejected samples are logged one by one up to "
                 "this many, then only counted"),
      whole("input_gap_log_limit", 0)
          .means("realtime, per input topic: gaps (a deadline missed, then the return) "
                 "are logged one by one up to this many, then only counted"),
      whole("input_gap_event_limit", 0)
          .means("realtime, per input topic: the first this many of the logged gaps also go out "
                 "on fcs/event (input_lost, input_returned)"),
      number("silence_confirm_ms", "ms")
          .at_least(0)
          .means("a peer's service_status lease lapsed: it is declared "
                 "silent only if not back within this"),
      number("surface_state_hold_after_ms", "ms")
          .at_least(0)
          .means("allocator, realtime: surface_state missing "
                 "this long (actuator_bank lost, not late) -> "
                 "repeat the command the surfaces last answered"),
      whole("realtime_fifo_priority", 0, 99)
          .means("realtime mode: every thread of a service runs SCHED_FIFO at "
                 "this priority (0: the normal scheduler); needs root or "
                 "CAP_SYS_NICE, else the service says so and runs normally"),
  };
}

std::vector<Key> services_section_keys() {
  return {
      section("sample_limits").means("a loop sample beyond these is rejected as out of range"),
      number("sample_limits.angle_abs_max_rad", "rad").greater(0).means("alpha, beta, alpha_ref, beta_ref, u, gamma"),
      number("sample_limits.rate_abs_max_rad_s", "rad/s").greater(0).means("p, q, r, p_ref"),
      number("sample_limits.angular_acceleration_abs_max_rad_s2", "rad/s^2")
          .greater(0)
          .means("v, v_L, v_N, "
                 "v_Delta"),
      section("controller").means("fcs-controller and its hot standby (deploy/launch.sh --standby-controller)"),
      whole("controller.ownership_strength_primary", 1)
          .means("the primary's ownership strength on "
                 "fcs/virtual_command (EXCLUSIVE: readers take the "
                 "live writer of the highest strength); >= 1, so that "
                 "a writer left at the DDS default 0 outranks neither"),
      whole("controller.ownership_strength_standby", 1).means("the hot standby's ownership strength"),
      whole("controller.weight_log_period_steps", 1, kMaxInteger, "steps")
          .means("both instances log ||W_hat|| and v at every step that is a multiple of this (the shadow check)"),
      section("launch").means("deploy/launch.sh's own timing (it asks `fcs-config get services` for these)"),
      number("launch.exit_timeout_s", "s")
          .greater(0)
          .means("after the plant exits, how long the others get to "
                 "exit on their own"),
      number("launch.stop_timeout_s", "s").greater(0).means("after SIGTERM, how long before SIGKILL"),
      number("launch.discovery_server_start_timeout_s", "s")
          .greater(0)
          .optional("5")
          .means("--hosts with a discovery server: how long the server gets to report it is running"),
      whole("launch.restart_limit", 0, 100)
          .optional("3")
          .means("realtime: how many times in one run a service other than the plant that dies is restarted "
                 "(0: never, as with --no-restart)"),
      number("launch.restart_backoff_ms", "ms")
          .at_least(0)
          .optional("200")
          .means("realtime: how long after a service's death its first restart comes; each further restart of "
                 "it waits twice as long"),
      whole("launch.waiting_report_period_s", 1, kMaxInteger, "s")
          .optional("5")
          .means("until every service is READY: how often the launcher says it is still waiting, and for what"),
      section("monitor").optional().means("fcs-monitor's timing"),
      number("monitor.discovery_s", "s")
          .greater(0)
          .defaults_to("3")
          .means("--once: how long to listen before "
                 "printing the snapshot"),
      number("monitor.refresh_period_ms", "ms")
          .greater(0)
          .defaults_to("500")
          .means("live table: time between "
                 "redraws"),
      whole("monitor.events_shown", 1, 10000)
          .defaults_to("10")
          .means("how many of the latest fcs/event samples it shows"),
      number("monitor.stale_after_ms", "ms")
          .greater(0)
          .optional("600")
          .means("a service whose latest status is older than this, while its status writer is not declared "
                 "lost yet, is shown stale (a few status_period_ms)"),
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
               {}};
  for (Key& k : services_section_keys()) s.keys.push_back(std::move(k));
  s.rules = {
      {"qos_profiles_file", "names an existing regular file (relative to the services file)"},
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

std::vector<Key> scenario_top_keys() {
  return {
      text("name").means("the run's name (metrics.json and the services' logs carry it)"),
      text("description").optional().means("free text"),
      preset("aircraft", "aircraft").means("the aircraft model, `config/aircraft/<name>.yaml`"),
      preset("actuator", "actuators").means("the actuator preset, `config/actuators/<name>.yaml`"),
      preset("allocator", "allocators").means("the control allocator, `config/allocators/<name>.yaml`"),
      choice("reconfiguration", {"none", "truth", "detected"})
          .means("what the allocator flies around faults from: none; truth, the health the actuator bank "
                 "reports of the faults it injects; detected, the FDIR's diagnosis from measurements "
                 "(fcs/surface_diagnosis). A surface's column of Z is scaled by its effectiveness, a stuck or "
                 "hard-over one is fixed at its position"),
      preset("fdir", "fdir")
          .optional()
          .means("fault detection from measurements, `config/fdir/<name>.yaml` (docs/FDIR.md); absent: "
                 "no FDIR in the run"),
      preset("controller", "controllers").means("the controller, `config/controllers/<name>.yaml`"),
      number("duration_s", "s").greater(0).means("length of the run"),
      number("step_s", "s").greater(0).means("the loop's time step dt"),
      section("initial_state").means("x(0)"),
      number("initial_state.alpha_deg", "deg").means("angle of attack"),
      number("initial_state.beta_deg", "deg").means("sideslip"),
      number("initial_state.p_deg_s", "deg/s").means("roll rate"),
      number("initial_state.q_deg_s", "deg/s").means("pitch rate"),
      number("initial_state.r_deg_s", "deg/s").means("yaw rate"),
  };
}

std::vector<Key> scenario_reference_keys() {
  const std::string step = "{channel, value_deg | value_deg_s, start_s, end_s}";
  return {
      list("reference", "a list of steps " + step, "a mapping " + step)
          .means("the reference r = [alpha_ref, beta_ref, p_ref]: the sum of the steps active at t (start_s <= t "
                 "< end_s), 0 elsewhere"),
      choice("reference[].channel", {"alpha", "beta", "p"}).means("the reference this step adds to"),
      number("reference[].value_deg", "deg").when("channel", {"alpha", "beta"}).means("the step's height"),
      number("reference[].value_deg_s", "deg/s").when("channel", {"p"}).means("the step's height"),
      number("reference[].start_s", "s").at_least(0).means("when the step starts"),
      number("reference[].end_s", "s").means("when the step ends"),
  };
}

std::vector<Key> scenario_fault_keys() {
  const std::vector<std::string> growth = {"deadzone_growth", "backlash_growth"};
  return {
      list("faults", "a list of faults {surface, type, at_s, ...} (or [])", "a mapping {surface, type, at_s, ...}")
          .means("faults actuator_bank injects during the run (docs/FAULTS.md)"),
      choice("faults[].surface", surface_names()).means("the surface that fails"),
      choice("faults[].type", {"stuck", "hardover", "float", "loss_of_effectiveness", "bias", "rate_degradation",
                               "deadzone_growth", "backlash_growth", "oscillation"})
          .means("what happens to it"),
      text("faults[].id").optional().means("echoed on surface_health; absent: `<file>:faults[<i>]`"),
      number("faults[].at_s", "s").at_least(0).means("when the fault starts"),
      number("faults[].duration_s", "s").at_least(0).optional("0").means("how long it lasts (0: to the end)"),
      number("faults[].angle_deg", "deg")
          .optional()
          .when("type", {"stuck"})
          .means("stuck at this angle; absent: "
                 "at its position at onset"),
      choice("faults[].direction", {"latched", "upper", "lower"})
          .optional("latched")
          .when("type", {"hardover"})
          .means("the limit it runs to (latched: the side of the command at onset)"),
      number("faults[].factor")
          .when("type", {"loss_of_effectiveness", "rate_degradation"})
          .means("loss_of_effectiveness: the remaining effectiveness k; rate_degradation: the fraction of the rate "
                 "limit left"),
      number("faults[].bias_deg", "deg").when("type", {"bias"}).means("added to the surface's deflection"),
      number("faults[].growth_deg", "deg").when("type", growth).means("added width of the dead zone or backlash"),
      number("faults[].amplitude_deg", "deg").when("type", {"oscillation"}).means("amplitude of the oscillation"),
      number("faults[].frequency_hz", "Hz").greater(0).when("type", {"oscillation"}).means("its frequency"),
      choice("faults[].mode", {"liquid", "solid"})
          .when("type", {"oscillation"})
          .means("liquid: added to the deflection; solid: replaces it"),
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
  };
}

FileSchema scenario_schema() {
  FileSchema s{FileKind::kScenario,
               "scenario",
               "config/scenarios/*.yaml",
               "One run: the presets it combines (each resolved as `<scenario dir>/../<kind>/<name>.yaml`), "
               "its timing, initial state, reference and scheduled faults.",
               scenario_top_keys(),
               scenario_rules()};
  for (Key& k : scenario_reference_keys()) s.keys.push_back(std::move(k));
  for (Key& k : scenario_fault_keys()) s.keys.push_back(std::move(k));
  return s;
}

// ---------------------------------------------------------------- presets

FileSchema aircraft_schema() {
  const std::string each = "surfaces.<surface>";
  return {FileKind::kAircraft,
          "aircraft",
          "config/aircraft/*.yaml",
          "The linearised model x_dot = M x + Z_gamma gamma + f_delta(x) + Z_gamma d(x, gamma, t), x = [alpha, "
          "beta, p, q, r], and the surfaces' limits (paper eq. 45-49).",
          {
              text("name").optional().means("the model's name"),
              text("description").optional().means("free text"),
              matrix("M_si", kStates, kStates, "SI").means("state matrix M (eq. 47), x in rad and rad/s"),
              matrix("Z_gamma_si", kStates, kSurfaces, "SI")
                  .means("control effectiveness Z_gamma (eq. 47), gamma "
                         "in rad"),
              named("surfaces", "surface", surface_names()).means("one entry per surface (eq. 46)"),
              number(each + ".position_min_deg", "deg").means("lower position limit"),
              number(each + ".position_max_deg", "deg").means("upper position limit"),
              number(each + ".rate_limit_deg_s", "deg/s").greater(0).means("rate limit"),
              number(each + ".failsafe_position_deg", "deg")
                  .means("where actuator_bank slews the surface when "
                         "commands stop"),
              section("uncertainty_f_delta")
                  .means("f_delta(x) = gain [0, sin^2 beta, sin alpha cos p, cos^2 q, "
                         "yaw_factor sin^2(q r)] (eq. 49)"),
              flag("uncertainty_f_delta.enabled").means("whether the plant adds f_delta"),
              number("uncertainty_f_delta.gain").means("gain of f_delta"),
              number("uncertainty_f_delta.yaw_factor").means("factor of the yaw-rate row"),
              section("disturbance_d")
                  .means("d = gain_rad [w0 sin t, w1 cos alpha, w2 sin^2 t, w3 cos^2 t, w4 0] "
                         "per surface (eq. 49)"),
              flag("disturbance_d.enabled").means("whether the plant adds d"),
              number("disturbance_d.gain_rad", "rad").means("gain of d"),
              numbers("disturbance_d.weights", kSurfaces).means("w, one per surface"),
          },
          {{each + ".position_max_deg", "greater than `position_min_deg`"},
           {each + ".failsafe_position_deg", "within [position_min_deg, position_max_deg]"}}};
}

FileSchema actuator_schema() {
  return {FileKind::kActuator,
          "actuator",
          "config/actuators/*.yaml",
          "The actuators' input nonlinearity gamma = phi(u) (eq. 6-10) and lag, the same for every surface.",
          {
              text("description").optional().means("free text"),
              choice("nonlinearity", {"none", "dead_zone", "backlash"}).means("the input nonlinearity"),
              number("slope", "").greater(0).means("phi (eq. 6)"),
              number("lag_time_constant_s", "s").at_least(0).means("first-order lag (0: none)"),
              number("dead_zone_right_rad", "rad").greater(0).when("nonlinearity", {"dead_zone"}).means("z_r (eq. 7)"),
              number("dead_zone_left_rad", "rad")
                  .greater(0)
                  .when("nonlinearity", {"dead_zone"})
                  .means("z_l (eq. 7): the band is (-z_l, z_r)"),
              number("backlash_right_rad", "rad").greater(0).when("nonlinearity", {"backlash"}).means("Z_r (eq. 10)"),
              number("backlash_left_rad", "rad")
                  .bound(Op::kLess, 0, "Z_l < 0, eq. 10")
                  .when("nonlinearity", {"backlash"})
                  .means("Z_l (eq. 10)"),
              number("backlash_initial_output_rad", "rad")
                  .when("nonlinearity", {"backlash"})
                  .means("the backlash's output at t = 0"),
          },
          {}};
}

FileSchema allocator_schema() {
  const std::vector<std::string> wls = {"wls"};
  return {FileKind::kAllocator,
          "allocator",
          "config/allocators/*.yaml",
          "The control allocator: u from the virtual command v, Z u = v within the surfaces' position and rate "
          "limits.",
          {
              text("description").optional().means("free text"),
              choice("type", {"pseudo_inverse", "redistributed_pseudo_inverse", "wls"}).means("the method"),
              numbers("weights_B", kSurfaces)
                  .bound(Op::kGreater, 0, "")
                  .means("B's diagonal (A6); also W = B^-2 in "
                         "the controller design (eq. 16)"),
              section("wls")
                  .when("type", wls)
                  .means("min ||W_u (u - u_d)||^2 + gamma ||W_v (Z u - v)||^2 in the "
                         "position and rate box, by active set"),
              numbers("wls.W_u", kSurfaces).bound(Op::kGreater, 0, "").means("weights on u - u_d (1/rad)"),
              numbers("wls.W_v", kAxes)
                  .bound(Op::kGreater, 0, "")
                  .means("weights on Z u - v, roll, pitch, yaw "
                         "(s^2/rad)"),
              number("wls.gamma").greater(0).means("priority of Z u = v over u near u_d"),
              numbers("wls.u_desired_deg", kSurfaces, "deg").means("u_d, one per surface"),
              whole("wls.max_iterations", 1).means("active-set iterations per allocation"),
          },
          {}};
}

std::string watchable_topic_list() {
  std::string out;
  for (std::string_view t : node::watchable_topics()) out += (out.empty() ? "" : ", ") + std::string(t);
  return out;
}

// The watch and action tables (after cFS's Limit Checker: watchpoints feeding actionpoints).
std::vector<Key> fdir_table_keys() {
  const std::string watch = "{name, topic, field, comparison, limit*, persistence_steps, stale_age_ms, action}";
  return {
      list("watches", "a list of watches " + watch + " (or [])", "a mapping " + watch)
          .optional("[]")
          .means("limit checks on fields of the loop topics, each step after the residual test"),
      text("watches[].name").means("names the watch in events and logs"),
      text("watches[].topic").means("the topic whose newest sample the watch reads (`fcs/aircraft_state`, ...)"),
      text("watches[].field").means("the field, as fcs_dictionary.json names it (`x[0]`, `residual_rad[2]`)"),
      choice("watches[].comparison", comparison_names())
          .means("fails a step when value > limit, >=, <, <=, or |value| > limit"),
      number("watches[].limit").optional().means("the limit of a field without a unit"),
      number("watches[].limit_rad", "rad").optional().means("the limit of a field in rad"),
      number("watches[].limit_deg", "deg").optional().means("the limit of a field in rad, given in degrees"),
      number("watches[].limit_rad_s", "rad/s").optional().means("the limit of a field in rad/s"),
      number("watches[].limit_deg_s", "deg/s").optional().means("the limit of a field in rad/s, given in deg/s"),
      number("watches[].limit_rad_s2", "rad/s^2").optional().means("the limit of a field in rad/s^2"),
      number("watches[].limit_s", "s").optional().means("the limit of a field in s"),
      whole("watches[].persistence_steps", 1, kMaxInteger, "steps").means("failing steps in a row that fire it"),
      number("watches[].stale_age_ms", "ms")
          .at_least(0)
          .means("a sample older than this (sim time, against the step judged) is stale: the watch neither "
                 "fails nor passes"),
      text("watches[].action").means("the action it fires, by name"),
      list("actions", "a list of actions {name, type, ...} (or [])", "a mapping {name, type, ...}")
          .optional("[]")
          .means("what firing watches do"),
      text("actions[].name").means("what watches call it"),
      choice("actions[].type", {"event", "reconfigure", "park", "switch_allocator"})
          .means("event: raise fcs/event watch_fired; in active mode, through the diagnosis the allocator reads "
                 "(reconfiguration: detected), for the rest of the run: reconfigure isolates a surface with a "
                 "condition the allocator flies around, park has the allocator hold a surface at its fail-safe "
                 "position, switch_allocator switches the allocator preset"),
      choice("actions[].severity", severity_names()).means("the event's severity"),
      choice("actions[].surface", surface_names())
          .when("type", {"reconfigure", "park"})
          .means("the surface it isolates or parks"),
      choice("actions[].condition", {"stuck", "floating"})
          .when("type", {"reconfigure"})
          .means("stuck: fixed where it is when the action fires; floating: no effect"),
      preset("actions[].allocator", "allocators")
          .when("type", {"switch_allocator"})
          .means("the allocator preset switched to, `config/allocators/<name>.yaml`"),
      number("actions[].cooldown_ms", "ms")
          .at_least(0)
          .means("after firing, the action does not fire again for this long (sim time)"),
  };
}

FileSchema fdir_schema() {
  FileSchema s{
      FileKind::kFdir,
      "fdir",
      "config/fdir/*.yaml",
      "Fault detection, isolation and response from measurements (fcs-fdir, docs/FDIR.md): each surface's "
      "measured position against its healthy actuator model, thresholds and persistence, the watch and "
      "action tables, and what the run does once a fault is detected.",
      {
          text("description").optional().means("free text"),
          choice("mode", {"active", "passive", "disabled"})
              .means("active: the diagnosis may drive the allocator (reconfiguration: detected) and the "
                     "response; passive: reported only; disabled: no FDIR"),
          section("detection").means("the residual test, per surface"),
          number("detection.residual_threshold_deg", "deg")
              .greater(0)
              .means("|measured - model| above this fails a step"),
          whole("detection.persistence_steps", 1, kMaxInteger, "steps")
              .means("failing steps in a row before a detection"),
          whole("detection.recovery_steps", 1, kMaxInteger, "steps")
              .means("steps in a row on which the surface matches its healthy model where the fault would "
                     "not, before a recovery"),
          number("detection.still_threshold_deg", "deg")
              .at_least(0)
              .means("a surface that moved at most this in a step did not move"),
          number("detection.zero_tolerance_deg", "deg")
              .at_least(0)
              .means("a surface within this of 0 trails at zero (floating)"),
          number("detection.stop_tolerance_deg", "deg").at_least(0).means("within this of a limit: at the stop"),
          number("detection.fit_tolerance")
              .greater(0)
              .means("loss of effectiveness: the relative misfit of measured = k model allowed"),
          number("detection.full_rate_fraction")
              .greater(0)
              .means("a step moving at least this fraction of the rate limit moves at full rate (hard-over "
                     "slew); slower steady motion is a degraded rate"),
          section("response").optional().means("what the run does once a fault is detected (active mode)"),
          preset("response.allocator", "allocators")
              .optional()
              .means("switch the allocator to this preset at the first detection (needs reconfiguration: "
                     "detected)"),
      },
      {{"detection.full_rate_fraction", "at most 1"},
       {"detection.fit_tolerance", "less than 1"},
       {"watches[].name, actions[].name", "unique in the file"},
       {"watches[].topic", "a topic of fcs_dictionary.json an fdir watch reads: " + watchable_topic_list()},
       {"watches[].field", "a field of that topic's IDL type (fcs_dictionary.json) marked watchable"},
       {"watches[].limit*",
        "exactly one, the one the field's unit takes: none `limit`, rad `limit_rad` or `limit_deg`, rad/s "
        "`limit_rad_s` or `limit_deg_s`, rad/s^2 `limit_rad_s2`, s `limit_s`"},
       {"watches[].action", "the name of an entry of `actions`"}}};
  for (Key& k : fdir_table_keys()) s.keys.push_back(std::move(k));
  return s;
}

FileSchema controller_schema() {
  const std::vector<std::string> nn = {"adaptive_nn"};
  return {FileKind::kController,
          "controller",
          "config/controllers/*.yaml",
          "The controller: the baseline v_L = G0^-1 r - k1 Z1^T P x, or the adaptive RBF neural network on top of "
          "it (eq. 22-31).",
          {
              text("description").optional().means("free text"),
              choice("type", {"adaptive_nn", "baseline"}).means("the controller"),
              number("k1").greater(0).means("linear gain (eq. 22)"),
              numbers("riccati_J_diagonal", kStates)
                  .bound(Op::kGreater, 0, "J positive definite")
                  .means("J of the Riccati equation, diagonal (A7)"),
              number("riccati_max_relative_residual")
                  .greater(0)
                  .means("the design refuses a P with a larger "
                         "relative residual"),
              number("k2").at_least(0).when("type", nn).means("robust gain (rad/s^2)"),
              number("adaptation_gain_Gamma").at_least(0).when("type", nn).means("Gamma = this times I"),
              section("rbf").when("type", nn).means("the RBF network (A8)"),
              whole("rbf.nodes", 2).means("number of nodes"),
              number("rbf.center_min").means("lowest centre"),
              number("rbf.center_max").means("highest centre"),
              number("rbf.width_b").greater(0).means("width b"),
              choice("robust_term", {"sign", "saturation"})
                  .when("type", nn)
                  .means("v_Delta: -k2 sign(eta) or -k2 "
                         "sat(eta / delta)"),
              number("boundary_layer_delta").greater(0).when("type", nn).means("delta of sat(eta / delta) (A9)"),
          },
          {{"rbf.center_max", "greater than `rbf.center_min`"}}};
}

}  // namespace

const std::vector<FileSchema>& file_schemas() {
  static const std::vector<FileSchema> all = {services_schema(), scenario_schema(),  aircraft_schema(),
                                              actuator_schema(), allocator_schema(), controller_schema(),
                                              fdir_schema()};
  return all;
}

const FileSchema& file_schema(FileKind kind) {
  for (const FileSchema& s : file_schemas()) {
    if (s.kind == kind) return s;
  }
  throw std::logic_error("no schema for this file kind");
}

const FileSchema* file_schema(const std::string& name) {
  for (const FileSchema& s : file_schemas()) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::string parent_path(const std::string& schema_path) {
  const auto dot = schema_path.rfind('.');
  return dot == std::string::npos ? "" : schema_path.substr(0, dot);
}

std::string leaf_name(const std::string& schema_path) {
  const auto dot = schema_path.rfind('.');
  return dot == std::string::npos ? schema_path : schema_path.substr(dot + 1);
}

namespace {

const Key* declared(const FileSchema& schema, const std::string& schema_path) {
  for (const Key& k : schema.keys) {
    if (k.path == schema_path) return &k;
  }
  return nullptr;
}

// "faults[12]" -> "faults" and true; "faults" -> "faults" and false; "faults[x]" -> "" (not a path).
std::string strip_index(const std::string& segment, bool& indexed) {
  const auto open = segment.find('[');
  indexed = open != std::string::npos;
  if (!indexed) return segment;
  const std::string digits = segment.substr(open + 1, segment.size() - open - 2);
  const bool ok =
      segment.back() == ']' && !digits.empty() && digits.find_first_not_of("0123456789") == std::string::npos;
  return ok ? segment.substr(0, open) : "";
}

}  // namespace

const Key* find_key(const FileSchema& schema, const std::string& concrete_path) {
  std::string spath;
  const Key* k = nullptr;
  std::size_t from = 0;
  while (from <= concrete_path.size()) {
    const auto dot = concrete_path.find('.', from);
    const std::string segment = concrete_path.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
    from = dot == std::string::npos ? concrete_path.size() + 1 : dot + 1;
    bool indexed = false;
    const std::string name = strip_index(segment, indexed);
    if (name.empty()) return nullptr;
    const bool by_name = k != nullptr && k->type == Type::kNamedSections;
    if (by_name && std::find(k->values.begin(), k->values.end(), name) == k->values.end()) return nullptr;
    if (by_name) {
      spath.append(".<").append(k->noun).append(">");
    } else if (spath.empty()) {
      spath = name;
    } else {
      spath.append(".").append(name);
    }
    k = by_name ? nullptr : declared(schema, spath);
    if (!by_name && k == nullptr) return nullptr;
    if (indexed) {
      if (k == nullptr || k->type != Type::kList) return nullptr;
      spath += "[]";
      k = nullptr;
    }
  }
  return k;
}

}  // namespace fcs::config::schema
