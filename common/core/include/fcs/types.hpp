// Fixed-size types shared by every part of FCS. SI units everywhere: rad, rad/s, s.
#pragma once

#include <Eigen/Dense>

#include <array>
#include <cstddef>
#include <string_view>

namespace fcs {

inline constexpr int kStates = 5;    // x = [alpha, beta, p, q, r]
inline constexpr int kSurfaces = 5;  // gamma = [left_elevon, right_elevon, pitch_flap, left_amt, right_amt]
inline constexpr int kAxes = 3;      // v = [roll, pitch, yaw] angular acceleration; r = [alpha, beta, p]

using StateVector = Eigen::Matrix<double, kStates, 1>;
using SurfaceVector = Eigen::Matrix<double, kSurfaces, 1>;
using AxisVector = Eigen::Matrix<double, kAxes, 1>;
using StateMatrix = Eigen::Matrix<double, kStates, kStates>;
using StateSurfaceMatrix = Eigen::Matrix<double, kStates, kSurfaces>;
using EffectivenessMatrix = Eigen::Matrix<double, kAxes, kSurfaces>;  // Z (eq. 2)
using StateAxisMatrix = Eigen::Matrix<double, kStates, kAxes>;        // Z_nu, Z_1
using AxisMatrix = Eigen::Matrix<double, kAxes, kAxes>;
using SurfaceMatrix = Eigen::Matrix<double, kSurfaces, kSurfaces>;
using AxisStateMatrix = Eigen::Matrix<double, kAxes, kStates>;  // H

// Surface order is fixed everywhere (SPEC §2).
inline constexpr std::array<std::string_view, kSurfaces> kSurfaceNames = {"left_elevon", "right_elevon", "pitch_flap",
                                                                          "left_amt", "right_amt"};
inline constexpr std::array<std::string_view, kStates> kStateNames = {"alpha", "beta", "p", "q", "r"};
inline constexpr std::array<std::string_view, kAxes> kAxisNames = {"roll", "pitch", "yaw"};
inline constexpr std::array<std::string_view, kAxes> kReferenceNames = {"alpha", "beta", "p"};

// A fixed-size array of numbers (a bus sample's field) as a vector, and back; values copied bit for bit.
template <int N>
Eigen::Matrix<double, N, 1> to_vector(const std::array<double, static_cast<std::size_t>(N)>& a) {
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = a[static_cast<std::size_t>(i)];
  return v;
}
template <int N>
std::array<double, static_cast<std::size_t>(N)> to_array(const Eigen::Matrix<double, N, 1>& v) {
  std::array<double, static_cast<std::size_t>(N)> a{};
  for (int i = 0; i < N; ++i) a[static_cast<std::size_t>(i)] = v[i];
  return a;
}

// Index of a surface name in kSurfaceNames, or -1.
int surface_index(std::string_view name);

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kRadPerDeg = kPi / 180.0;
inline constexpr double kDegPerRad = 180.0 / kPi;

}  // namespace fcs
