// Shared by the campaign tests: a private copy of config/ with the test campaigns in its campaigns/,
// and a field-by-field, bit-for-bit comparison of two scenarios.
#pragma once

#include "fcs/scenario.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>

namespace fcs::test {

// config/ copied (presets, scenarios, QoS, services.yaml, the shipped campaigns) plus
// tests/campaign/campaigns/*.yaml in its campaigns/.
class ConfigCopy {
 public:
  explicit ConfigCopy(const std::string& tag) : dir_(tag) {
    namespace fs = std::filesystem;
    for (const char* kind :
         {"aircraft", "actuators", "allocators", "controllers", "scenarios", "qos", "campaigns", "fdir"}) {
      fs::copy(config_dir() / kind, dir_.path() / kind, fs::copy_options::recursive);
    }
    fs::copy_file(config_dir() / "services.yaml", dir_.path() / "services.yaml");
    for (const auto& e : fs::directory_iterator(source_dir() / "tests" / "campaign" / "campaigns")) {
      fs::copy_file(e.path(), dir_.path() / "campaigns" / e.path().filename());
    }
  }
  const std::filesystem::path& path() const { return dir_.path(); }
  std::string campaign(const std::string& name) const {
    return (dir_.path() / "campaigns" / (name + ".yaml")).string();
  }

 private:
  TempDir dir_;
};

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <typename A, typename B>
void expect_same_matrix(const A& a, const B& b, const std::string& what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  for (int i = 0; i < a.rows(); ++i) {
    for (int j = 0; j < a.cols(); ++j) {
      EXPECT_TRUE(same_bits(a(i, j), b(i, j)))
          << what << "(" << i << ", " << j << "): " << a(i, j) << " vs " << b(i, j);
    }
  }
}

#define FCS_EXPECT_SAME(a, b, what) \
  EXPECT_TRUE(::fcs::test::same_bits((a), (b))) << (what) << ": " << (a) << " vs " << (b)

// Everything a run depends on, compared bit for bit (names too; source_file is where it was read).
inline void expect_same_scenario(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.name, b.name);
  expect_same_matrix(a.aircraft.M, b.aircraft.M, "M");
  expect_same_matrix(a.aircraft.Z_gamma, b.aircraft.Z_gamma, "Z_gamma");
  for (int i = 0; i < kSurfaces; ++i) {
    const auto& la = a.aircraft.limits[static_cast<std::size_t>(i)];
    const auto& lb = b.aircraft.limits[static_cast<std::size_t>(i)];
    const std::string s(kSurfaceNames[static_cast<std::size_t>(i)]);
    FCS_EXPECT_SAME(la.position_min_rad, lb.position_min_rad, s + " position_min_rad");
    FCS_EXPECT_SAME(la.position_max_rad, lb.position_max_rad, s + " position_max_rad");
    FCS_EXPECT_SAME(la.rate_limit_rad_s, lb.rate_limit_rad_s, s + " rate_limit_rad_s");
    FCS_EXPECT_SAME(la.failsafe_position_rad, lb.failsafe_position_rad, s + " failsafe_position_rad");
  }
  EXPECT_EQ(a.aircraft.uncertainty_enabled, b.aircraft.uncertainty_enabled);
  FCS_EXPECT_SAME(a.aircraft.f_delta_gain, b.aircraft.f_delta_gain, "f_delta_gain");
  FCS_EXPECT_SAME(a.aircraft.f_delta_yaw_factor, b.aircraft.f_delta_yaw_factor, "f_delta_yaw_factor");
  EXPECT_EQ(a.aircraft.disturbance_enabled, b.aircraft.disturbance_enabled);
  FCS_EXPECT_SAME(a.aircraft.disturbance_gain_rad, b.aircraft.disturbance_gain_rad, "disturbance_gain_rad");
  expect_same_matrix(a.aircraft.disturbance_weights, b.aircraft.disturbance_weights, "disturbance_weights");

  EXPECT_EQ(a.actuator_preset_name, b.actuator_preset_name);
  EXPECT_EQ(a.actuator.kind, b.actuator.kind);
  FCS_EXPECT_SAME(a.actuator.slope, b.actuator.slope, "slope");
  FCS_EXPECT_SAME(a.actuator.deadzone_right_rad, b.actuator.deadzone_right_rad, "deadzone_right_rad");
  FCS_EXPECT_SAME(a.actuator.deadzone_left_rad, b.actuator.deadzone_left_rad, "deadzone_left_rad");
  FCS_EXPECT_SAME(a.actuator.backlash_right_rad, b.actuator.backlash_right_rad, "backlash_right_rad");
  FCS_EXPECT_SAME(a.actuator.backlash_left_rad, b.actuator.backlash_left_rad, "backlash_left_rad");
  FCS_EXPECT_SAME(a.actuator.backlash_initial_output_rad, b.actuator.backlash_initial_output_rad,
                  "backlash_initial_output_rad");
  FCS_EXPECT_SAME(a.actuator.lag_time_constant_s, b.actuator.lag_time_constant_s, "lag_time_constant_s");

  EXPECT_EQ(a.allocator.name, b.allocator.name);
  EXPECT_EQ(a.allocator.kind, b.allocator.kind);
  EXPECT_EQ(a.allocator.reconfiguration, b.allocator.reconfiguration);
  expect_same_matrix(a.allocator.B_diagonal, b.allocator.B_diagonal, "B_diagonal");
  expect_same_matrix(a.allocator.wls.W_u_diagonal, b.allocator.wls.W_u_diagonal, "W_u");
  expect_same_matrix(a.allocator.wls.W_v_diagonal, b.allocator.wls.W_v_diagonal, "W_v");
  FCS_EXPECT_SAME(a.allocator.wls.gamma, b.allocator.wls.gamma, "wls gamma");
  expect_same_matrix(a.allocator.wls.u_desired, b.allocator.wls.u_desired, "u_desired");
  EXPECT_EQ(a.allocator.wls.max_iterations, b.allocator.wls.max_iterations);

  EXPECT_EQ(a.controller.name, b.controller.name);
  EXPECT_EQ(a.controller.kind, b.controller.kind);
  FCS_EXPECT_SAME(a.controller.k1, b.controller.k1, "k1");
  expect_same_matrix(a.controller.J_diagonal, b.controller.J_diagonal, "J");
  FCS_EXPECT_SAME(a.controller.max_riccati_relative_residual, b.controller.max_riccati_relative_residual, "residual");
  const auto& aa = a.controller.adaptive;
  const auto& ab = b.controller.adaptive;
  FCS_EXPECT_SAME(aa.k2, ab.k2, "k2");
  FCS_EXPECT_SAME(aa.adaptation_gain, ab.adaptation_gain, "Gamma");
  EXPECT_EQ(aa.rbf_nodes, ab.rbf_nodes);
  FCS_EXPECT_SAME(aa.rbf_center_min, ab.rbf_center_min, "center_min");
  FCS_EXPECT_SAME(aa.rbf_center_max, ab.rbf_center_max, "center_max");
  FCS_EXPECT_SAME(aa.rbf_width_b, ab.rbf_width_b, "width_b");
  EXPECT_EQ(aa.robust_term, ab.robust_term);
  FCS_EXPECT_SAME(aa.boundary_layer_delta, ab.boundary_layer_delta, "delta");

  ASSERT_EQ(a.reference.steps().size(), b.reference.steps().size());
  for (std::size_t i = 0; i < a.reference.steps().size(); ++i) {
    const auto& ra = a.reference.steps()[i];
    const auto& rb = b.reference.steps()[i];
    const std::string w = "reference[" + std::to_string(i) + "]";
    EXPECT_EQ(ra.axis, rb.axis) << w;
    FCS_EXPECT_SAME(ra.value, rb.value, w + " value");
    FCS_EXPECT_SAME(ra.start_s, rb.start_s, w + " start_s");
    FCS_EXPECT_SAME(ra.end_s, rb.end_s, w + " end_s");
  }
  ASSERT_EQ(a.faults.size(), b.faults.size());
  for (std::size_t i = 0; i < a.faults.size(); ++i) {
    const auto& fa = a.faults[i];
    const auto& fb = b.faults[i];
    const std::string w = "faults[" + std::to_string(i) + "]";
    EXPECT_EQ(fa.surface, fb.surface) << w;
    EXPECT_EQ(fa.spec.type, fb.spec.type) << w;
    EXPECT_EQ(fa.spec.id, fb.spec.id) << w;
    FCS_EXPECT_SAME(fa.spec.activation_s, fb.spec.activation_s, w + " activation_s");
    FCS_EXPECT_SAME(fa.spec.duration_s, fb.spec.duration_s, w + " duration_s");
    ASSERT_EQ(fa.spec.angle_rad.has_value(), fb.spec.angle_rad.has_value()) << w;
    if (fa.spec.angle_rad) {
      FCS_EXPECT_SAME(*fa.spec.angle_rad, *fb.spec.angle_rad, w + " angle_rad");
    }
    EXPECT_EQ(fa.spec.hardover, fb.spec.hardover) << w;
    FCS_EXPECT_SAME(fa.spec.factor, fb.spec.factor, w + " factor");
    FCS_EXPECT_SAME(fa.spec.bias_rad, fb.spec.bias_rad, w + " bias_rad");
    FCS_EXPECT_SAME(fa.spec.growth_rad, fb.spec.growth_rad, w + " growth_rad");
    FCS_EXPECT_SAME(fa.spec.amplitude_rad, fb.spec.amplitude_rad, w + " amplitude_rad");
    FCS_EXPECT_SAME(fa.spec.frequency_hz, fb.spec.frequency_hz, w + " frequency_hz");
    EXPECT_EQ(fa.spec.oscillation, fb.spec.oscillation) << w;
  }
  expect_same_matrix(a.initial_state, b.initial_state, "initial_state");
  FCS_EXPECT_SAME(a.duration_s, b.duration_s, "duration_s");
  FCS_EXPECT_SAME(a.step_s, b.step_s, "step_s");
}

}  // namespace fcs::test
