// Every way a campaign file can be wrong, one table: each row breaks one thing of a valid campaign
// (kValid) in a private copy of config/ and states the loader's exact message -- the file, the key path
// and what was expected, as for scenarios (tests/unit/test_config_errors.cpp): a campaign is a file kind
// of the same schema, read by the same validator. A dispersed number's range is the bound of the key it
// sets. "{file}" stands for the campaign file, "{dir}" for the copy of config/.
#include "campaign_test_support.hpp"
#include "fcs/campaign/campaign.hpp"
#include "fcs/config/loader.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fcs::campaign {
namespace {

namespace fs = std::filesystem;

const char* const kValid = R"(name: t
base_scenario: paper-deadzone
duration_s: 2.0
variants:
  - {name: adaptive_nn, controller: adaptive_nn}
  - {name: baseline, controller: baseline}
dispersions:
  actuator.dead_zone_right_rad: {distribution: uniform, min: 0.0125, max: 0.05}
  actuator.slope: {distribution: normal, mean: 1.12, sigma: 0.1, min: 0.9, max: 1.35}
  aircraft.Z_gamma_scale.r: {distribution: uniform, min: 0.5, max: 1.5}
  reference[2].value_deg_s: {distribution: choice, values: [5, 10, 20]}
faults:
  - surface: {distribution: choice, values: [left_elevon, right_amt]}
    type: {distribution: choice, values: [stuck, loss_of_effectiveness]}
    at_s: {distribution: uniform, min: 0.5, max: 1.5}
    factor: {distribution: uniform, min: 0.2, max: 0.8}
envelope_period_s: 0.1
departure: {max_abs_alpha_deg: 15.0, max_abs_beta_deg: 10.0, max_abs_p_deg_s: 60.0}
worst: {metrics: [rms.alpha_deg, rms.beta_deg], runs_per_metric: 3}
)";

struct Case {
  const char* label;
  const char* from;  // replaced text of kValid (nullptr: the file is not written)
  const char* to;
  const char* expected;
};

std::ostream& operator<<(std::ostream& os, const Case& c) { return os << c.label; }

const char* const kSlope = "actuator.slope: {distribution: normal, mean: 1.12, sigma: 0.1, min: 0.9, max: 1.35}";
const char* const kWidth = "actuator.dead_zone_right_rad: {distribution: uniform, min: 0.0125, max: 0.05}";
const char* const kFactor = "factor: {distribution: uniform, min: 0.2, max: 0.8}";

// clang-format off
const Case kCases[] = {
  // ---- the file and its top level
  {"missing_file", nullptr, nullptr, "{file}: cannot open file"},
  {"not_a_mapping", kValid, "- a\n- b\n", "{file}: expected a mapping of keys at the top level, got a list of 2"},
  {"unknown_key", "envelope_period_s:", "envelope_period:",
   "{file}: key 'envelope_period' is not known here (known keys: name, kind, description, base_scenario, duration_s, variants, dispersions, faults, envelope_period_s, departure, worst, statistics)"},
  {"duplicate_key", "name: t\n", "name: t\nname: u\n", "{file}: key 'name' appears twice"},
  {"name_missing", "name: t\n", "", "{file}: key 'name' is missing"},
  {"name_with_a_slash", "name: t\n", "name: a/b\n",
   "{file}: key 'name': expected a name of letters, digits, '-' and '_' (it names files), got 'a/b'"},
  {"unknown_base_scenario", "base_scenario: paper-deadzone", "base_scenario: paper-deadzon",
   "{file}: key 'base_scenario': unknown scenarios preset 'paper-deadzon' (no file {dir}/scenarios/paper-deadzon.yaml; known: {scenarios})"},
  {"base_scenario_path", "base_scenario: paper-deadzone", "base_scenario: ../scenarios/paper-deadzone",
   "{file}: key 'base_scenario': expected a preset name (no path separators), got '../scenarios/paper-deadzone'"},
  {"duration_not_whole_steps", "duration_s: 2.0", "duration_s: 2.0005",
   "{file}: key 'duration_s': expected a whole number of steps of the base scenario's step_s (0.001 s), got '2.0005'"},
  {"duration_negative", "duration_s: 2.0", "duration_s: -2",
   "{file}: key 'duration_s': expected a finite number > 0, got '-2'"},

  // ---- variants
  {"variants_empty", "variants:\n  - {name: adaptive_nn, controller: adaptive_nn}\n  - {name: baseline, controller: baseline}\n", "variants: []\n",
   "{file}: key 'variants': expected a non-empty list of {name, controller, allocator, reconfiguration}, got a list of 0"},
  {"variant_unknown_controller", "controller: baseline}", "controller: basline}",
   "{file}: key 'variants[1].controller': unknown controllers preset 'basline' (no file {dir}/controllers/basline.yaml; known: adaptive_nn, adaptive_nn_sign, baseline)"},
  {"variant_unknown_key", "{name: baseline, controller: baseline}", "{name: baseline, controler: baseline}",
   "{file}: key 'variants[1].controler' is not known here (known keys: name, controller, allocator, fdir, reconfiguration)"},
  {"variant_unknown_fdir", "{name: baseline, controller: baseline}", "{name: baseline, controller: baseline, fdir: nope}",
   "{file}: key 'variants[1].fdir': unknown fdir preset 'nope' (no file {dir}/fdir/nope.yaml; known: default, limit-watches, wls-fault-tolerant-response)"},
  {"variant_fdir_response_without_detected", "{name: baseline, controller: baseline}", "{name: baseline, controller: baseline, fdir: wls-fault-tolerant-response}",
   "{file}: key 'variants[1].fdir': its fdir preset switches the allocator (response.allocator): needs reconfiguration: detected"},
  {"variant_detected_without_fdir", "{name: baseline, controller: baseline}", "{name: baseline, controller: baseline, reconfiguration: detected}",
   "{file}: key 'variants[1].reconfiguration': expected none or truth, or an fdir preset (the variant's or the base scenario's) in active mode, got 'detected'"},
  {"kind_unknown", "name: t\n", "name: t\nkind: tracking\n",
   "{file}: key 'kind': expected one of control, fdir, got 'tracking'"},
  {"kind_fdir_without_fdir", "name: t\n", "name: t\nkind: fdir\n",
   "{file}: key 'variants[0].fdir': a campaign of kind fdir flies every variant with FDIR: give the variant an fdir preset (the base scenario has none)"},
  {"variant_name_twice", "{name: baseline, controller: baseline}", "{name: adaptive_nn, controller: baseline}",
   "{file}: key 'variants[1].name': 'adaptive_nn' is already the name of variants[0]"},
  {"variant_name_with_a_dot", "{name: baseline,", "{name: base.line,",
   "{file}: key 'variants[1].name': expected a name of letters, digits, '-' and '_' (it names columns and directories), got 'base.line'"},
  {"variant_reconfiguration_not_bool", "{name: baseline, controller: baseline}", "{name: baseline, reconfiguration: maybe}",
   "{file}: key 'variants[1].reconfiguration': expected one of none, truth, detected, got 'maybe'"},

  // ---- dispersions: outside the physical range, named by key
  {"negative_width", kWidth, "actuator.dead_zone_right_rad: {distribution: uniform, min: -0.01, max: 0.05}",
   "{file}: key 'dispersions.actuator.dead_zone_right_rad.min': expected a number > 0 (the bound of actuator.dead_zone_right_rad), got '-0.01'"},
  {"zero_width_fixed", kWidth, "actuator.dead_zone_right_rad: 0",
   "{file}: key 'dispersions.actuator.dead_zone_right_rad': expected a number > 0 (the bound of actuator.dead_zone_right_rad), got '0'"},
  {"negative_width_in_a_choice", kWidth, "actuator.dead_zone_right_rad: {distribution: choice, values: [0.02, -0.02]}",
   "{file}: key 'dispersions.actuator.dead_zone_right_rad.values[1]': expected a number > 0 (the bound of actuator.dead_zone_right_rad), got '-0.02'"},
  {"slope_zero", kSlope, "actuator.slope: {distribution: normal, mean: 1.12, sigma: 0.1, min: 0, max: 1.35}",
   "{file}: key 'dispersions.actuator.slope.min': expected a number > 0 (the bound of actuator.slope), got '0'"},
  {"slope_negative_max", kSlope, "actuator.slope: {distribution: uniform, min: -2, max: -1}",
   "{file}: key 'dispersions.actuator.slope.min': expected a number > 0 (the bound of actuator.slope), got '-2'"},
  {"scale_negative", "aircraft.Z_gamma_scale.r: {distribution: uniform, min: 0.5, max: 1.5}", "aircraft.Z_gamma_scale.r: {distribution: uniform, min: -0.5, max: 1.5}",
   "{file}: key 'dispersions.aircraft.Z_gamma_scale.r.min': expected a number > 0 (a factor on the nominal effectiveness; a scale cannot change its sign), got '-0.5'"},
  {"disturbance_negative", kSlope, "aircraft.disturbance_d.gain_rad: {distribution: uniform, min: -0.01, max: 0.02}",
   "{file}: key 'dispersions.aircraft.disturbance_d.gain_rad.min': expected a number >= 0 (the bound of aircraft.disturbance_d.gain_rad), got '-0.01'"},
  {"rate_limit_zero", kSlope, "aircraft.surfaces.*.rate_limit_deg_s: {distribution: uniform, min: 0, max: 150}",
   "{file}: key 'dispersions.aircraft.surfaces.*.rate_limit_deg_s.min': expected a number > 0 (the bound of aircraft.surfaces.<surface>.rate_limit_deg_s), got '0'"},
  {"no_dead_zone_to_disperse", "base_scenario: paper-deadzone", "base_scenario: paper-backlash",
   "{file}: key 'dispersions.actuator.dead_zone_right_rad': the base scenario's actuator preset 'backlash' has nonlinearity backlash: it has no dead_zone_right_rad to disperse (nonlinearity dead_zone has)"},
  {"backlash_left_not_negative", kWidth, "actuator.backlash_left_rad: {distribution: uniform, min: -0.02, max: 0.01}",
   "{file}: key 'dispersions.actuator.backlash_left_rad.max': expected a number < 0 (the bound of actuator.backlash_left_rad: Z_l < 0, eq. 10), got '0.01'"},
  {"amt_limits_crossed", kSlope, "aircraft.surfaces.left_amt.position_max_deg: {distribution: uniform, min: -5, max: 60}",
   "{file}: key 'dispersions.aircraft.surfaces.left_amt.position_max_deg': lets left_amt's position_max_deg fall to or below its position_min_deg"},
  {"two_parameters_one_value", kSlope, "actuator.dead_zone_width_rad: {distribution: uniform, min: 0.01, max: 0.02}",
   "{file}: key 'dispersions.actuator.dead_zone_width_rad': sets actuator.dead_zone_right_rad, which 'dispersions.actuator.dead_zone_right_rad' already sets"},
  {"wildcard_overlaps_row", kSlope, "aircraft.Z_gamma_scale.*.left_amt: {distribution: uniform, min: 0.9, max: 1.1}",
   "{file}: key 'dispersions.aircraft.Z_gamma_scale.r': sets aircraft.Z_gamma_si.r.left_amt, which 'dispersions.aircraft.Z_gamma_scale.*.left_amt' already sets"},
  {"unknown_parameter", kSlope, "actuator.sloop: 1.1",
   "{file}: key 'dispersions.actuator.sloop': not a parameter that can be dispersed (known: aircraft.Z_gamma_si.<row>.<surface>, aircraft.Z_gamma_scale.<row>.<surface>, aircraft.Z_gamma_scale.<row>, aircraft.uncertainty_f_delta.gain, aircraft.uncertainty_f_delta.yaw_factor, aircraft.disturbance_d.gain_rad, aircraft.disturbance_d.weights.<surface>, aircraft.surfaces.<surface>.rate_limit_deg_s, aircraft.surfaces.<surface>.position_min_deg, aircraft.surfaces.<surface>.position_max_deg, actuator.slope, actuator.dead_zone_width_rad, actuator.dead_zone_right_rad, actuator.dead_zone_left_rad, actuator.backlash_gap_rad, actuator.backlash_right_rad, actuator.backlash_left_rad, initial_state.alpha_deg, initial_state.beta_deg, initial_state.p_deg_s, initial_state.q_deg_s, initial_state.r_deg_s, reference[<i>].value_deg, reference[<i>].value_deg_s; <row> is alpha, beta, p, q, r or *; <surface> is left_elevon, right_elevon, pitch_flap, left_amt, right_amt or *; <i> the index of an entry of the base scenario's list)"},
  {"unknown_surface", kSlope, "aircraft.surfaces.rudder.rate_limit_deg_s: 100",
   "{file}: key 'dispersions.aircraft.surfaces.rudder.rate_limit_deg_s': not a parameter that can be dispersed (known: aircraft.Z_gamma_si.<row>.<surface>, aircraft.Z_gamma_scale.<row>.<surface>, aircraft.Z_gamma_scale.<row>, aircraft.uncertainty_f_delta.gain, aircraft.uncertainty_f_delta.yaw_factor, aircraft.disturbance_d.gain_rad, aircraft.disturbance_d.weights.<surface>, aircraft.surfaces.<surface>.rate_limit_deg_s, aircraft.surfaces.<surface>.position_min_deg, aircraft.surfaces.<surface>.position_max_deg, actuator.slope, actuator.dead_zone_width_rad, actuator.dead_zone_right_rad, actuator.dead_zone_left_rad, actuator.backlash_gap_rad, actuator.backlash_right_rad, actuator.backlash_left_rad, initial_state.alpha_deg, initial_state.beta_deg, initial_state.p_deg_s, initial_state.q_deg_s, initial_state.r_deg_s, reference[<i>].value_deg, reference[<i>].value_deg_s; <row> is alpha, beta, p, q, r or *; <surface> is left_elevon, right_elevon, pitch_flap, left_amt, right_amt or *; <i> the index of an entry of the base scenario's list)"},
  {"reference_out_of_range", "reference[2].value_deg_s:", "reference[3].value_deg_s:",
   "{file}: key 'dispersions.reference[3].value_deg_s': the base scenario's reference has 3 entries (reference[0] to reference[2])"},
  {"reference_wrong_unit", "reference[2].value_deg_s:", "reference[2].value_deg:",
   "{file}: key 'dispersions.reference[2].value_deg': the base scenario's reference[2] has channel p: it has no value_deg to disperse (channel alpha or beta has)"},

  // ---- distributions
  {"unknown_distribution", kSlope, "actuator.slope: {distribution: lognormal, min: 0.9, max: 1.35}",
   "{file}: key 'dispersions.actuator.slope.distribution': expected one of uniform, normal, choice, got 'lognormal'"},
  {"distribution_is_a_list", kSlope, "actuator.slope: [0.9, 1.35]",
   "{file}: key 'dispersions.actuator.slope': expected a number or a mapping {distribution: uniform | normal | choice, ...}, got a list of 2"},
  {"uniform_bounds_reversed", kSlope, "actuator.slope: {distribution: uniform, min: 1.35, max: 0.9}",
   "{file}: key 'dispersions.actuator.slope.max': expected a number greater than min (1.35), got '0.9'"},
  {"uniform_extra_key", kSlope, "actuator.slope: {distribution: uniform, min: 0.9, max: 1.35, sigma: 0.1}",
   "{file}: key 'dispersions.actuator.slope.sigma' is not known here (known keys: distribution, min, max)"},
  {"normal_without_bounds", kSlope, "actuator.slope: {distribution: normal, mean: 1.12, sigma: 0.1}",
   "{file}: key 'dispersions.actuator.slope.min' is missing"},
  {"normal_sigma_zero", "sigma: 0.1,", "sigma: 0,",
   "{file}: key 'dispersions.actuator.slope.sigma': expected a finite number > 0, got '0'"},
  {"normal_bounds_in_the_tail", kSlope, "actuator.slope: {distribution: normal, mean: 1.12, sigma: 0.1, min: 1.4, max: 1.6}",
   "{file}: key 'dispersions.actuator.slope': expected bounds [min, max] that hold at least 1 % of the normal distribution (they hold 0.255 %)"},
  {"choice_empty", "values: [5, 10, 20]", "values: []",
   "{file}: key 'dispersions.reference[2].value_deg_s.values': expected a non-empty list of numbers, got a list of 0"},
  {"choice_not_a_number", "values: [5, 10, 20]", "values: [5, ten, 20]",
   "{file}: key 'dispersions.reference[2].value_deg_s.values[1]': expected a number, got 'ten'"},
  {"choice_weights_count", "values: [5, 10, 20]}", "values: [5, 10, 20], weights: [1, 2]}",
   "{file}: key 'dispersions.reference[2].value_deg_s.weights': expected a list of 3 weights (one per value), got a list of 2"},
  {"choice_weight_zero", "values: [5, 10, 20]}", "values: [5, 10, 20], weights: [1, 0, 1]}",
   "{file}: key 'dispersions.reference[2].value_deg_s.weights[1]': expected a weight > 0, got '0'"},

  // ---- faults
  {"fault_unknown_surface", "values: [left_elevon, right_amt]", "values: [left_elevon, rudder]",
   "{file}: key 'faults[0].surface.values[1]': expected one of left_elevon, right_elevon, pitch_flap, left_amt, right_amt, got 'rudder'"},
  {"fault_unknown_type", "values: [stuck, loss_of_effectiveness]", "values: [stuck, jammed]",
   "{file}: key 'faults[0].type.values[1]': expected one of stuck, hardover, float, loss_of_effectiveness, bias, rate_degradation, deadzone_growth, backlash_growth, oscillation, got 'jammed'"},
  {"fault_surface_uniform", "surface: {distribution: choice, values: [left_elevon, right_amt]}", "surface: {distribution: uniform, min: 0, max: 4}",
   "{file}: key 'faults[0].surface.distribution': expected one of choice, got 'uniform'"},
  {"fault_after_the_run", "at_s: {distribution: uniform, min: 0.5, max: 1.5}", "at_s: {distribution: uniform, min: 0.5, max: 2.5}",
   "{file}: key 'faults[0].at_s.max': expected a time within the run [0, duration_s) = [0, 2) s, got '2.5'"},
  {"fault_missing_factor", kFactor, "",
   "{file}: key 'faults[0].factor' is missing (a loss_of_effectiveness fault needs it)"},
  {"fault_factor_above_one", kFactor, "factor: {distribution: uniform, min: 0.2, max: 1.2}",
   "{file}: key 'faults[0].factor.max': expected a factor in [0, 1] (loss_of_effectiveness), got '1.2'"},
  {"fault_unused_key", kFactor, "factor: 0.5\n    bias_deg: 1.0",
   "{file}: key 'faults[0].bias_deg' is not used by any of the fault types drawn (stuck, loss_of_effectiveness)"},
  {"fault_stuck_angle_outside_limits", kFactor, "factor: 0.5\n    angle_deg: {distribution: uniform, min: -10, max: 10}",
   "{file}: key 'faults[0].angle_deg.min': expected an angle within every candidate surface's limits [0, 30] deg, got '-10'"},
  {"fault_unknown_key", kFactor, "factor: 0.5\n    onset_s: 1.0",
   "{file}: key 'faults[0].onset_s' is not known here (known keys: surface, type, at_s, duration_s, angle_deg, direction, factor, bias_deg, growth_deg, amplitude_deg, frequency_hz, mode)"},

  // ---- outputs
  {"envelope_not_whole_steps", "envelope_period_s: 0.1", "envelope_period_s: 0.0015",
   "{file}: key 'envelope_period_s': expected a whole number of steps of step_s (0.001 s), no longer than the run, got '0.0015'"},
  {"departure_missing", "departure: {max_abs_alpha_deg: 15.0, max_abs_beta_deg: 10.0, max_abs_p_deg_s: 60.0}\n", "",
   "{file}: key 'departure' is missing"},
  {"departure_negative", "max_abs_beta_deg: 10.0", "max_abs_beta_deg: -10.0",
   "{file}: key 'departure.max_abs_beta_deg': expected a finite number > 0, got '-10.0'"},
  {"worst_unknown_metric", "metrics: [rms.alpha_deg, rms.beta_deg]", "metrics: [rms.alpha_deg, rms.gamma_deg]",
   "{file}: key 'worst.metrics[1]': expected one of rms.alpha_deg, rms.beta_deg, rms.p_deg_s, max_abs.alpha_deg, max_abs.beta_deg, max_abs.p_deg_s, total_variation_deg.left_elevon, total_variation_deg.right_elevon, total_variation_deg.pitch_flap, total_variation_deg.left_amt, total_variation_deg.right_amt, saturation_fraction.left_elevon, saturation_fraction.right_elevon, saturation_fraction.pitch_flap, saturation_fraction.left_amt, saturation_fraction.right_amt, allocation_error_rms, got 'rms.gamma_deg'"},
  {"confidence_one", "envelope_period_s: 0.1", "envelope_period_s: 0.1\nstatistics: {confidence: 1}",
   "{file}: key 'statistics.confidence': expected a fraction in (0, 1), got '1'"},
  {"confidence_zero", "envelope_period_s: 0.1", "envelope_period_s: 0.1\nstatistics: {confidence: 0}",
   "{file}: key 'statistics.confidence': expected a finite number > 0, got '0'"},
  {"bootstrap_too_few", "envelope_period_s: 0.1", "envelope_period_s: 0.1\nstatistics: {bootstrap_resamples: 10}",
   "{file}: key 'statistics.bootstrap_resamples': expected a whole number in [100, 100000], got '10'"},
  {"until_check_zero", "envelope_period_s: 0.1", "envelope_period_s: 0.1\nstatistics: {until_check_every: 0}",
   "{file}: key 'statistics.until_check_every': expected a whole number in [1, 1000000000], got '0'"},
  {"worst_runs_zero", "runs_per_metric: 3", "runs_per_metric: 0",
   "{file}: key 'worst.runs_per_metric': expected a whole number in [1, 100], got '0'"},
};
// clang-format on

class CampaignErrors : public ::testing::TestWithParam<Case> {
 protected:
  test::ConfigCopy config_{"campaign_errors"};
};

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) {
    s.replace(at, from.size(), to);
  }
  return s;
}

TEST_P(CampaignErrors, ExactMessage) {
  const Case& c = GetParam();
  const std::string file = config_.campaign("t");
  if (c.from != nullptr) {
    std::string text = kValid;
    const auto at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << "kValid does not contain '" << c.from << "'";
    text.replace(at, std::string(c.from).size(), c.to);
    std::ofstream(file, std::ios::trunc) << text;
  }
  std::string message;
  try {
    load_campaign(file);
    FAIL() << c.label << ": loaded without complaint";
  } catch (const config::ConfigError& e) {
    message = e.what();
  } catch (const std::exception& e) {
    FAIL() << c.label << ": threw something other than ConfigError: " << e.what();
  }
  // The presets the loader knows: the scenarios shipped in config/ (copied), by name.
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(config_.path() / "scenarios")) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  std::string scenarios;
  for (const std::string& n : names) scenarios += (scenarios.empty() ? "" : ", ") + n;
  EXPECT_EQ(message, replace_all(replace_all(replace_all(c.expected, "{file}", file), "{dir}", config_.path().string()),
                                 "{scenarios}", scenarios));
}

INSTANTIATE_TEST_SUITE_P(Table, CampaignErrors, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& p) { return std::string(p.param.label); });

// The table's own sanity: kValid loads, so each row fails for its edit alone; every shipped campaign loads.
TEST(CampaignErrorsTable, TheValidCampaignAndTheShippedOnesLoad) {
  test::ConfigCopy config("campaign_errors_valid");
  std::ofstream(config.campaign("t")) << kValid;
  EXPECT_NO_THROW(load_campaign(config.campaign("t")));
  for (const auto& e : fs::directory_iterator(config.path() / "campaigns")) {
    EXPECT_NO_THROW(load_campaign(e.path().string())) << e.path();
  }
}

}  // namespace
}  // namespace fcs::campaign
