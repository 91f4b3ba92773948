// Shared helpers for the unit tests: where config/ lives, a temp directory, small matrix helpers.
#pragma once

#include "fcs/config/loader.hpp"
#include "fcs/config/node_settings.hpp"
#include "fcs/model.hpp"
#include "fcs/node/loop_node.hpp"
#include "fcs/types.hpp"
#include "linalg.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>

#ifndef FCS_SOURCE_DIR
#error "FCS_SOURCE_DIR must be defined by tests/unit/CMakeLists.txt"
#endif

namespace fcs::test {

inline std::filesystem::path source_dir() { return std::filesystem::path(FCS_SOURCE_DIR); }
inline std::filesystem::path config_dir() { return source_dir() / "config"; }
inline std::string scenario_path(const std::string& name) {
  return (config_dir() / "scenarios" / (name + ".yaml")).string();
}

// The nodes' settings as the services run them: the shipped config/services.yaml's.
inline const node::NodeSettings& shipped_settings() {
  static const node::NodeSettings s =
      config::node_settings(config::load_services_config((config_dir() / "services.yaml").string()));
  return s;
}

// A fresh directory under the system temp dir, removed when the object goes away.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    std::random_device rd;
    const auto base = std::filesystem::temp_directory_path();
    for (int attempt = 0; attempt < 100; ++attempt) {
      auto candidate = base / ("fcs_unit_" + tag + "_" + std::to_string(rd()));
      if (std::filesystem::create_directory(candidate)) {
        path_ = candidate;
        return;
      }
    }
    throw std::runtime_error("cannot create a temp dir");
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// The paper's limits (eq. 46), written out here from SPEC §3, independent of the implementation.
inline std::array<SurfaceLimits, kSurfaces> paper_limits() {
  const double lo_deg[kSurfaces] = {-30, -30, -30, 0, 0};
  const double hi_deg[kSurfaces] = {30, 30, 30, 60, 60};
  const double rate_deg_s[kSurfaces] = {150, 150, 50, 150, 150};
  std::array<SurfaceLimits, kSurfaces> lim{};
  for (int i = 0; i < kSurfaces; ++i) {
    lim[static_cast<std::size_t>(i)].position_min_rad = lo_deg[i] * kRadPerDeg;
    lim[static_cast<std::size_t>(i)].position_max_rad = hi_deg[i] * kRadPerDeg;
    lim[static_cast<std::size_t>(i)].rate_limit_rad_s = rate_deg_s[i] * kRadPerDeg;
    lim[static_cast<std::size_t>(i)].failsafe_position_rad = 0.0;
  }
  return lim;
}

// M (eq. 47) and Z_gamma (eq. 47 + A1 yaw row), typed in from SPEC §3.
inline StateMatrix paper_M() {
  StateMatrix M;
  M << -0.6344, 0.0027, 0, 0.9871, 0,  //
      0, -0.0038, 0.1540, 0, -0.9876,  //
      0, -8.2125, -0.7849, 0, 0.1171,  //
      -0.5971, 0, 0, -0.5099, 0,       //
      0, -0.8887, -0.0299, 0, -0.0156;
  return M;
}
inline StateSurfaceMatrix paper_Z_gamma() {
  StateSurfaceMatrix Z;
  Z << -0.0459, -0.0459, -0.0395, -0.0133, -0.0133,  //
      -0.0047, 0.0047, 0, 0.0031, -0.0031,           //
      3.7830, -3.7830, 0, 1.8255, -1.8255,           //
      -2.5114, -2.5115, -1.9042, -0.9494, -0.9494,   //
      -0.3, 0.3, 0, -1.0, 1.0;
  return Z;
}

// The surfaces' indices (the order of kSurfaceNames), for tests that name one.
inline constexpr int kLeftElevon = 0, kRightElevon = 1, kPitchFlap = 2, kLeftAmt = 3, kRightAmt = 4;

}  // namespace fcs::test
