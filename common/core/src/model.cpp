#include "fcs/model.hpp"

#include <cmath>

namespace fcs {

EffectivenessMatrix AircraftModel::effectiveness() const {
  // A2: rows p, q, r of Z_gamma.
  return Z_gamma.bottomRows<kAxes>();
}

StateAxisMatrix AircraftModel::virtual_input_matrix() const {
  // A2: Z_nu = Z_gamma Z^+ with Z^+ = Z^T (Z Z^T)^-1 (Z has full row rank).
  const EffectivenessMatrix Z = effectiveness();
  const Eigen::Matrix<double, kSurfaces, kAxes> Z_pinv = Z.transpose() * (Z * Z.transpose()).inverse();
  return Z_gamma * Z_pinv;
}

AircraftModel ice101_reference_model() {
  AircraftModel m;
  m.M << -0.6344, 0.0027, 0, 0.9871, 0,  //
      0, -0.0038, 0.1540, 0, -0.9876,    //
      0, -8.2125, -0.7849, 0, 0.1171,    //
      -0.5971, 0, 0, -0.5099, 0,         //
      0, -0.8887, -0.0299, 0, -0.0156;
  m.Z_gamma << -0.0459, -0.0459, -0.0395, -0.0133, -0.0133,  //
      -0.0047, 0.0047, 0, 0.0031, -0.0031,                   //
      3.7830, -3.7830, 0, 1.8255, -1.8255,                   //
      -2.5114, -2.5115, -1.9042, -0.9494, -0.9494,           //
      -0.3, 0.3, 0, -1.0, 1.0;                               // A1
  const double lo[kSurfaces] = {-30, -30, -30, 0, 0};
  const double hi[kSurfaces] = {30, 30, 30, 60, 60};
  const double rate[kSurfaces] = {150, 150, 50, 150, 150};
  for (int i = 0; i < kSurfaces; ++i) {
    auto& l = m.limits[static_cast<std::size_t>(i)];
    l.position_min_rad = lo[i] * kRadPerDeg;
    l.position_max_rad = hi[i] * kRadPerDeg;
    l.rate_limit_rad_s = rate[i] * kRadPerDeg;
    l.failsafe_position_rad = 0.0;
  }
  return m;
}

StateVector uncertainty(const AircraftModel& m, const StateVector& x) {
  StateVector f = StateVector::Zero();
  if (!m.uncertainty_enabled) return f;
  const double alpha = x[0], beta = x[1], p = x[2], q = x[3], r = x[4];
  const double sb = std::sin(beta), cq = std::cos(q), sqr = std::sin(q * r);
  // eq. 49: f_delta = -0.12 [0, sin^2 beta, sin alpha cos p, cos^2 q, 0.01 sin^2(q r)]
  f[1] = m.f_delta_gain * sb * sb;
  f[2] = m.f_delta_gain * std::sin(alpha) * std::cos(p);
  f[3] = m.f_delta_gain * cq * cq;
  f[4] = m.f_delta_gain * m.f_delta_yaw_factor * sqr * sqr;
  return f;
}

namespace {
// The time-dependent factors of d (eq. 49), evaluated once per distinct RK4 stage time.
struct TimeTerms {
  double sin_t, sin2_t, cos2_t;
  explicit TimeTerms(double t_s) {
    const double st = std::sin(t_s), ct = std::cos(t_s);
    sin_t = st;
    sin2_t = st * st;
    cos2_t = ct * ct;
  }
};

SurfaceVector disturbance_at(const AircraftModel& m, const StateVector& x, const TimeTerms& tt) {
  if (!m.disturbance_enabled) return SurfaceVector::Zero();
  // eq. 49: d = 0.012 [0.35 sin t, cos alpha, 0.1 sin^2 t, cos^2 t, 0]
  const SurfaceVector shape = (SurfaceVector() << tt.sin_t, std::cos(x[0]), tt.sin2_t, tt.cos2_t, 0.0).finished();
  return m.disturbance_gain_rad * m.disturbance_weights.cwiseProduct(shape);
}

StateVector derivative_at(const AircraftModel& m, const StateVector& x, const SurfaceVector& gamma,
                          const TimeTerms& tt) {
  // eq. 45
  return m.M * x + m.Z_gamma * (gamma + disturbance_at(m, x, tt)) + uncertainty(m, x);
}
}  // namespace

SurfaceVector disturbance(const AircraftModel& m, const StateVector& x, double t_s) {
  return disturbance_at(m, x, TimeTerms(t_s));
}

StateVector state_derivative(const AircraftModel& m, const StateVector& x, const SurfaceVector& gamma, double t_s) {
  return derivative_at(m, x, gamma, TimeTerms(t_s));
}

StateVector rk4_step(const AircraftModel& m, const StateVector& x, const SurfaceVector& gamma, double t_s,
                     double dt_s) {
  const double h = dt_s, h2 = 0.5 * dt_s;
  const TimeTerms t0(t_s), t_mid(t_s + h2), t1(t_s + h);
  const StateVector k1 = derivative_at(m, x, gamma, t0);
  const StateVector k2 = derivative_at(m, x + h2 * k1, gamma, t_mid);
  const StateVector k3 = derivative_at(m, x + h2 * k2, gamma, t_mid);
  const StateVector k4 = derivative_at(m, x + h * k3, gamma, t1);
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace fcs
