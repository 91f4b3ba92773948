// Virtual-command controllers (paper eq. 28-31, SPEC §6).
#pragma once

#include "fcs/design.hpp"
#include "fcs/types.hpp"

#include <memory>
#include <string>
#include <vector>

namespace fcs {

// A8: l Gaussian nodes, node j has every coordinate at c_j = c_min + (c_max - c_min) (j-1)/(l-1);
// psi_j(x) = exp(-||x - c_j||^2 / (2 b^2)).
class RbfNetwork {
 public:
  RbfNetwork(int nodes, double center_min, double center_max, double width_b);
  int nodes() const { return static_cast<int>(centers_.size()); }
  double center(int j) const { return centers_[j]; }
  double width() const { return width_b_; }
  // psi(x), size nodes().
  void evaluate(const StateVector& x, Eigen::VectorXd& psi) const;

 private:
  Eigen::VectorXd centers_;
  double width_b_;
  double inv_two_b2_;
};

enum class RobustTerm { kSign, kSaturation };

struct AdaptiveNnParameters {
  double k2 = 2.5;               // robust gain (eq. 31 text)
  double adaptation_gain = 5.0;  // Gamma = gain * I
  int rbf_nodes = 64;            // A8
  double rbf_center_min = -2.5;
  double rbf_center_max = 4.0;
  double rbf_width_b = 0.25;
  RobustTerm robust_term = RobustTerm::kSaturation;  // A9
  double boundary_layer_delta = 0.05;                // A9
};

// What a controller step computed besides v.
struct ControllerDiagnostics {
  AxisVector v_linear = AxisVector::Zero();           // v_L
  AxisVector v_nn = AxisVector::Zero();               // v_N
  AxisVector v_robust = AxisVector::Zero();           // v_Delta
  AxisVector eta = AxisVector::Zero();                // eta = Z1^T P e_r
  StateVector reference_state = StateVector::Zero();  // x_r
  double weight_norm = 0.0;                           // ||W_hat||_F after the update
};

class Controller {
 public:
  explicit Controller(ControllerDesign design) : design_(std::move(design)) {}
  virtual ~Controller() = default;
  // v for state x and reference r; advances internal state by dt. diag may be null.
  virtual AxisVector step(const StateVector& x, const AxisVector& r, double dt_s, ControllerDiagnostics* diag) = 0;
  virtual std::string name() const = 0;
  const ControllerDesign& design() const { return design_; }

 protected:
  // v_L = G0^-1 r - k1 Z1^T P x
  AxisVector linear_term(const StateVector& x, const AxisVector& r) const;
  ControllerDesign design_;
};

// "conventional": v = v_L.
class BaselineController final : public Controller {
 public:
  using Controller::Controller;
  AxisVector step(const StateVector& x, const AxisVector& r, double dt_s, ControllerDiagnostics* diag) override;
  std::string name() const override { return "baseline"; }
};

// v = v_L - v_N + v_Delta; v_N = W_hat^T psi(x); W_hat_dot = Gamma psi(x) eta^T, forward Euler after v
// is formed (v_k uses W_hat_k); W_hat(0) = 0.
class AdaptiveNnController final : public Controller {
 public:
  AdaptiveNnController(ControllerDesign design, const AdaptiveNnParameters& params);
  AxisVector step(const StateVector& x, const AxisVector& r, double dt_s, ControllerDiagnostics* diag) override;
  std::string name() const override { return "adaptive_nn"; }
  const Eigen::MatrixXd& weights() const { return W_hat_; }
  void set_weights(const Eigen::MatrixXd& w) { W_hat_ = w; }
  const RbfNetwork& network() const { return rbf_; }
  const AdaptiveNnParameters& parameters() const { return params_; }

 private:
  AdaptiveNnParameters params_;
  RbfNetwork rbf_;
  Eigen::MatrixXd W_hat_;  // l x 3
  Eigen::VectorXd psi_;    // l, scratch (no allocation per step)
};

}  // namespace fcs
