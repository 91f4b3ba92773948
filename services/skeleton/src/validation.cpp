#include "fcs/service/validation.hpp"

#include "fcs/fdir.hpp"
#include "fcs/service/topics.hpp"

#include "fcs/trace.hpp"
#include "fcs/types.hpp"

#include <cmath>
#include <cstdio>

namespace fcs::service {

namespace {

std::string number(double v) { return node::exact_number(v); }

// Checks values[i] for finiteness and |values[i]| <= bound(i); field names the array.
template <std::size_t N, class Bound>
std::optional<Verdict> check_array(const std::array<double, N>& values, const char* field, Bound bound) {
  for (std::size_t i = 0; i < N; ++i) {
    if (!std::isfinite(values[i])) {
      return Verdict{Rejection::kNonFinite, std::string(field) + "[" + std::to_string(i) + "] = " + number(values[i])};
    }
  }
  for (std::size_t i = 0; i < N; ++i) {
    const double b = bound(i);
    if (std::abs(values[i]) > b) {
      return Verdict{Rejection::kOutOfRange, std::string(field) + "[" + std::to_string(i) + "] = " + number(values[i]) +
                                                 " beyond +-" + number(b)};
    }
  }
  return std::nullopt;
}

std::optional<Verdict> check_scalar(double v, const char* field, double min_value, double max_value) {
  if (!std::isfinite(v)) return Verdict{Rejection::kNonFinite, std::string(field) + " = " + number(v)};
  if (v < min_value || v > max_value) {
    return Verdict{Rejection::kOutOfRange, std::string(field) + " = " + number(v) + " outside [" + number(min_value) +
                                               ", " + number(max_value) + "]"};
  }
  return std::nullopt;
}

// r = [alpha_ref, beta_ref, p_ref]: two angles, a rate.
std::optional<Verdict> check_reference(const std::array<double, kAxes>& r, const char* field,
                                       const config::SampleLimits& l) {
  return check_array(r, field, [&](std::size_t i) { return i < 2 ? l.angle_abs_max_rad : l.rate_abs_max_rad_s; });
}

std::optional<Verdict> check_virtual(const std::array<double, kAxes>& v, const char* field,
                                     const config::SampleLimits& l) {
  return check_array(v, field, [&](std::size_t) { return l.angular_acceleration_abs_max_rad_s2; });
}

std::optional<Verdict> check_time(double sim_time_s) {
  if (!std::isfinite(sim_time_s)) return Verdict{Rejection::kNonFinite, "sim_time_s = " + number(sim_time_s)};
  return std::nullopt;
}

}  // namespace

std::optional<Verdict> check_values(const msg::AircraftState& s, const config::SampleLimits& l) {
  if (auto v = check_time(s.sim_time_s())) return v;
  // x = [alpha, beta, p, q, r]: two angles, three rates.
  return check_array(s.x(), "x", [&](std::size_t i) { return i < 2 ? l.angle_abs_max_rad : l.rate_abs_max_rad_s; });
}

std::optional<Verdict> check_values(const msg::Reference& s, const config::SampleLimits& l) {
  if (auto v = check_time(s.sim_time_s())) return v;
  return check_reference(s.r(), "r", l);
}

std::optional<Verdict> check_values(const msg::VirtualCommand& s, const config::SampleLimits& l) {
  if (auto v = check_time(s.sim_time_s())) return v;
  const auto accel = [&](std::size_t) { return l.angular_acceleration_abs_max_rad_s2; };
  if (auto v = check_array(s.v(), "v", accel)) return v;
  if (auto v = check_array(s.v_linear(), "v_linear", accel)) return v;
  if (auto v = check_array(s.v_nn(), "v_nn", accel)) return v;
  if (auto v = check_array(s.v_robust(), "v_robust", accel)) return v;
  // Diagnostics without a physical bound of their own: finite is all that can be asked.
  const auto unbounded = [](std::size_t) { return HUGE_VAL; };
  if (auto v = check_array(s.eta(), "eta", unbounded)) return v;
  if (auto v = check_array(s.reference_state(), "reference_state", unbounded)) return v;
  if (auto v = check_scalar(s.weight_norm(), "weight_norm", 0.0, HUGE_VAL)) return v;
  return check_reference(s.r(), "r", l);
}

std::optional<Verdict> check_values(const msg::SurfaceCommand& s, const config::SampleLimits& l) {
  if (auto v = check_time(s.sim_time_s())) return v;
  if (auto v = check_array(s.u(), "u", [&](std::size_t) { return l.angle_abs_max_rad; })) return v;
  if (auto v = check_scalar(s.allocation_error(), "allocation_error", 0.0, HUGE_VAL)) return v;
  if (auto v = check_reference(s.r(), "r", l)) return v;
  return check_virtual(s.v(), "v", l);
}

std::optional<Verdict> check_values(const msg::SurfaceState& s, const config::SampleLimits& l) {
  if (auto v = check_time(s.sim_time_s())) return v;
  const auto angle = [&](std::size_t) { return l.angle_abs_max_rad; };
  if (auto v = check_array(s.gamma(), "gamma", angle)) return v;
  // The health the allocator reconfigures from (SPEC §5): a fraction of the nominal effect, and
  // where a stuck or hard-over surface sits.
  for (std::size_t i = 0; i < s.effectiveness().size(); ++i) {
    const double e = s.effectiveness()[i];
    if (e >= 0.0 && e <= 1.0) continue;  // the field's name is built only for a rejection (no allocation per sample)
    const std::string field = "effectiveness[" + std::to_string(i) + "]";
    if (auto v = check_scalar(e, field.c_str(), 0.0, 1.0)) return v;
  }
  if (auto v = check_array(s.fixed_position_rad(), "fixed_position_rad", angle)) return v;
  // The lineage the plant traces.
  if (auto v = check_reference(s.r(), "r", l)) return v;
  if (auto v = check_virtual(s.v(), "v", l)) return v;
  return check_array(s.u(), "u", angle);
}

std::optional<Verdict> check_values(const msg::SurfaceDiagnosis& s, const config::SampleLimits& l) {
  if (auto v = check_time(s.sim_time_s())) return v;
  const auto angle = [&](std::size_t) { return l.angle_abs_max_rad; };
  for (std::size_t i = 0; i < s.condition().size(); ++i) {
    const auto c = static_cast<int>(s.condition()[i]);
    if (c < 0 || c >= kSurfaceConditions) {
      return Verdict{Rejection::kOutOfRange,
                     "condition[" + std::to_string(i) + "] = " + std::to_string(c) + " is not a surface condition"};
    }
    const double e = s.effectiveness()[i], k = s.confidence()[i], r = s.rate_fraction()[i];
    if (e >= 0.0 && e <= 1.0 && k >= 0.0 && k <= 1.0 && r >= 0.0 && r <= 1.0) continue;
    const std::string n = "[" + std::to_string(i) + "]";
    if (auto v = check_scalar(e, ("effectiveness" + n).c_str(), 0.0, 1.0)) return v;
    if (auto v = check_scalar(k, ("confidence" + n).c_str(), 0.0, 1.0)) return v;
    if (auto v = check_scalar(r, ("rate_fraction" + n).c_str(), 0.0, 1.0)) return v;
  }
  if (auto v = check_array(s.position_rad(), "position_rad", angle)) return v;
  if (auto v = check_array(s.residual_rad(), "residual_rad", angle)) return v;
  return check_array(s.stuck_position_rad(), "stuck_position_rad", angle);
}

std::optional<Verdict> check_values(const msg::Event& e) {
  const auto id = static_cast<int>(e.id());
  if (id < 0 || id >= node::kEventIds)
    return Verdict{Rejection::kOutOfRange, "id " + std::to_string(id) + " is not an event id"};
  const auto sev = static_cast<int>(e.severity());
  if (sev < 0 || sev > static_cast<int>(node::Severity::kCritical))
    return Verdict{Rejection::kOutOfRange, "severity " + std::to_string(sev) + " is not a severity"};
  const std::string surface = e.surface().to_string(), condition = e.condition().to_string();
  if (!surface.empty() && surface_index(surface) < 0)
    return Verdict{Rejection::kOutOfRange, "surface '" + surface + "' is not one of the five"};
  if (!condition.empty() && !condition_from_name(condition))
    return Verdict{Rejection::kOutOfRange, "condition '" + condition + "' is not a surface condition"};
  if (!std::isfinite(e.sim_time_s())) return Verdict{Rejection::kNonFinite, "sim_time_s is not finite"};
  return std::nullopt;
}

std::optional<Verdict> check_writer(const char* topic_name, const std::string& participant) {
  const std::string_view producer = loop_topic_producer(topic_name);
  // The producer itself, or an instance of it named "<producer>_<role>" (a hot-standby controller).
  if (node::is_instance_of(participant, producer)) return std::nullopt;
  return Verdict{Rejection::kUnexpectedWriter,
                 "written by participant '" + participant + "', not by the topic's producer " + std::string(producer)};
}

}  // namespace fcs::service
