// Every way a config file can be wrong, one table: the scenario, the presets it names
// (aircraft, actuator, allocator, controller, fdir) and config/services.yaml. Each row breaks one file of a
// private copy of config/ and states the loader's exact message: the file, the key path and what was
// expected ("{dir}" stands for the copy's directory).
#include "fcs/config/loader.hpp"
#include "fcs/config/services.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fcs {
namespace {

namespace fs = std::filesystem;
using config::ConfigError;

enum class Loader { kScenario, kServices, kAircraft, kActuator, kAllocator, kController };

struct Case {
  const char* label;
  Loader loader;
  const char* load;  // the file handed to the loader, relative to the copy of config/
  const char* edit;  // the file broken (relative); nullptr: none
  const char* from;  // replaced text; nullptr: the whole file becomes `to` (and `to` nullptr: it is deleted)
  const char* to;
  const char* expected;  // the exact message, {dir} = the copy's directory
};

std::ostream& operator<<(std::ostream& os, const Case& c) { return os << c.label; }

constexpr Loader S = Loader::kScenario;
constexpr Loader V = Loader::kServices;
const char* const kNone = "scenarios/paper-none.yaml";
const char* const kDeadzone = "scenarios/paper-deadzone.yaml";
const char* const kFault = "scenarios/fault-stuck-left-elevon.yaml";
const char* const kDetected = "scenarios/fault-stuck-left-elevon-wls-detected.yaml";
const char* const kWatches = "scenarios/fault-float-right-elevon-watches.yaml";
const char* const kWatchTable = "fdir/limit-watches.yaml";
const char* const kServicesYaml = "services.yaml";

// clang-format off
const Case kCases[] = {
  // ---- the file itself
  {"missing_scenario", S, "scenarios/nothing.yaml", nullptr, nullptr, nullptr,
   "{dir}/scenarios/nothing.yaml: cannot open file"},
  {"missing_preset_file", S, kNone, "controllers/adaptive_nn.yaml", nullptr, nullptr,
   "{dir}/scenarios/paper-none.yaml: key 'controller': unknown controllers preset 'adaptive_nn' (no file {dir}/controllers/adaptive_nn.yaml; known: adaptive_nn_sign, baseline)"},
  {"missing_services", V, "services.yaml", "services.yaml", nullptr, nullptr,
   "{dir}/services.yaml: cannot open file"},
  {"not_yaml_at_all", S, kNone, kNone, nullptr, "just a sentence, not a mapping\n",
   "{dir}/scenarios/paper-none.yaml: expected a mapping of keys at the top level, got 'just a sentence, not a mapping'"},
  {"empty_file", S, kNone, kNone, nullptr, "",
   "{dir}/scenarios/paper-none.yaml: expected a mapping of keys at the top level, got nothing (null)"},
  {"top_level_list", V, kServicesYaml, kServicesYaml, nullptr, "- a\n- b\n",
   "{dir}/services.yaml: expected a mapping of keys at the top level, got a list of 2"},
  {"yaml_syntax_unclosed_list", S, kNone, kNone, "duration_s: 20.0", "duration_s: [20.0",
   "{dir}/scenarios/paper-none.yaml:10:7: YAML syntax error: end of sequence flow not found"},
  {"yaml_syntax_bad_indent", S, kNone, "actuators/none.yaml", "slope: 1.0", "slope: 1.0\n  extra: 2",
   "{dir}/actuators/none.yaml:5:8: YAML syntax error: illegal map value"},
  {"yaml_syntax_services", V, kServicesYaml, kServicesYaml, "status_period_ms: 200", "status_period_ms: {200",
   "{dir}/services.yaml:6:20: YAML syntax error: end of map flow not found"},
  {"key_is_a_list", S, kNone, kNone, "name: paper-none", "? [a, b]\n: 1\nname: paper-none",
   "{dir}/scenarios/paper-none.yaml: a top-level key is a list of 2, expected a plain name"},
  {"duplicate_key", S, kNone, kNone, "step_s: 0.001", "step_s: 0.001\nstep_s: 0.002",
   "{dir}/scenarios/paper-none.yaml: key 'step_s' appears twice"},
  {"duplicate_nested_key", S, kNone, "controllers/adaptive_nn.yaml", "  nodes: 64", "  nodes: 64\n  nodes: 32",
   "{dir}/controllers/adaptive_nn.yaml: key 'rbf.nodes' appears twice"},
  {"duplicate_services_key", V, kServicesYaml, kServicesYaml, "status_period_ms: 200", "status_period_ms: 200\nstatus_period_ms: 100",
   "{dir}/services.yaml: key 'status_period_ms' appears twice"},

  // ---- scenario: missing, unknown, wrong kind, wrong type
  {"scenario_missing_key", S, kNone, kNone, "duration_s: 20.0\n", "",
   "{dir}/scenarios/paper-none.yaml: key 'duration_s' is missing"},
  {"scenario_unknown_key", S, kNone, kNone, "duration_s:", "duraton_s:",
   "{dir}/scenarios/paper-none.yaml: key 'duraton_s' is not known here (known keys: name, description, aircraft, actuator, allocator, reconfiguration, fdir, controller, duration_s, step_s, initial_state, reference, faults, parameter_changes)"},
  {"scenario_name_is_a_list", S, kNone, kNone, "name: paper-none", "name: [paper, none]",
   "{dir}/scenarios/paper-none.yaml: key 'name': expected a non-empty string, got a list of 2"},
  {"scenario_name_empty", S, kNone, kNone, "name: paper-none", "name: ''",
   "{dir}/scenarios/paper-none.yaml: key 'name': expected a non-empty string, got ''"},
  {"duration_text", S, kNone, kNone, "duration_s: 20.0", "duration_s: twenty",
   "{dir}/scenarios/paper-none.yaml: key 'duration_s': expected a finite number > 0, got 'twenty'"},
  {"duration_nan", S, kNone, kNone, "duration_s: 20.0", "duration_s: .nan",
   "{dir}/scenarios/paper-none.yaml: key 'duration_s': expected a finite number > 0, got '.nan'"},
  {"duration_inf", S, kNone, kNone, "duration_s: 20.0", "duration_s: .inf",
   "{dir}/scenarios/paper-none.yaml: key 'duration_s': expected a finite number > 0, got '.inf'"},
  {"step_negative", S, kNone, kNone, "step_s: 0.001", "step_s: -0.001",
   "{dir}/scenarios/paper-none.yaml: key 'step_s': expected a finite number > 0, got '-0.001'"},
  {"step_longer_than_run", S, kNone, kNone, "step_s: 0.001", "step_s: 30",
   "{dir}/scenarios/paper-none.yaml: key 'step_s': expected a step no longer than duration_s, got '30'"},
  {"step_not_dividing_duration", S, kNone, kNone, "step_s: 0.001", "step_s: 0.003",
   "{dir}/scenarios/paper-none.yaml: key 'duration_s': expected a whole number of steps of step_s, got '20.0'"},
  {"too_many_steps", S, kNone, kNone, "step_s: 0.001", "step_s: 1.0e-9",
   "{dir}/scenarios/paper-none.yaml: key 'duration_s': expected at most 1e9 steps of step_s, got '20.0'"},
  {"reconfiguration_not_a_choice", S, kNone, kNone, "reconfiguration: none", "reconfiguration: maybe",
   "{dir}/scenarios/paper-none.yaml: key 'reconfiguration': expected one of none, truth, detected, got 'maybe'"},
  {"initial_state_is_a_list", S, kNone, kNone, "initial_state: {alpha_deg: 0, beta_deg: 0, p_deg_s: 0, q_deg_s: 0, r_deg_s: 0}", "initial_state: [0, 0, 0, 0, 0]",
   "{dir}/scenarios/paper-none.yaml: key 'initial_state': expected a mapping, got a list of 5"},
  {"initial_state_missing_entry", S, kNone, kNone, "q_deg_s: 0, r_deg_s: 0}", "q_deg_s: 0}",
   "{dir}/scenarios/paper-none.yaml: key 'initial_state.r_deg_s' is missing"},
  {"initial_state_unit_missing", S, kNone, kNone, "{alpha_deg: 0,", "{alpha: 0,",
   "{dir}/scenarios/paper-none.yaml: key 'initial_state.alpha' is not known here (known keys: alpha_deg, beta_deg, p_deg_s, q_deg_s, r_deg_s)"},
  {"initial_state_nan", S, kNone, kNone, "beta_deg: 0, p_deg_s", "beta_deg: .nan, p_deg_s",
   "{dir}/scenarios/paper-none.yaml: key 'initial_state.beta_deg': expected a finite number, got '.nan'"},
  {"preset_name_with_path", S, kNone, kNone, "aircraft: ice101", "aircraft: ../aircraft/ice101",
   "{dir}/scenarios/paper-none.yaml: key 'aircraft': expected a preset name (no path separators), got '../aircraft/ice101'"},
  {"unknown_aircraft", S, kNone, kNone, "aircraft: ice101", "aircraft: ice102",
   "{dir}/scenarios/paper-none.yaml: key 'aircraft': unknown aircraft preset 'ice102' (no file {dir}/aircraft/ice102.yaml; known: ice101)"},
  {"unknown_actuator", S, kNone, kNone, "actuator: none", "actuator: deadzon",
   "{dir}/scenarios/paper-none.yaml: key 'actuator': unknown actuators preset 'deadzon' (no file {dir}/actuators/deadzon.yaml; known: backlash, deadzone, none)"},
  {"unknown_allocator", S, kNone, kNone, "allocator: pseudo_inverse", "allocator: pinv",
   "{dir}/scenarios/paper-none.yaml: key 'allocator': unknown allocators preset 'pinv' (no file {dir}/allocators/pinv.yaml; known: pseudo_inverse, redistributed_pseudo_inverse, wls, wls_fault_tolerant)"},

  // ---- scenario: reference steps
  {"reference_is_a_mapping", S, kNone, kNone,
   "reference:\n  - {channel: alpha, value_deg: 5.0, start_s: 7.0, end_s: 13.0}\n  - {channel: beta, value_deg: 0.0, start_s: 0.0, end_s: 20.0}\n  - {channel: p, value_deg_s: 10.0, start_s: 6.0, end_s: 16.0}\n",
   "reference: {channel: alpha}\n",
   "{dir}/scenarios/paper-none.yaml: key 'reference': expected a list of steps {channel, value_deg | value_deg_s, start_s, end_s}, got a mapping"},
  {"reference_entry_is_text", S, kNone, kNone, "  - {channel: beta, value_deg: 0.0, start_s: 0.0, end_s: 20.0}", "  - beta",
   "{dir}/scenarios/paper-none.yaml: key 'reference[1]': expected a mapping {channel, value_deg | value_deg_s, start_s, end_s}, got 'beta'"},
  {"unknown_channel", S, kNone, kNone, "{channel: beta,", "{channel: gamma,",
   "{dir}/scenarios/paper-none.yaml: key 'reference[1].channel': expected one of alpha, beta, p, got 'gamma'"},
  {"reference_wrong_unit", S, kNone, kNone, "{channel: p, value_deg_s:", "{channel: p, value_deg:",
   "{dir}/scenarios/paper-none.yaml: key 'reference[2].value_deg' is not known here (known keys: channel, value_deg_s, start_s, end_s)"},
  {"reference_end_before_start", S, kNone, kNone, "start_s: 7.0, end_s: 13.0", "start_s: 7.0, end_s: 6.0",
   "{dir}/scenarios/paper-none.yaml: key 'reference[0].end_s': expected a time after start_s, got '6.0'"},
  {"reference_negative_start", S, kNone, kNone, "start_s: 7.0, end_s: 13.0", "start_s: -1, end_s: 13.0",
   "{dir}/scenarios/paper-none.yaml: key 'reference[0].start_s': expected a finite number >= 0, got '-1'"},
  {"reference_value_inf", S, kNone, kNone, "value_deg: 5.0", "value_deg: -.inf",
   "{dir}/scenarios/paper-none.yaml: key 'reference[0].value_deg': expected a finite number, got '-.inf'"},

  // ---- scenario: faults
  {"faults_is_a_mapping", S, kNone, kNone, "faults: []", "faults: {left_elevon: stuck}",
   "{dir}/scenarios/paper-none.yaml: key 'faults': expected a list of faults {surface, type, at_s, ...} (or []), got a mapping"},
  {"fault_unknown_surface", S, kFault, kFault, "{surface: left_elevon,", "{surface: left_aileron,",
   "{dir}/scenarios/fault-stuck-left-elevon.yaml: key 'faults[0].surface': expected one of left_elevon, right_elevon, pitch_flap, left_amt, right_amt, got 'left_aileron'"},
  {"fault_unknown_type", S, kFault, kFault, "type: stuck,", "type: jammed,",
   "{dir}/scenarios/fault-stuck-left-elevon.yaml: key 'faults[0].type': expected one of stuck, hardover, float, loss_of_effectiveness, bias, rate_degradation, deadzone_growth, backlash_growth, oscillation, got 'jammed'"},
  {"fault_missing_time", S, kFault, kFault, " at_s: 8.0,", "",
   "{dir}/scenarios/fault-stuck-left-elevon.yaml: key 'faults[0].at_s' is missing"},
  {"fault_key_of_another_type", S, kFault, kFault, "at_s: 8.0,", "at_s: 8.0, factor: 0.5,",
   "{dir}/scenarios/fault-stuck-left-elevon.yaml: key 'faults[0].factor' is not known here (known keys: surface, type, id, at_s, duration_s, angle_deg)"},
  {"fault_angle_beyond_limits", S, kFault, kFault, "at_s: 8.0,", "at_s: 8.0, angle_deg: 45,",
   "{dir}/scenarios/fault-stuck-left-elevon.yaml: key 'faults[0]': stuck angle 45.000000 deg is outside the surface's limits [-30.000000 deg, 30.000000 deg] (surface left_elevon)"},
  {"fault_factor_out_of_range", S, kFault, kFault, "type: stuck, at_s: 8.0,", "type: loss_of_effectiveness, factor: 1.5, at_s: 8.0,",
   "{dir}/scenarios/fault-stuck-left-elevon.yaml: key 'faults[0]': loss_of_effectiveness factor must be in [0, 1], got 1.500000 (surface left_elevon)"},
  {"fault_nan_bias", S, kFault, kFault, "type: stuck, at_s: 8.0,", "type: bias, bias_deg: .nan, at_s: 8.0,",
   "{dir}/scenarios/fault-stuck-left-elevon.yaml: key 'faults[0].bias_deg': expected a finite number, got '.nan'"},
  {"fault_negative_duration", S, kFault, kFault, "at_s: 8.0,", "at_s: 8.0, duration_s: -2,",
   "{dir}/scenarios/fault-stuck-left-elevon.yaml: key 'faults[0].duration_s': expected a finite number >= 0, got '-2'"},
  {"fault_after_the_run", S, kFault, kFault, "at_s: 8.0,", "at_s: 25.0,",
   "{dir}/scenarios/fault-stuck-left-elevon.yaml: key 'faults[0].at_s': expected a time within the run [0, duration_s), got '25.0'"},
  {"fault_duplicate_id", S, kFault, kFault, "id: stuck-left-elevon}", "id: stuck-left-elevon}\n  - {surface: right_elevon, type: float, at_s: 9.0, id: stuck-left-elevon}",
   "{dir}/scenarios/fault-stuck-left-elevon.yaml: key 'faults[1].id': 'stuck-left-elevon' is already the id of faults[0]"},
  {"fault_oscillation_mode", S, kFault, kFault, "type: stuck, at_s: 8.0,", "type: oscillation, amplitude_deg: 1, frequency_hz: 2, mode: gel, at_s: 8.0,",
   "{dir}/scenarios/fault-stuck-left-elevon.yaml: key 'faults[0].mode': expected one of liquid, solid, got 'gel'"},

  // ---- aircraft preset
  {"aircraft_unknown_key", S, kNone, "aircraft/ice101.yaml", "M_si:", "M_typo:",
   "{dir}/aircraft/ice101.yaml: key 'M_typo' is not known here (known keys: name, description, M_si, Z_gamma_si, surfaces, uncertainty_f_delta, disturbance_d)"},
  {"aircraft_matrix_four_rows", S, kNone, "aircraft/ice101.yaml", "  - [ 0.0,    -0.8887, -0.0299,  0.0,    -0.0156 ]\n", "",
   "{dir}/aircraft/ice101.yaml: key 'M_si': expected a 5x5 matrix (a list of 5 rows of 5 numbers), got a list of 4"},
  {"aircraft_matrix_short_row", S, kNone, "aircraft/ice101.yaml", "[-0.5971,  0.0,     0.0,    -0.5099,  0.0    ]", "[-0.5971,  0.0,     0.0,    -0.5099]",
   "{dir}/aircraft/ice101.yaml: key 'M_si[3]': expected a row of 5 numbers (the whole key must be a 5x5 matrix (a list of 5 rows of 5 numbers)), got a list of 4"},
  {"aircraft_matrix_text", S, kNone, "aircraft/ice101.yaml", "[-0.3,     0.3,     0.0,", "[-0.3,     0.3,     zero,",
   "{dir}/aircraft/ice101.yaml: key 'Z_gamma_si[4][2]': expected a number, got 'zero'"},
  {"aircraft_matrix_nan", S, kNone, "aircraft/ice101.yaml", "[ 0.0,    -8.2125, -0.7849,", "[ 0.0,    -8.2125, .nan,",
   "{dir}/aircraft/ice101.yaml: key 'M_si[2][2]': expected a finite number, got '.nan'"},
  {"aircraft_unknown_surface", S, kNone, "aircraft/ice101.yaml", "  right_amt:", "  rudder:",
   "{dir}/aircraft/ice101.yaml: key 'surfaces.rudder': unknown surface (known: left_elevon, right_elevon, pitch_flap, left_amt, right_amt)"},
  {"aircraft_limits_inverted", S, kNone, "aircraft/ice101.yaml", "pitch_flap:   {position_min_deg: -30, position_max_deg: 30,", "pitch_flap:   {position_min_deg: 30, position_max_deg: -30,",
   "{dir}/aircraft/ice101.yaml: key 'surfaces.pitch_flap.position_max_deg': expected a number greater than position_min_deg (30), got '-30'"},
  {"aircraft_negative_rate", S, kNone, "aircraft/ice101.yaml", "rate_limit_deg_s: 50,", "rate_limit_deg_s: -50,",
   "{dir}/aircraft/ice101.yaml: key 'surfaces.pitch_flap.rate_limit_deg_s': expected a finite number > 0, got '-50'"},
  {"aircraft_failsafe_outside_limits", S, kNone, "aircraft/ice101.yaml", "position_max_deg: 60, rate_limit_deg_s: 150, failsafe_position_deg: 0}\n  right_amt", "position_max_deg: 60, rate_limit_deg_s: 150, failsafe_position_deg: -5}\n  right_amt",
   "{dir}/aircraft/ice101.yaml: key 'surfaces.left_amt.failsafe_position_deg': expected a number within [position_min_deg, position_max_deg], got '-5'"},
  {"aircraft_flag_not_bool", S, kNone, "aircraft/ice101.yaml", "enabled: true\n  gain:", "enabled: yes please\n  gain:",
   "{dir}/aircraft/ice101.yaml: key 'uncertainty_f_delta.enabled': expected true or false, got 'yes please'"},
  {"aircraft_weights_four", S, kNone, "aircraft/ice101.yaml", "weights: [0.35, 1.0, 0.1, 1.0, 0.0]", "weights: [0.35, 1.0, 0.1, 1.0]",
   "{dir}/aircraft/ice101.yaml: key 'disturbance_d.weights': expected a list of 5 numbers, got a list of 4"},

  // ---- actuator preset
  {"actuator_unknown_nonlinearity", S, kDeadzone, "actuators/deadzone.yaml", "nonlinearity: dead_zone", "nonlinearity: deadband",
   "{dir}/actuators/deadzone.yaml: key 'nonlinearity': expected one of none, dead_zone, backlash, got 'deadband'"},
  {"actuator_slope_list", S, kDeadzone, "actuators/deadzone.yaml", "slope: 1.12", "slope: [1.12, 1.0]",
   "{dir}/actuators/deadzone.yaml: key 'slope': expected a finite number > 0, got a list of 2"},
  {"actuator_dead_zone_negative", S, kDeadzone, "actuators/deadzone.yaml", "dead_zone_right_rad: 0.025", "dead_zone_right_rad: -0.025",
   "{dir}/actuators/deadzone.yaml: key 'dead_zone_right_rad': expected a finite number > 0, got '-0.025'"},
  {"actuator_key_of_another_kind", S, kDeadzone, "actuators/deadzone.yaml", "slope: 1.12", "slope: 1.12\nbacklash_right_rad: 0.01",
   "{dir}/actuators/deadzone.yaml: key 'backlash_right_rad' is not known here (known keys: description, nonlinearity, slope, lag_time_constant_s, dead_zone_right_rad, dead_zone_left_rad)"},
  {"actuator_backlash_left_positive", S, "scenarios/paper-backlash.yaml", "actuators/backlash.yaml", "backlash_left_rad: -0.017452006980802792", "backlash_left_rad: 0.017452006980802792",
   "{dir}/actuators/backlash.yaml: key 'backlash_left_rad': expected a number < 0 (Z_l < 0, eq. 10), got '0.017452006980802792'"},
  {"actuator_lag_negative", S, kNone, "actuators/none.yaml", "lag_time_constant_s: 0.0", "lag_time_constant_s: -0.1",
   "{dir}/actuators/none.yaml: key 'lag_time_constant_s': expected a finite number >= 0, got '-0.1'"},

  // ---- allocator preset
  {"allocator_unknown_type", S, kNone, "allocators/pseudo_inverse.yaml", "type: pseudo_inverse", "type: pinv",
   "{dir}/allocators/pseudo_inverse.yaml: key 'type': expected one of pseudo_inverse, redistributed_pseudo_inverse, wls, got 'pinv'"},
  {"allocator_weight_zero", S, kNone, "allocators/pseudo_inverse.yaml", "[1.0, 1.0, 1.0, 1.0, 1.0]", "[1.0, 0.0, 1.0, 1.0, 1.0]",
   "{dir}/allocators/pseudo_inverse.yaml: key 'weights_B[1]': expected a number > 0, got '0.0'"},
  {"allocator_wls_iterations_text", Loader::kAllocator, "allocators/wls.yaml", "allocators/wls.yaml", "max_iterations: 100", "max_iterations: lots",
   "{dir}/allocators/wls.yaml: key 'wls.max_iterations': expected a whole number >= 1, got 'lots'"},
  {"allocator_wls_gamma_inf", Loader::kAllocator, "allocators/wls.yaml", "allocators/wls.yaml", "gamma: 1.0e6", "gamma: .inf",
   "{dir}/allocators/wls.yaml: key 'wls.gamma': expected a finite number > 0, got '.inf'"},
  {"allocator_wls_missing_section", Loader::kAllocator, "allocators/wls.yaml", "allocators/wls.yaml", "wls:\n", "wls_:\n",
   "{dir}/allocators/wls.yaml: key 'wls_' is not known here (known keys: description, type, weights_B, wls)"},

  // ---- controller preset
  {"controller_missing_k1", S, kNone, "controllers/adaptive_nn.yaml", "k1: 1.5", "",
   "{dir}/controllers/adaptive_nn.yaml: key 'k1' is missing"},
  {"controller_k1_negative", S, kNone, "controllers/adaptive_nn.yaml", "k1: 1.5", "k1: -1",
   "{dir}/controllers/adaptive_nn.yaml: key 'k1': expected a finite number > 0, got '-1'"},
  {"controller_nodes_fraction", S, kNone, "controllers/adaptive_nn.yaml", "nodes: 64", "nodes: 6.4",
   "{dir}/controllers/adaptive_nn.yaml: key 'rbf.nodes': expected a whole number >= 2, got '6.4'"},
  {"controller_centres_inverted", S, kNone, "controllers/adaptive_nn.yaml", "center_max: 4.0", "center_max: -3.0",
   "{dir}/controllers/adaptive_nn.yaml: key 'rbf.center_max': expected a number greater than rbf.center_min, got '-3.0'"},
  {"controller_J_scalar", S, kNone, "controllers/adaptive_nn.yaml", "riccati_J_diagonal: [1, 1, 1, 1, 1]", "riccati_J_diagonal: 1",
   "{dir}/controllers/adaptive_nn.yaml: key 'riccati_J_diagonal': expected a list of 5 numbers, got '1'"},
  {"controller_J_not_positive", S, kNone, "controllers/adaptive_nn.yaml", "riccati_J_diagonal: [1, 1, 1, 1, 1]", "riccati_J_diagonal: [1, 1, 0, 1, 1]",
   "{dir}/controllers/adaptive_nn.yaml: key 'riccati_J_diagonal[2]': expected a number > 0 (J positive definite), got '0'"},
  {"controller_unknown_robust_term", S, kNone, "controllers/adaptive_nn.yaml", "robust_term: saturation", "robust_term: signum",
   "{dir}/controllers/adaptive_nn.yaml: key 'robust_term': expected one of sign, saturation, got 'signum'"},
  {"controller_unknown_type", S, kNone, "controllers/adaptive_nn.yaml", "type: adaptive_nn", "type: pid",
   "{dir}/controllers/adaptive_nn.yaml: key 'type': expected one of adaptive_nn, baseline, got 'pid'"},
  {"controller_rbf_unknown_key", S, kNone, "controllers/adaptive_nn.yaml", "width_b: 0.25", "width: 0.25",
   "{dir}/controllers/adaptive_nn.yaml: key 'rbf.width' is not known here (known keys: nodes, center_min, center_max, width_b)"},

  // ---- services.yaml
  {"services_missing_key", V, kServicesYaml, kServicesYaml, "failsafe_hold_ms: 50", "",
   "{dir}/services.yaml: key 'failsafe_hold_ms' is missing"},
  {"services_unknown_key", V, kServicesYaml, kServicesYaml, "status_period_ms: 200", "status_period_ms: 200\ndeadline_msec: 5",
   "{dir}/services.yaml: key 'deadline_msec' is not known here (known keys: qos_profiles_file, default_domain_id, status_period_ms, match_timeout_s, lockstep_step_timeout_ms, finish_timeout_ms, final_status_ack_timeout_ms, failsafe_hold_ms, fault_ack_timeout_s, fault_settle_ms, fault_delivery_timeout_ms, rejection_log_limit, input_gap_log_limit, input_gap_event_limit, silence_confirm_ms, surface_state_hold_after_ms, realtime_fifo_priority, sample_limits, controller, launch, statistics, monitor, refly)"},
  {"services_fifo_priority_too_high", V, kServicesYaml, kServicesYaml, "realtime_fifo_priority: 10", "realtime_fifo_priority: 100",
   "{dir}/services.yaml: key 'realtime_fifo_priority': expected a whole number in [0, 99], got '100'"},
  {"services_fifo_priority_fraction", V, kServicesYaml, kServicesYaml, "realtime_fifo_priority: 10", "realtime_fifo_priority: 2.5",
   "{dir}/services.yaml: key 'realtime_fifo_priority': expected a whole number in [0, 99], got '2.5'"},
  {"services_negative_timeout", V, kServicesYaml, kServicesYaml, "lockstep_step_timeout_ms: 5000", "lockstep_step_timeout_ms: -5",
   "{dir}/services.yaml: key 'lockstep_step_timeout_ms': expected a finite number > 0, got '-5'"},
  {"services_hold_text", V, kServicesYaml, kServicesYaml, "failsafe_hold_ms: 50", "failsafe_hold_ms: soon",
   "{dir}/services.yaml: key 'failsafe_hold_ms': expected a finite number >= 0, got 'soon'"},
  {"services_domain_out_of_range", V, kServicesYaml, kServicesYaml, "default_domain_id: 0", "default_domain_id: 300",
   "{dir}/services.yaml: key 'default_domain_id': expected a whole number in [0, 232], got '300'"},
  {"services_log_limit_negative", V, kServicesYaml, kServicesYaml, "rejection_log_limit: 20", "rejection_log_limit: -1",
   "{dir}/services.yaml: key 'rejection_log_limit': expected a whole number >= 0, got '-1'"},
  {"services_limit_nan", V, kServicesYaml, kServicesYaml, "angle_abs_max_rad: 3.141592653589793", "angle_abs_max_rad: .nan",
   "{dir}/services.yaml: key 'sample_limits.angle_abs_max_rad': expected a finite number > 0, got '.nan'"},
  {"services_stop_before_ack", V, kServicesYaml, kServicesYaml, "stop_timeout_s: 5", "stop_timeout_s: 0.5",
   "{dir}/services.yaml: key 'launch.stop_timeout_s': must exceed final_status_ack_timeout_ms, or services are killed while saying goodbye"},
  {"services_monitor_unknown_key", V, kServicesYaml, kServicesYaml, "discovery_s: 3", "discovery_sec: 3",
   "{dir}/services.yaml: key 'monitor.discovery_sec' is not known here (known keys: discovery_s, refresh_period_ms, events_shown, stale_after_ms, secure_wait_s)"},
  {"services_qos_file_missing", V, kServicesYaml, kServicesYaml, "qos_profiles_file: qos/fcs_profiles.xml", "qos_profiles_file: qos/none.xml",
   "{dir}/services.yaml: key 'qos_profiles_file': expected an existing QoS profile file, got 'qos/none.xml' ({dir}/qos/none.xml: no such file)"},
  {"services_qos_file_is_a_directory", V, kServicesYaml, kServicesYaml, "qos_profiles_file: qos/fcs_profiles.xml", "qos_profiles_file: qos",
   "{dir}/services.yaml: key 'qos_profiles_file': expected an existing QoS profile file, got 'qos' ({dir}/qos: not a regular file)"},
  // ---- FDIR (config/fdir/*.yaml and the scenario keys that name it)
  {"fdir_negative_persistence", S, kDetected, "fdir/default.yaml", "persistence_steps: 10 ", "persistence_steps: -3 ",
   "{dir}/fdir/default.yaml: key 'detection.persistence_steps': expected a whole number >= 1, got '-3'"},
  {"fdir_unknown_key", S, kDetected, "fdir/default.yaml", "residual_threshold_deg:", "residual_treshold_deg:",
   "{dir}/fdir/default.yaml: key 'detection.residual_treshold_deg' is not known here (known keys: residual_threshold_deg, persistence_steps, recovery_steps, still_threshold_deg, zero_tolerance_deg, stop_tolerance_deg, fit_tolerance, full_rate_fraction)"},
  {"fdir_unknown_mode", S, kDetected, "fdir/default.yaml", "mode: active", "mode: eager",
   "{dir}/fdir/default.yaml: key 'mode': expected one of active, passive, disabled, got 'eager'"},
  {"fdir_full_rate_fraction_above_one", S, kDetected, "fdir/default.yaml", "full_rate_fraction: 0.95", "full_rate_fraction: 1.5",
   "{dir}/fdir/default.yaml: key 'detection.full_rate_fraction': expected a number at most 1, got '1.5'"},
  {"fdir_unknown_preset", S, kDetected, kDetected, "fdir: default", "fdir: defualt",
   "{dir}/scenarios/fault-stuck-left-elevon-wls-detected.yaml: key 'fdir': unknown fdir preset 'defualt' (no file {dir}/fdir/defualt.yaml; known: default, limit-watches, wls-fault-tolerant-response)"},
  // ---- FDIR watch tables (config/fdir/limit-watches.yaml): topics and fields from the IDL and the bus table
  {"watch_unknown_topic", S, kWatches, kWatchTable, "topic: fcs/aircraft_state, field: \"x[0]\"", "topic: fcs/aircraft_sate, field: \"x[0]\"",
   "{dir}/fdir/limit-watches.yaml: key 'watches[0].topic': expected a topic an fdir watch reads (fcs/aircraft_state, fcs/surface_state, fcs/surface_diagnosis), got 'fcs/aircraft_sate'"},
  {"watch_topic_not_watchable", S, kWatches, kWatchTable, "topic: fcs/aircraft_state, field: \"x[0]\"", "topic: fcs/surface_health, field: \"x[0]\"",
   "{dir}/fdir/limit-watches.yaml: key 'watches[0].topic': expected a topic an fdir watch reads (fcs/aircraft_state, fcs/surface_state, fcs/surface_diagnosis), got 'fcs/surface_health'"},
  {"watch_unknown_field", S, kWatches, kWatchTable, "field: \"x[0]\"", "field: \"alpha\"",
   "{dir}/fdir/limit-watches.yaml: key 'watches[0].field': expected a field of fcs/aircraft_state (step, sim_time_s, x[0..4]), got 'alpha'"},
  {"watch_field_index_out_of_range", S, kWatches, kWatchTable, "field: \"residual_rad[0]\"", "field: \"residual_rad[5]\"",
   "{dir}/fdir/limit-watches.yaml: key 'watches[2].field': expected a field of fcs/surface_diagnosis (step, sim_time_s, condition[0..4], confidence[0..4], detected_step[0..4], position_rad[0..4], residual_rad[0..4], stuck_position_rad[0..4], effectiveness[0..4], rate_fraction[0..4], parked[0..4], allocator_action), got 'residual_rad[5]'"},
  {"watch_field_not_watchable", S, kWatches, kWatchTable, "field: \"x[0]\"", "field: \"publish_time_ns\"",
   "{dir}/fdir/limit-watches.yaml: key 'watches[0].field': expected a watchable field of fcs/aircraft_state (step, sim_time_s, x[0..4]), got 'publish_time_ns'"},
  {"watch_negative_persistence", S, kWatches, kWatchTable, "persistence_steps: 20, stale_age_ms: 5, action: envelope_warning}", "persistence_steps: -20, stale_age_ms: 5, action: envelope_warning}",
   "{dir}/fdir/limit-watches.yaml: key 'watches[0].persistence_steps': expected a whole number >= 1, got '-20'"},
  {"watch_negative_stale_age", S, kWatches, kWatchTable, "stale_age_ms: 5, action: envelope_warning}", "stale_age_ms: -5, action: envelope_warning}",
   "{dir}/fdir/limit-watches.yaml: key 'watches[0].stale_age_ms': expected a finite number >= 0, got '-5'"},
  {"watch_limit_in_the_wrong_unit", S, kWatches, kWatchTable, "limit_deg_s: 60", "limit_deg: 60",
   "{dir}/fdir/limit-watches.yaml: key 'watches[1].limit_deg': field x[2] of fcs/aircraft_state is in rad/s: give limit_rad_s or limit_deg_s instead"},
  {"watch_without_limit", S, kWatches, kWatchTable, "limit_deg: 12,", "",
   "{dir}/fdir/limit-watches.yaml: key 'watches[0]': needs a limit: field x[0] of fcs/aircraft_state is in rad, give limit_rad or limit_deg"},
  {"watch_unknown_comparison", S, kWatches, kWatchTable, "comparison: abs_gt, limit_deg: 12", "comparison: above, limit_deg: 12",
   "{dir}/fdir/limit-watches.yaml: key 'watches[0].comparison': expected one of gt, ge, lt, le, abs_gt, got 'above'"},
  {"watch_unknown_action", S, kWatches, kWatchTable, "action: isolate_right_amt}", "action: isolate_right_amtt}",
   "{dir}/fdir/limit-watches.yaml: key 'watches[6].action': expected the name of an action of this file (envelope_warning, isolate_left_elevon, isolate_right_elevon, isolate_pitch_flap, isolate_left_amt, isolate_right_amt, fault_tolerant_allocator), got 'isolate_right_amtt'"},
  {"watch_duplicate_name", S, kWatches, kWatchTable, "name: roll_rate_envelope", "name: alpha_envelope",
   "{dir}/fdir/limit-watches.yaml: key 'watches[1].name': 'alpha_envelope' is already the name of watches[0]"},
  {"action_without_surface", S, kWatches, kWatchTable, "type: reconfigure, severity: error, surface: left_elevon, condition", "type: reconfigure, severity: error, condition",
   "{dir}/fdir/limit-watches.yaml: key 'actions[1].surface' is missing"},
  {"action_unknown_condition", S, kWatches, kWatchTable, "surface: left_elevon, condition: floating", "surface: left_elevon, condition: lost",
   "{dir}/fdir/limit-watches.yaml: key 'actions[1].condition': expected one of stuck, floating, got 'lost'"},
  {"action_negative_cooldown", S, kWatches, kWatchTable, "cooldown_ms: 1000", "cooldown_ms: -1",
   "{dir}/fdir/limit-watches.yaml: key 'actions[0].cooldown_ms': expected a finite number >= 0, got '-1'"},
  {"switch_allocator_without_preset", S, kWatches, kWatchTable, "type: switch_allocator, severity: warning, allocator: wls_fault_tolerant,", "type: switch_allocator, severity: warning,",
   "{dir}/fdir/limit-watches.yaml: key 'actions[6].allocator' is missing"},
  {"switch_allocator_unknown_preset", S, kWatches, kWatchTable, "allocator: wls_fault_tolerant,", "allocator: wls_fault_tolerent,",
   "{dir}/fdir/limit-watches.yaml: key 'actions[6].allocator': unknown allocators preset 'wls_fault_tolerent' (no file {dir}/allocators/wls_fault_tolerent.yaml; known: pseudo_inverse, redistributed_pseudo_inverse, wls, wls_fault_tolerant)"},
  {"switch_allocator_without_detected", S, kWatches, kWatches, "reconfiguration: detected", "reconfiguration: truth",
   "{dir}/scenarios/fault-float-right-elevon-watches.yaml: key 'fdir': expected an fdir preset without park or switch_allocator actions (its action fault_tolerant_allocator), or reconfiguration: detected, got 'limit-watches'"},
  {"detected_without_fdir", S, kDetected, kDetected, "fdir: default ", "# fdir: default ",
   "{dir}/scenarios/fault-stuck-left-elevon-wls-detected.yaml: key 'reconfiguration': expected truth or none, or an fdir preset in active mode, got 'detected'"},
  {"detected_from_passive_fdir", S, kDetected, "fdir/default.yaml", "mode: active", "mode: passive",
   "{dir}/scenarios/fault-stuck-left-elevon-wls-detected.yaml: key 'reconfiguration': expected truth or none, or an fdir preset in active mode, got 'detected'"},
  {"response_without_detected", S, kFault, kFault, "reconfiguration: none", "fdir: wls-fault-tolerant-response\nreconfiguration: none",
   "{dir}/scenarios/fault-stuck-left-elevon.yaml: key 'fdir': expected an fdir preset without response.allocator, or reconfiguration: detected, got 'wls-fault-tolerant-response'"},
  // ---- parameter_changes: each entry checked as the run will apply it (docs/PARAMETERS.md)
  {"change_out_of_range", S, kNone, kNone, "faults: []", "faults: []\nparameter_changes: [{step: 100, key: controller.k1, value: -3}]",
   "{dir}/scenarios/paper-none.yaml: key 'parameter_changes[0].value': controller.k1 must be a finite number > 0, got -3"},
  {"change_unknown_key", S, kNone, kNone, "faults: []", "faults: []\nparameter_changes: [{step: 100, key: controller.k9, value: 3}]",
   "{dir}/scenarios/paper-none.yaml: key 'parameter_changes[0].key': unknown key 'controller.k9': the scenario's config tree has no such key (fcs-param list names the tunable ones)"},
  {"change_wrong_type", S, kNone, kNone, "faults: []", "faults: []\nparameter_changes: [{step: 100, key: controller.k1, value: fast}]",
   "{dir}/scenarios/paper-none.yaml: key 'parameter_changes[0].value': controller.k1 takes a number, got 'fast'"},
  {"change_not_tunable", S, kNone, kNone, "faults: []", "faults: []\nparameter_changes: [{step: 100, key: step_s, value: 0.002}]",
   "{dir}/scenarios/paper-none.yaml: key 'parameter_changes[0].key': step_s is not tunable at run time: only gains, adaptation rates, allocator weights and preset, FDIR thresholds and watch limits, and the references are (not the model, the step or the loop's topology)"},
  {"change_model_not_tunable", S, kNone, kNone, "faults: []", "faults: []\nparameter_changes: [{step: 100, key: aircraft.surfaces.left_elevon.rate_limit_deg_s, value: 10}]",
   "{dir}/scenarios/paper-none.yaml: key 'parameter_changes[0].key': aircraft.surfaces.left_elevon.rate_limit_deg_s is not tunable at run time: only gains, adaptation rates, allocator weights and preset, FDIR thresholds and watch limits, and the references are (not the model, the step or the loop's topology)"},
  {"change_list_too_short", S, kNone, kNone, "faults: []", "faults: []\nparameter_changes: [{step: 100, key: allocator.weights_B, value: [1, 2]}]",
   "{dir}/scenarios/paper-none.yaml: key 'parameter_changes[0].value': allocator.weights_B takes 5 numbers, got 2"},
  {"change_beyond_the_run", S, kNone, kNone, "faults: []", "faults: []\nparameter_changes: [{step: 20000, key: controller.k1, value: 3}]",
   "{dir}/scenarios/paper-none.yaml: key 'parameter_changes[0].step': expected a step of the run [0, 20000), got '20000'"},
  {"changes_out_of_order", S, kNone, kNone, "faults: []", "faults: []\nparameter_changes: [{step: 100, key: controller.k1, value: 3}, {step: 50, key: controller.k1, value: 2}]",
   "{dir}/scenarios/paper-none.yaml: key 'parameter_changes[1].step': expected a step no earlier than the change before it (step order), got '50'"},
  {"change_without_fdir", S, kNone, kNone, "faults: []", "faults: []\nparameter_changes: [{step: 100, key: fdir.detection.persistence_steps, value: 3}]",
   "{dir}/scenarios/paper-none.yaml: key 'parameter_changes[0]': fdir.detection.persistence_steps: the run has no fdir (its scenario names no fdir preset in active or passive mode)"},
  {"change_missing_value", S, kNone, kNone, "faults: []", "faults: []\nparameter_changes: [{step: 100, key: controller.k1}]",
   "{dir}/scenarios/paper-none.yaml: key 'parameter_changes[0].value' is missing"},
};
// clang-format on

std::string read_text(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string replace_all(std::string s, const std::string& what, const std::string& with) {
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + with.size())) {
    s.replace(at, what.size(), with);
  }
  return s;
}

class ConfigErrors : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    for (const char* kind : {"aircraft", "actuators", "allocators", "controllers", "fdir", "scenarios", "qos"}) {
      fs::copy(test::config_dir() / kind, dir_.path() / kind, fs::copy_options::recursive);
    }
    fs::copy_file(test::config_dir() / "services.yaml", dir_.path() / "services.yaml");
  }
  test::TempDir dir_{"config_errors"};
};

TEST_P(ConfigErrors, ExactMessage) {
  const Case& c = GetParam();
  if (c.edit != nullptr) {
    const fs::path file = dir_.path() / c.edit;
    if (c.from == nullptr && c.to == nullptr) {
      ASSERT_TRUE(fs::remove(file)) << file;
    } else if (c.from == nullptr) {
      std::ofstream(file, std::ios::trunc) << c.to;
    } else {
      std::string text = read_text(file);
      const auto at = text.find(c.from);
      ASSERT_NE(at, std::string::npos) << "the shipped " << c.edit << " no longer contains '" << c.from
                                       << "': update this row";
      text.replace(at, std::string(c.from).size(), c.to);
      std::ofstream(file, std::ios::trunc) << text;
    }
  }
  const std::string path = (dir_.path() / c.load).string();
  std::string message;
  try {
    switch (c.loader) {
      case Loader::kScenario:
        config::load_scenario(path);
        break;
      case Loader::kServices:
        config::load_services_config(path);
        break;
      case Loader::kAircraft:
        config::load_aircraft(path);
        break;
      case Loader::kActuator:
        config::load_actuator_preset(path);
        break;
      case Loader::kAllocator:
        config::load_allocator(path);
        break;
      case Loader::kController:
        config::load_controller(path);
        break;
    }
    FAIL() << c.label << ": loaded without complaint";
  } catch (const ConfigError& e) {
    message = e.what();
  } catch (const std::exception& e) {
    FAIL() << c.label << ": threw something other than ConfigError: " << e.what();
  }
  EXPECT_EQ(message, replace_all(c.expected, "{dir}", dir_.path().string()));
}

INSTANTIATE_TEST_SUITE_P(Table, ConfigErrors, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& p) { return std::string(p.param.label); });

// The table's own sanity: every shipped file it starts from loads, so each row fails for its edit alone.
TEST(ConfigErrorsTable, TheUneditedFilesLoad) {
  EXPECT_NO_THROW(config::load_scenario(test::scenario_path("paper-none")));
  EXPECT_NO_THROW(config::load_scenario(test::scenario_path("paper-deadzone")));
  EXPECT_NO_THROW(config::load_scenario(test::scenario_path("paper-backlash")));
  EXPECT_NO_THROW(config::load_scenario(test::scenario_path("fault-stuck-left-elevon")));
  EXPECT_NO_THROW(config::load_scenario(test::scenario_path("fault-stuck-left-elevon-wls-detected")));
  EXPECT_NO_THROW(config::load_allocator((test::config_dir() / "allocators" / "wls.yaml").string()));
  EXPECT_NO_THROW(config::load_services_config((test::config_dir() / "services.yaml").string()));
}

}  // namespace
}  // namespace fcs
