// Fault detection and isolation from measurements (docs/FDIR.md). Each surface has a healthy model of
// its actuator chain (the bank's own ActuatorChannel: rate limit, position limits, dead zone or
// backlash), stepped with the command the surface followed and re-anchored every step to the measured
// position; the residual between the measured and the predicted position fails a step when it exceeds
// a threshold. A surface whose residual fails for persistence_steps in a row is detected, and the
// window of those steps decides its condition; it recovers only after recovery_steps steps on which the
// measurement matched the healthy model where the fault would have predicted otherwise.
#pragma once

#include "fcs/actuator.hpp"
#include "fcs/allocator.hpp"
#include "fcs/events.hpp"
#include "fcs/model.hpp"

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

namespace fcs {

enum class SurfaceCondition {
  kHealthy,
  kStuck,
  kFloating,
  kHardover,
  kLossOfEffectiveness,
  kRateDegraded,
  kUnknownAnomaly,
};
inline constexpr int kSurfaceConditions = 7;
// "healthy", "stuck", "floating", "hardover", "loss_of_effectiveness", "rate_degraded", "unknown_anomaly"
const char* condition_name(SurfaceCondition c);
std::optional<SurfaceCondition> condition_from_name(const std::string& name);

// active: the diagnosis may drive the allocator (reconfiguration: detected) and the responses;
// passive: it is computed and reported only; disabled: no FDIR in the run.
enum class FdirMode { kActive, kPassive, kDisabled };
const char* fdir_mode_name(FdirMode m);

struct FdirDetection {
  double residual_threshold_rad = 0.0;  // |measured - model| above this fails a step
  int persistence_steps = 1;            // failing steps in a row before a detection
  int recovery_steps = 1;               // informative matching steps in a row before a recovery
  double still_threshold_rad = 0.0;     // |gamma_k - gamma_{k-1}| at most this: the surface did not move
  double zero_tolerance_rad = 0.0;      // |gamma| at most this: trailing at zero (floating)
  double stop_tolerance_rad = 0.0;      // within this of a position limit: at the stop
  double fit_tolerance = 0.0;           // loss of effectiveness: relative misfit of gamma = k * model allowed
  double full_rate_fraction = 1.0;      // a step moving at least this fraction of the rate limit is at full rate
};

// What one surface is diagnosed with, after a step.
struct SurfaceDiagnosis {
  SurfaceCondition condition = SurfaceCondition::kHealthy;
  double confidence = 1.0;          // fraction of the detection window the condition explains, [0, 1]
  std::int64_t detected_step = -1;  // step of the detection in force (-1: healthy)
  double position_rad = 0.0;        // measured gamma of this step
  double residual_rad = 0.0;        // measured - model, this step
  double stuck_position_rad = 0.0;  // stuck, hardover: where it is held (rad); floating: 0
  double effectiveness = 1.0;       // estimated fraction of the nominal effect: floating 0, loss k, else 1
  double rate_fraction = 1.0;       // rate_degraded: estimated fraction of the rate limit left
  bool parked = false;              // an fdir action parked it: held at stuck_position_rad, its fail-safe position
};

// The allocator's view of a diagnosis (as SurfaceHealth is the truth's): stuck and hard-over surfaces
// are fixed where they are, a parked one at its fail-safe position, a floating one has no effect, a
// loss of effectiveness scales the column.
SurfaceAllocationHealth allocation_health(const SurfaceDiagnosis& d, double actuator_slope);

// What happened to a surface's diagnosis at a step.
enum class DiagnosisChange { kNone, kDetected, kReclassified, kRecovered };

class SurfaceMonitor {
 public:
  SurfaceMonitor(const SurfaceLimits& limits, const ActuatorPreset& preset, const FdirDetection& detection);
  // One step: the command the surface followed, the position measured, over dt. The first step after
  // construction at k = 0 starts from the bank's initial state; any other first step (a monitor that
  // joins a running loop, or resumes after a pause) starts the model from the measured position once it
  // shows the chain's state (resync in fdir.cpp).
  DiagnosisChange step(std::int64_t k, double command_rad, double measured_rad, double dt_s);
  // Commands stopped (fail-safe): nothing is judged until the next step, which restarts the model.
  void pause() { anchored_ = false; }
  // New thresholds from the next step on (a run-time change); the window and counts carry on.
  void retune(const FdirDetection& detection) { p_ = detection; }
  const SurfaceDiagnosis& diagnosis() const { return diagnosis_; }

 private:
  struct Sample {
    double gamma, gamma_prev, model, model_step;
  };
  DiagnosisChange resync(double measured_rad);
  SurfaceDiagnosis classify() const;
  bool informative_match(double gamma, double model) const;
  double full_step(double dt_s) const;

  SurfaceLimits limits_;
  ActuatorPreset preset_;
  FdirDetection p_;
  ActuatorChannel model_;
  bool anchored_ = false;
  bool started_ = false;
  bool resyncing_ = false;
  int resync_steps_ = 0;
  double gamma_prev_ = 0.0;
  double dt_s_ = 0.0;
  int failing_ = 0;
  int recovering_ = 0;
  std::deque<Sample> window_;  // the last persistence_steps steps
  SurfaceDiagnosis diagnosis_;
};

// One monitor per surface.
class FaultDetector {
 public:
  FaultDetector(const std::array<SurfaceLimits, kSurfaces>& limits, const ActuatorPreset& preset,
                const FdirDetection& detection);
  std::array<DiagnosisChange, kSurfaces> step(std::int64_t k, const SurfaceVector& command,
                                              const SurfaceVector& measured, double dt_s);
  void pause();
  void retune(const FdirDetection& detection);
  const SurfaceDiagnosis& diagnosis(int surface) const {
    return monitors_[static_cast<std::size_t>(surface)].diagnosis();
  }

 private:
  std::vector<SurfaceMonitor> monitors_;
};

// A table-driven limit check (config/fdir/*.yaml `watches`, after cFS's Limit Checker): one numeric
// field of a loop topic compared with a limit every step; `persistence_steps` failing steps in a row
// fire its action. A field whose newest sample is older than `stale_age_ms` (sim time) is stale:
// neither failing nor passing.
enum class WatchComparison { kGreater, kGreaterEqual, kLess, kLessEqual, kAbsGreater };
inline constexpr int kWatchComparisons = 5;
const char* comparison_name(WatchComparison c);  // "gt", "ge", "lt", "le", "abs_gt"
std::optional<WatchComparison> comparison_from_name(const std::string& name);
const char* comparison_symbol(WatchComparison c);  // ">", ">=", "<", "<=", "|x| >"
bool comparison_fails(WatchComparison c, double value, double limit);

// metrics.json `fdir`: detections against the faults known to be injected (the scenario's, and those
// the truth reported during the run).
struct InjectedFault {
  int surface = 0;
  std::string type;             // fault_type_name
  std::int64_t onset_step = 0;  // first step it acts on
  std::int64_t end_step = -1;   // first step it no longer acts on (-1: the end of the run)
};

struct FdirDetectionRecord {
  int surface = 0;
  std::string condition;
  std::int64_t detection_step = 0;
  std::optional<std::int64_t> onset_step;  // of the injected fault it answers
  std::optional<std::string> injected_type;
  std::optional<double> latency_ms;
};

struct FdirMetrics {
  std::vector<FdirDetectionRecord> detections;  // true detections, in step order
  std::vector<FdirDetectionRecord> false_alarms;
  std::vector<InjectedFault> missed;  // injected faults never detected on their surface
};

// A detection answers the injected fault on its surface in force at the detection step (or ended no
// more than `grace_steps` before it); any other is a false alarm.
// `detections` need only surface, condition and detection_step.
FdirMetrics fdir_metrics(const std::vector<FdirDetectionRecord>& detections, const std::vector<InjectedFault>& injected,
                         double step_s, std::int64_t grace_steps);

}  // namespace fcs
