// The controller design shared by adaptive_nn and baseline (paper eq. 16-25, SPEC §6).
#pragma once

#include "fcs/model.hpp"
#include "fcs/types.hpp"

namespace fcs {

struct DesignParameters {
  double k1 = 1.5;                                              // eq. 22
  StateVector J_diagonal = StateVector::Ones();                 // A7: J = I5
  SurfaceVector allocation_B_diagonal = SurfaceVector::Ones();  // A6: W = B^-2
  double actuator_slope = 1.0;                                  // phi = slope * I (eq. 6)
  double max_riccati_relative_residual = 1e-9;                  // the design refuses a worse P
};

struct ControllerDesign {
  EffectivenessMatrix Z;  // eq. 2 (A2)
  StateAxisMatrix Z_nu;   // eq. 3 (A2)
  AxisMatrix Z0;          // eq. 16: Z phi W Z^T (Z W Z^T)^-1
  StateAxisMatrix Z1;     // eq. 16: Z_nu Z0
  StateMatrix P;          // eq. 22
  double riccati_relative_residual = 0.0;
  double riccati_rcond = 0.0;
  StateMatrix closed_loop;  // M - k1 Z1 Z1^T P (Hurwitz)
  AxisStateMatrix H;        // selects [alpha, beta, p]
  AxisMatrix G0;            // eq. 23
  AxisMatrix G0_inverse;
  StateAxisMatrix reference_state_gain;  // x_r = reference_state_gain * r (eq. 23)
  double k1 = 0.0;

  // x_r for reference r (eq. 23); H x_r = r (eq. 24).
  StateVector reference_state(const AxisVector& r) const { return reference_state_gain * r; }
};

// Builds the design; throws std::runtime_error when P fails the residual check, the closed loop is
// not Hurwitz, or G0 is singular.
ControllerDesign design_controller(const AircraftModel& model, const DesignParameters& params);

}  // namespace fcs
