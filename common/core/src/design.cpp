#include "fcs/design.hpp"

#include "fcs/riccati.hpp"

#include <Eigen/Eigenvalues>

#include <sstream>
#include <stdexcept>

namespace fcs {

ControllerDesign design_controller(const AircraftModel& model, const DesignParameters& params) {
  ControllerDesign d;
  d.k1 = params.k1;
  d.Z = model.effectiveness();
  d.Z_nu = model.virtual_input_matrix();

  // eq. 16: Z0 = Z phi W Z^T (Z W Z^T)^-1, W = B^-2, phi = slope I; Z1 = Z_nu Z0.
  const SurfaceMatrix W = params.allocation_B_diagonal.array().square().inverse().matrix().asDiagonal();
  const SurfaceMatrix phi = SurfaceMatrix::Identity() * params.actuator_slope;
  d.Z0 = d.Z * phi * W * d.Z.transpose() * (d.Z * W * d.Z.transpose()).inverse();
  d.Z1 = d.Z_nu * d.Z0;

  // eq. 22: M^T P + P M - k1 P Z1 Z1^T P + J = 0.
  const StateMatrix G = params.k1 * d.Z1 * d.Z1.transpose();
  const StateMatrix J = params.J_diagonal.asDiagonal();
  const RiccatiSolution sol = solve_care(model.M, G, J);
  d.P = sol.X;
  d.riccati_relative_residual = sol.relative_residual;
  d.riccati_rcond = sol.rcond;
  if (!(sol.relative_residual <= params.max_riccati_relative_residual)) {
    std::ostringstream os;
    os << "controller design: Riccati residual " << sol.relative_residual << " exceeds the allowed "
       << params.max_riccati_relative_residual;
    throw std::runtime_error(os.str());
  }

  d.closed_loop = model.M - G * d.P;
  const Eigen::Matrix<std::complex<double>, kStates, 1> eig = d.closed_loop.eigenvalues();
  for (int i = 0; i < kStates; ++i) {
    if (!(eig[i].real() < 0.0)) {
      std::ostringstream os;
      os << "controller design: M - k1 Z1 Z1^T P is not Hurwitz (eigenvalue " << eig[i] << ")";
      throw std::runtime_error(os.str());
    }
  }

  // eq. 23: G0 = H (k1 Z1 Z1^T P - M)^-1 Z1; x_r = (k1 Z1 Z1^T P - M)^-1 Z1 G0^-1 r.
  d.H = AxisStateMatrix::Zero();
  d.H(0, 0) = 1.0;  // alpha
  d.H(1, 1) = 1.0;  // beta
  d.H(2, 2) = 1.0;  // p
  const StateMatrix K = G * d.P - model.M;
  const StateAxisMatrix K_inv_Z1 = K.partialPivLu().solve(d.Z1);
  d.G0 = d.H * K_inv_Z1;
  Eigen::FullPivLU<AxisMatrix> lu(d.G0);
  if (!lu.isInvertible()) throw std::runtime_error("controller design: G0 (eq. 23) is singular");
  d.G0_inverse = lu.inverse();
  d.reference_state_gain = K_inv_Z1 * d.G0_inverse;
  return d;
}

}  // namespace fcs
