#include "fcs/controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fcs {

RbfNetwork::RbfNetwork(int nodes, double center_min, double center_max, double width_b) : width_b_(width_b) {
  if (nodes < 2) throw std::invalid_argument("RBF network needs at least 2 nodes");
  if (!(width_b > 0.0)) throw std::invalid_argument("RBF width b must be positive");
  centers_.resize(nodes);
  // A8: c_j = c_min + (c_max - c_min) (j - 1) / (l - 1), every coordinate of node j the same.
  for (int j = 0; j < nodes; ++j) centers_[j] = center_min + (center_max - center_min) * j / (nodes - 1);
  inv_two_b2_ = 1.0 / (2.0 * width_b * width_b);
}

void RbfNetwork::evaluate(const StateVector& x, Eigen::VectorXd& psi) const {
  // ||x - c_j 1||^2 for all nodes at once, then one vectorised exp.
  psi.resize(nodes());
  psi.array() = (x[0] - centers_.array()).square();
  for (int i = 1; i < kStates; ++i) psi.array() += (x[i] - centers_.array()).square();
  psi.array() = (psi.array() * -inv_two_b2_).exp();
}

AxisVector Controller::linear_term(const StateVector& x, const AxisVector& r) const {
  // v_L = G0^-1 r - k1 Z1^T P x (eq. 31 text)
  return design_.G0_inverse * r - design_.k1 * design_.Z1.transpose() * (design_.P * x);
}

AxisVector BaselineController::step(const StateVector& x, const AxisVector& r, double /*dt_s*/,
                                    ControllerDiagnostics* diag) {
  AxisVector v = linear_term(x, r);
  if (diag) {
    *diag = ControllerDiagnostics{};
    diag->v_linear = v;
    diag->reference_state = design_.reference_state(r);
    diag->eta = design_.Z1.transpose() * design_.P * (x - diag->reference_state);
  }
  return v;
}

AdaptiveNnController::AdaptiveNnController(ControllerDesign design, const AdaptiveNnParameters& params)
    : Controller(std::move(design)),
      params_(params),
      rbf_(params.rbf_nodes, params.rbf_center_min, params.rbf_center_max, params.rbf_width_b),
      W_hat_(Eigen::MatrixXd::Zero(params.rbf_nodes, kAxes)),
      psi_(Eigen::VectorXd::Zero(params.rbf_nodes)) {
  if (!(params.boundary_layer_delta > 0.0)) throw std::invalid_argument("boundary layer delta must be positive");
}

AxisVector AdaptiveNnController::step(const StateVector& x, const AxisVector& r, double dt_s,
                                      ControllerDiagnostics* diag) {
  const StateVector x_r = design_.reference_state(r);                       // eq. 23
  const AxisVector eta = design_.Z1.transpose() * (design_.P * (x - x_r));  // eta = Z1^T P e_r
  const AxisVector v_L = linear_term(x, r);
  rbf_.evaluate(x, psi_);
  const AxisVector v_N = W_hat_.transpose() * psi_;  // eq. 31
  AxisVector v_D;
  for (int i = 0; i < kAxes; ++i) {
    // A9: -k2 sgn(eta) as printed, or the boundary layer -k2 sat(eta / delta).
    const double s = params_.robust_term == RobustTerm::kSign
                         ? (eta[i] > 0.0 ? 1.0 : (eta[i] < 0.0 ? -1.0 : 0.0))
                         : std::clamp(eta[i] / params_.boundary_layer_delta, -1.0, 1.0);
    v_D[i] = -params_.k2 * s;
  }
  AxisVector v = v_L - v_N + v_D;  // eq. 28
  // Adaptive law W_hat_dot = Gamma psi eta^T, forward Euler, after v is formed.
  W_hat_.noalias() += (dt_s * params_.adaptation_gain) * psi_ * eta.transpose();
  if (diag) {
    diag->v_linear = v_L;
    diag->v_nn = v_N;
    diag->v_robust = v_D;
    diag->eta = eta;
    diag->reference_state = x_r;
    diag->weight_norm = W_hat_.norm();
  }
  return v;
}

}  // namespace fcs
