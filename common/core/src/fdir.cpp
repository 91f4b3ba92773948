#include "fcs/fdir.hpp"

#include <algorithm>
#include <cmath>

namespace fcs {

namespace {
constexpr const char* kConditionNames[kSurfaceConditions] = {
    "healthy", "stuck", "floating", "hardover", "loss_of_effectiveness", "rate_degraded", "unknown_anomaly"};
}  // namespace

const char* condition_name(SurfaceCondition c) { return kConditionNames[static_cast<int>(c)]; }

std::optional<SurfaceCondition> condition_from_name(const std::string& name) {
  for (int i = 0; i < kSurfaceConditions; ++i)
    if (name == kConditionNames[i]) return static_cast<SurfaceCondition>(i);
  return std::nullopt;
}

namespace {
constexpr const char* kComparisonNames[kWatchComparisons] = {"gt", "ge", "lt", "le", "abs_gt"};
constexpr const char* kComparisonSymbols[kWatchComparisons] = {">", ">=", "<", "<=", "|x| >"};
}  // namespace

const char* comparison_name(WatchComparison c) { return kComparisonNames[static_cast<int>(c)]; }
const char* comparison_symbol(WatchComparison c) { return kComparisonSymbols[static_cast<int>(c)]; }

std::optional<WatchComparison> comparison_from_name(const std::string& name) {
  for (int i = 0; i < kWatchComparisons; ++i)
    if (name == kComparisonNames[i]) return static_cast<WatchComparison>(i);
  return std::nullopt;
}

bool comparison_fails(WatchComparison c, double value, double limit) {
  switch (c) {
    case WatchComparison::kGreater:
      return value > limit;
    case WatchComparison::kGreaterEqual:
      return value >= limit;
    case WatchComparison::kLess:
      return value < limit;
    case WatchComparison::kLessEqual:
      return value <= limit;
    case WatchComparison::kAbsGreater:
      return std::abs(value) > limit;
  }
  return false;
}

const char* fdir_mode_name(FdirMode m) {
  switch (m) {
    case FdirMode::kActive:
      return "active";
    case FdirMode::kPassive:
      return "passive";
    case FdirMode::kDisabled:
      break;
  }
  return "disabled";
}

SurfaceAllocationHealth allocation_health(const SurfaceDiagnosis& d, double actuator_slope) {
  SurfaceAllocationHealth a;
  if (d.parked) {
    a.position_fixed = true;
    a.fixed_position_rad = d.stuck_position_rad / actuator_slope;  // the command that holds it there
    return a;
  }
  switch (d.condition) {
    case SurfaceCondition::kStuck:
    case SurfaceCondition::kHardover:
      a.position_fixed = true;
      a.fixed_position_rad = d.position_rad / actuator_slope;  // command units, as for the truth's health
      break;
    case SurfaceCondition::kFloating:
    case SurfaceCondition::kLossOfEffectiveness:
      a.effectiveness = d.effectiveness;
      break;
    case SurfaceCondition::kHealthy:
    case SurfaceCondition::kRateDegraded:
    case SurfaceCondition::kUnknownAnomaly:
      break;
  }
  return a;
}

SurfaceMonitor::SurfaceMonitor(const SurfaceLimits& limits, const ActuatorPreset& preset,
                               const FdirDetection& detection)
    : limits_(limits), preset_(preset), p_(detection), model_(limits, preset) {}

double SurfaceMonitor::full_step(double dt_s) const {
  return std::abs(preset_.slope) * limits_.rate_limit_rad_s * dt_s;
}

DiagnosisChange SurfaceMonitor::step(std::int64_t k, double command_rad, double measured_rad, double dt_s) {
  diagnosis_.position_rad = measured_rad;
  dt_s_ = dt_s;
  if (!anchored_) {
    if (started_ || k > 0) return resync(measured_rad);
    anchored_ = true;
    gamma_prev_ = model_.output();  // step 0 starts from the bank's initial state
  }
  started_ = true;
  // The model runs free beside the surface (an output fault leaves the real chain's memory as the
  // model's), so that a fault's signature is measured against the healthy chain. A command fault
  // (hard-over, degraded rate) moves the real chain's memory away from it: the model follows the surface.
  const bool command_fault =
      diagnosis_.condition == SurfaceCondition::kHardover || diagnosis_.condition == SurfaceCondition::kRateDegraded;
  if (command_fault) model_.anchor_output(gamma_prev_);
  const double before = model_.output();
  const double model = model_.step(command_rad, 0.0, dt_s).output_rad;
  const double residual = measured_rad - model;
  diagnosis_.residual_rad = residual;
  window_.push_back({measured_rad, gamma_prev_, model, model - before});
  while (window_.size() > static_cast<std::size_t>(p_.persistence_steps)) window_.pop_front();
  const bool fails = std::abs(residual) > p_.residual_threshold_rad;
  failing_ = fails ? failing_ + 1 : 0;
  gamma_prev_ = measured_rad;

  DiagnosisChange change = DiagnosisChange::kNone;
  if (diagnosis_.condition == SurfaceCondition::kHealthy) {
    if (failing_ >= p_.persistence_steps) {
      const double position = diagnosis_.position_rad;
      diagnosis_ = classify();
      diagnosis_.position_rad = position;
      diagnosis_.residual_rad = residual;
      diagnosis_.detected_step = k;
      recovering_ = 0;
      change = DiagnosisChange::kDetected;
    }
  } else {
    if (fails && failing_ >= p_.persistence_steps) {
      // Still failing: a clearer window may show what an unknown anomaly is, or that a stuck surface sits
      // at a stop (a hard-over). Other conditions stand, so that the allocator is not switched back and
      // forth between readings of a window where little moves.
      const SurfaceDiagnosis again = classify();
      const bool clearer =
          diagnosis_.condition == SurfaceCondition::kUnknownAnomaly ||
          (diagnosis_.condition == SurfaceCondition::kStuck && again.condition == SurfaceCondition::kHardover);
      if (clearer && again.condition != diagnosis_.condition && again.condition != SurfaceCondition::kUnknownAnomaly) {
        const std::int64_t detected = diagnosis_.detected_step;
        diagnosis_ = again;
        diagnosis_.detected_step = detected;
        change = DiagnosisChange::kReclassified;
      }
      diagnosis_.position_rad = measured_rad;
      diagnosis_.residual_rad = residual;
    }
    if (diagnosis_.condition == SurfaceCondition::kStuck || diagnosis_.condition == SurfaceCondition::kHardover) {
      if (std::abs(measured_rad - window_.back().gamma_prev) <= p_.still_threshold_rad)
        diagnosis_.stuck_position_rad = measured_rad;
    }
    recovering_ = informative_match(measured_rad, model) ? recovering_ + 1 : (fails ? 0 : recovering_);
    if (recovering_ >= p_.recovery_steps) {
      diagnosis_ = SurfaceDiagnosis{};
      diagnosis_.position_rad = measured_rad;
      diagnosis_.residual_rad = residual;
      recovering_ = 0;
      change = DiagnosisChange::kRecovered;
    }
  }
  return change;
}

// Joining a running loop, or resuming after a pause: the model must start from the chain's hidden state
// (the rate limiter's last command, the backlash memory), which the position gives back only where the
// nonlinearity is invertible -- outside the dead band, or while the backlash output is being pushed.
// Until then nothing is judged; a surface that never moves is taken at rest after recovery_steps.
DiagnosisChange SurfaceMonitor::resync(double measured_rad) {
  if (!resyncing_) {
    resyncing_ = true;
    resync_steps_ = 0;
    window_.clear();
    failing_ = 0;
  } else {
    ++resync_steps_;
  }
  diagnosis_.residual_rad = 0.0;
  const double moved = measured_rad - gamma_prev_;
  const bool moving = resync_steps_ > 0 && std::abs(moved) > p_.still_threshold_rad;
  const double u = measured_rad / preset_.slope;
  std::optional<double> command;
  switch (preset_.kind) {
    case NonlinearityKind::kNone:
      command = u;
      break;
    case NonlinearityKind::kDeadZone:
      if (std::abs(measured_rad) > p_.zero_tolerance_rad) command = command_holding(preset_, measured_rad);
      break;
    case NonlinearityKind::kBacklash:
      if (moving) command = u + (moved > 0.0 ? preset_.backlash_right_rad : preset_.backlash_left_rad);
      break;
  }
  if (!command && resync_steps_ >= p_.recovery_steps) command = command_holding(preset_, measured_rad);
  gamma_prev_ = measured_rad;
  if (!command) return DiagnosisChange::kNone;
  model_.start_at_rest(*command);
  model_.anchor_output(measured_rad);
  anchored_ = true;
  resyncing_ = false;
  started_ = true;
  return DiagnosisChange::kNone;
}

// A step that speaks for the healthy model against the diagnosed fault: the measurement matches the
// model where the fault would have put the surface elsewhere.
bool SurfaceMonitor::informative_match(double gamma, double model) const {
  const double thr = p_.residual_threshold_rad;
  if (std::abs(gamma - model) > thr) return false;
  switch (diagnosis_.condition) {
    case SurfaceCondition::kStuck:
    case SurfaceCondition::kHardover:
      return std::abs(model - diagnosis_.stuck_position_rad) > thr;
    case SurfaceCondition::kFloating:
      return std::abs(model) > thr;
    case SurfaceCondition::kLossOfEffectiveness:
      return std::abs((1.0 - diagnosis_.effectiveness) * model) > thr;
    case SurfaceCondition::kRateDegraded:
      return std::abs(window_.back().model_step) > diagnosis_.rate_fraction * full_step(dt_s_) + p_.still_threshold_rad;
    case SurfaceCondition::kHealthy:
    case SurfaceCondition::kUnknownAnomaly:
      break;
  }
  return true;
}

// The condition the detection window shows, tried from the most specific signature to the least.
SurfaceDiagnosis SurfaceMonitor::classify() const {
  SurfaceDiagnosis d;
  d.position_rad = window_.back().gamma;
  const double n = static_cast<double>(window_.size());
  const double full = full_step(dt_s_);
  const auto fraction = [&](auto pred) {
    return static_cast<double>(std::count_if(window_.begin(), window_.end(), pred)) / n;
  };
  const double zero = fraction([&](const Sample& s) { return std::abs(s.gamma) <= p_.zero_tolerance_rad; });
  // After the window's first step (a surface stuck at a given angle jumps there first).
  const auto fraction_after_first = [&](auto pred) {
    return window_.size() < 2
               ? 0.0
               : static_cast<double>(std::count_if(window_.begin() + 1, window_.end(), pred)) / (n - 1.0);
  };
  const double still =
      fraction_after_first([&](const Sample& s) { return std::abs(s.gamma - s.gamma_prev) <= p_.still_threshold_rad; });
  const double last = window_.back().gamma;
  const bool at_upper = std::abs(last - limits_.position_max_rad) <= p_.stop_tolerance_rad;
  const bool at_lower = std::abs(last - limits_.position_min_rad) <= p_.stop_tolerance_rad;
  const auto slewing = [&](double sign) {
    return fraction([&](const Sample& s) { return sign * (s.gamma - s.gamma_prev) >= p_.full_rate_fraction * full; });
  };
  const double slew_up = slewing(1.0), slew_down = slewing(-1.0);

  if (zero == 1.0) {
    d.condition = SurfaceCondition::kFloating;
    d.effectiveness = 0.0;
    d.confidence = zero;
    return d;
  }
  if ((at_upper || at_lower) && still == 1.0) {
    d.condition = SurfaceCondition::kHardover;
    d.stuck_position_rad = last;
    d.confidence = still;
    return d;
  }
  // Slewing at the full rate towards a stop the command does not ask for (the model does not follow).
  const auto model_slews = [&](double sign) {
    return fraction([&](const Sample& s) { return sign * s.model_step >= p_.full_rate_fraction * full; });
  };
  if (slew_up == 1.0 && model_slews(1.0) < 1.0) {
    d.condition = SurfaceCondition::kHardover;
    d.stuck_position_rad = limits_.position_max_rad;
    d.confidence = slew_up;
    return d;
  }
  if (slew_down == 1.0 && model_slews(-1.0) < 1.0) {
    d.condition = SurfaceCondition::kHardover;
    d.stuck_position_rad = limits_.position_min_rad;
    d.confidence = slew_down;
    return d;
  }
  // A window in which the model did not move either (a jump while both hold, as a loss of
  // effectiveness striking in a backlash gap) tells stuck from a scaled output no better than from
  // anything else: unknown until motion shows which (re-classification refines an unknown anomaly).
  const bool model_moved =
      fraction_after_first([&](const Sample& s) { return std::abs(s.model_step) > p_.still_threshold_rad; }) > 0.0;
  if (!model_moved) {
    d.condition = SurfaceCondition::kUnknownAnomaly;
    d.confidence = 0.0;
    return d;
  }
  if (still == 1.0) {
    d.condition = SurfaceCondition::kStuck;
    d.stuck_position_rad = last;
    d.confidence = still;
    return d;
  }
  // gamma = k * model, least squares.
  double gm = 0.0, mm = 0.0;
  for (const Sample& s : window_) {
    gm += s.gamma * s.model;
    mm += s.model * s.model;
  }
  if (mm > 0.0) {
    const double k = gm / mm;
    double miss = 0.0;
    for (const Sample& s : window_) miss += (s.gamma - k * s.model) * (s.gamma - k * s.model);
    const double misfit = std::sqrt(miss / mm);
    if (k >= 0.0 && k < 1.0 - p_.fit_tolerance && misfit <= p_.fit_tolerance) {
      d.condition = SurfaceCondition::kLossOfEffectiveness;
      d.effectiveness = k;
      d.confidence = std::clamp(1.0 - misfit / p_.fit_tolerance, 0.0, 1.0);
      return d;
    }
  }
  // Moving steadily one way, slower than the model and than the full rate.
  double lo = INFINITY, hi = 0.0;
  bool one_way = true, model_faster = true;
  const double sign = window_.back().gamma >= window_.front().gamma_prev ? 1.0 : -1.0;
  for (const Sample& s : window_) {
    const double moved = sign * (s.gamma - s.gamma_prev);
    one_way = one_way && moved > p_.still_threshold_rad;
    model_faster = model_faster && std::abs(s.model_step) > moved + p_.still_threshold_rad;
    lo = std::min(lo, moved);
    hi = std::max(hi, moved);
  }
  if (one_way && model_faster && hi - lo <= p_.still_threshold_rad && hi < p_.full_rate_fraction * full) {
    d.condition = SurfaceCondition::kRateDegraded;
    d.rate_fraction = hi / full;
    d.confidence = 1.0;
    return d;
  }
  d.condition = SurfaceCondition::kUnknownAnomaly;
  d.confidence = fraction([&](const Sample& s) { return std::abs(s.gamma - s.model) > p_.residual_threshold_rad; });
  return d;
}

FaultDetector::FaultDetector(const std::array<SurfaceLimits, kSurfaces>& limits, const ActuatorPreset& preset,
                             const FdirDetection& detection) {
  monitors_.reserve(kSurfaces);
  for (int i = 0; i < kSurfaces; ++i) monitors_.emplace_back(limits[static_cast<std::size_t>(i)], preset, detection);
}

std::array<DiagnosisChange, kSurfaces> FaultDetector::step(std::int64_t k, const SurfaceVector& command,
                                                           const SurfaceVector& measured, double dt_s) {
  std::array<DiagnosisChange, kSurfaces> changes{};
  for (int i = 0; i < kSurfaces; ++i)
    changes[static_cast<std::size_t>(i)] =
        monitors_[static_cast<std::size_t>(i)].step(k, command[i], measured[i], dt_s);
  return changes;
}

void FaultDetector::pause() {
  for (SurfaceMonitor& m : monitors_) m.pause();
}

void FaultDetector::retune(const FdirDetection& detection) {
  for (SurfaceMonitor& m : monitors_) m.retune(detection);
}

FdirMetrics fdir_metrics(const std::vector<FdirDetectionRecord>& detections, const std::vector<InjectedFault>& injected,
                         double step_s, std::int64_t grace_steps) {
  FdirMetrics m;
  std::vector<bool> found(injected.size(), false);
  for (const FdirDetectionRecord& d : detections) {
    FdirDetectionRecord r = d;
    bool answered = false;
    for (std::size_t j = 0; j < injected.size(); ++j) {
      const InjectedFault& f = injected[j];
      const bool in_force =
          d.detection_step >= f.onset_step && (f.end_step < 0 || d.detection_step < f.end_step + grace_steps);
      if (f.surface != d.surface || !in_force) continue;
      r.onset_step = f.onset_step;
      r.injected_type = f.type;
      r.latency_ms = static_cast<double>(d.detection_step - f.onset_step) * step_s * 1000.0;
      found[j] = true;
      answered = true;
      break;
    }
    (answered ? m.detections : m.false_alarms).push_back(r);
  }
  for (std::size_t j = 0; j < injected.size(); ++j)
    if (!found[j]) m.missed.push_back(injected[j]);
  return m;
}

}  // namespace fcs
