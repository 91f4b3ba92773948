// The ICE101 tailless-aircraft model (paper eq. 45-49, SPEC §3).
//   x_dot = M x + Z_gamma gamma + f_delta(x) + Z_gamma d(x, gamma, t)
// x = [alpha, beta, p, q, r] (rad, rad, rad/s, rad/s, rad/s), gamma in rad.
#pragma once

#include "fcs/types.hpp"

namespace fcs {

struct SurfaceLimits {
  double position_min_rad = 0.0;
  double position_max_rad = 0.0;
  double rate_limit_rad_s = 0.0;
  double failsafe_position_rad = 0.0;  // where actuator_bank slews a surface when commands stop
};

struct AircraftModel {
  StateMatrix M = StateMatrix::Zero();                      // eq. 47
  StateSurfaceMatrix Z_gamma = StateSurfaceMatrix::Zero();  // eq. 47 + A1 yaw row
  std::array<SurfaceLimits, kSurfaces> limits{};            // eq. 46

  // f_delta(x) = gain * [0, sin^2 beta, sin alpha cos p, cos^2 q, yaw_factor sin^2(q r)] (eq. 49)
  bool uncertainty_enabled = true;
  double f_delta_gain = -0.12;
  double f_delta_yaw_factor = 0.01;

  // d(x, t) = gain * [w0 sin t, w1 cos alpha, w2 sin^2 t, w3 cos^2 t, w4 * 0] per surface (eq. 49)
  bool disturbance_enabled = true;
  double disturbance_gain_rad = 0.012;
  SurfaceVector disturbance_weights = (SurfaceVector() << 0.35, 1.0, 0.1, 1.0, 0.0).finished();

  // A2: Z = rows p, q, r of Z_gamma (control efficiency, eq. 2).
  EffectivenessMatrix effectiveness() const;
  // A2: Z_nu = Z_gamma Z^+ (least-squares factor, Z_nu Z ~= Z_gamma).
  StateAxisMatrix virtual_input_matrix() const;
};

// The paper's numbers (SPEC §3); config/aircraft/ice101.yaml carries the same and is what runs load.
AircraftModel ice101_reference_model();

// f_delta(x), eq. 49.
StateVector uncertainty(const AircraftModel& m, const StateVector& x);
// d(x, gamma, t), eq. 49: one entry per surface.
SurfaceVector disturbance(const AircraftModel& m, const StateVector& x, double t_s);
// Right-hand side of eq. 45.
StateVector state_derivative(const AircraftModel& m, const StateVector& x, const SurfaceVector& gamma, double t_s);

// A3: classic RK4 over [t, t + dt], gamma held, t advancing with the stages.
StateVector rk4_step(const AircraftModel& m, const StateVector& x, const SurfaceVector& gamma, double t_s, double dt_s);

// The plant: owns x, advances it by one step.
class Plant {
 public:
  Plant(const AircraftModel& model, const StateVector& x0) : model_(model), x_(x0) {}
  const StateVector& state() const { return x_; }
  void step(const SurfaceVector& gamma, double t_s, double dt_s) { x_ = rk4_step(model_, x_, gamma, t_s, dt_s); }
  const AircraftModel& model() const { return model_; }
  void reset(const StateVector& x) { x_ = x; }

 private:
  AircraftModel model_;
  StateVector x_;
};

}  // namespace fcs
