// Surface faults (SPEC §4 fault taxonomy). A SurfaceFault is a FaultStage: it plugs into the actuator
// chain at steps 1 (command) and 6 (output), and may scale the rate limit (step 2) or widen the input
// nonlinearity (step 4). It is active from activation_s for duration_s (0: until cleared).
#pragma once

#include "fcs/actuator.hpp"
#include "fcs/model.hpp"

#include <optional>
#include <string>
#include <vector>

namespace fcs {

enum class FaultType {
  kStuck,
  kHardover,
  kFloat,
  kLossOfEffectiveness,
  kBias,
  kRateDegradation,
  kDeadzoneGrowth,
  kBacklashGrowth,
  kOscillation,
};

// Names as on the CLI, in config and on the bus: "stuck", "hardover", "float", ...
const char* fault_type_name(FaultType t);
std::optional<FaultType> fault_type_from_name(const std::string& name);

enum class HardoverDirection { kLatched, kUpper, kLower };  // latched: the command's sign at onset
enum class OscillationMode { kLiquid, kSolid };             // liquid: added to gamma; solid: replaces it

struct FaultSpec {
  FaultType type = FaultType::kStuck;
  std::string id;             // who/what injected it, echoed on surface_health
  double activation_s = 0.0;  // sim time at which it takes effect
  double duration_s = 0.0;    // 0: permanent until cleared
  // stuck: at the onset value unless angle_rad is given; hardover: direction
  std::optional<double> angle_rad;
  HardoverDirection hardover = HardoverDirection::kLatched;
  double factor = 1.0;         // loss_of_effectiveness: k in [0, 1]; rate_degradation: fraction in (0, 1]
  double bias_rad = 0.0;       // bias
  double growth_rad = 0.0;     // deadzone_growth / backlash_growth: added width (>= 0)
  double amplitude_rad = 0.0;  // oscillation
  double frequency_hz = 0.0;   // oscillation (> 0)
  OscillationMode oscillation = OscillationMode::kLiquid;
};

// Empty when the spec is acceptable for a surface with these limits; otherwise the reason
// (NaN, factor outside its range, angle outside the surface's limits, ...).
std::string validate_fault(const FaultSpec& spec, const SurfaceLimits& limits);

// What the allocator and the tools learn of a surface (fcs/surface_health).
struct SurfaceHealth {
  bool fault_active = false;
  std::optional<FaultType> type;
  std::string fault_id;
  double effectiveness = 1.0;       // 0 for float, k for loss of effectiveness
  bool position_fixed = false;      // stuck or hard-over: the surface does not follow commands
  double fixed_position_rad = 0.0;  // where it is now (surface_health() fills in the current output)
};

class SurfaceFault final : public FaultStage {
 public:
  // Throws std::invalid_argument with validate_fault's reason.
  SurfaceFault(const FaultSpec& spec, const SurfaceLimits& limits);
  double on_command(double u_rad, const FaultContext& ctx) override;
  double rate_limit_scale(const FaultContext& ctx) override;
  NonlinearityGrowth nonlinearity_growth(const FaultContext& ctx) override;
  double on_output(double gamma_rad, const FaultContext& ctx) override;

  bool active_at(double t_s) const;
  // Health as of time t (after the step at t has run).
  SurfaceHealth health(double t_s) const;
  const FaultSpec& spec() const { return spec_; }

 private:
  FaultSpec spec_;
  SurfaceLimits limits_;
  std::optional<double> latched_;  // stuck value or hard-over target, fixed at onset
};

// Fault management on a bank, one fault per surface: installing a new one replaces the old.
// inject_fault throws std::invalid_argument (validate_fault's reason) for a bad spec.
void inject_fault(ActuatorBank& bank, int surface, const FaultSpec& spec);
void clear_fault(ActuatorBank& bank, int surface);
const SurfaceFault* installed_fault(const ActuatorBank& bank, int surface);  // nullptr: none
// Health of a surface after the step at t_s (fixed_position_rad is the surface's current output).
SurfaceHealth surface_health(const ActuatorBank& bank, int surface, double t_s);

// The actuator bank together with its faults: faults scheduled for a surface are installed when
// their activation time comes (a later one replaces an earlier one), cleared on request. Both the
// in-process loop and the actuator_bank service step the surfaces through this.
class ActuatorStage {
 public:
  explicit ActuatorStage(ActuatorBank bank) : bank_(std::move(bank)) {}
  // Validates and queues a fault (throws std::invalid_argument with the reason).
  void schedule_fault(int surface, const FaultSpec& spec);
  // Removes the installed and any queued faults of a surface.
  void clear_faults(int surface);
  // Installs due faults, then runs every surface's chain once.
  SurfaceVector step(const SurfaceVector& u, double t_s, double dt_s,
                     std::array<ActuatorStepReport, kSurfaces>* reports = nullptr);
  SurfaceHealth health(int surface, double t_s) const { return surface_health(bank_, surface, t_s); }
  ActuatorBank& bank() { return bank_; }
  const ActuatorBank& bank() const { return bank_; }

 private:
  struct Pending {
    int surface;
    FaultSpec spec;
  };
  ActuatorBank bank_;
  std::vector<Pending> pending_;  // in scheduling order
};

}  // namespace fcs
