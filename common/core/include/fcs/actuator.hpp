// One surface's actuator chain (SPEC §4), stepped once per loop step:
//   1. command-replacing fault    (FaultStage::on_command)
//   2. rate limit                 clip(u, u_prev - rho dt, u_prev + rho dt)
//   3. position clip              [lo, hi]
//   4. input nonlinearity         none (gamma = phi u) | dead zone (eq. 7) | backlash (eq. 10)
//   5. clip gamma                 [lo, hi]
//   6. output fault               (FaultStage::on_output)
//   7. optional first-order lag   tau (A4: default 0, no actuator dynamics)
#pragma once

#include "fcs/model.hpp"
#include "fcs/types.hpp"

#include <array>
#include <memory>

namespace fcs {

enum class NonlinearityKind { kNone, kDeadZone, kBacklash };

struct ActuatorPreset {
  NonlinearityKind kind = NonlinearityKind::kNone;
  double slope = 1.0;                        // phi (eq. 6)
  double deadzone_right_rad = 0.0;           // z_r > 0 (eq. 7)
  double deadzone_left_rad = 0.0;            // z_l > 0 (eq. 7), band is (-z_l, z_r)
  double backlash_right_rad = 0.0;           // Z_r > 0 (eq. 10)
  double backlash_left_rad = 0.0;            // Z_l < 0 (eq. 10)
  double backlash_initial_output_rad = 0.0;  // A5: backlash output starts at 0
  double lag_time_constant_s = 0.0;          // A4
};

// Dead zone, eq. 7: exactly 0 inside (-z_l, z_r), slope phi outside.
double dead_zone(double u, double slope, double z_right, double z_left);

// The command that holds a healthy surface of this preset at gamma (rad) at rest: the inverse of the
// input nonlinearity (dead zone: gamma/phi shifted by the band edge on gamma's side; backlash: gamma/phi
// plus the middle of the gap; none: gamma/phi). For a service that joins a running loop and must start
// from where the surfaces are (docs/RESILIENCE.md).
double command_holding(const ActuatorPreset& preset, double gamma_rad);

// Backlash, eq. 10, with memory. The output follows phi (u - Z_r) while the input pushes it up,
// phi (u - Z_l) while it pushes it down, and holds inside the gap.
class Backlash {
 public:
  Backlash(double slope, double z_right, double z_left, double initial_output)
      : slope_(slope), z_right_(z_right), z_left_(z_left), output_(initial_output) {}
  double step(double u) { return step(u, z_right_, z_left_); }
  // One step with a (possibly widened) gap [z_left, z_right].
  double step(double u, double z_right, double z_left);
  double output() const { return output_; }
  double z_right() const { return z_right_; }
  double z_left() const { return z_left_; }
  void reset(double output) { output_ = output; }

 private:
  double slope_, z_right_, z_left_, output_;
};

// A fault that widens the input nonlinearity (step 4): which kind, and the width added on each side.
// A surface whose preset has no such nonlinearity gains one (with the preset's slope), replacing its own.
struct NonlinearityGrowth {
  NonlinearityKind kind = NonlinearityKind::kNone;  // kNone: no growth
  double width_rad = 0.0;
};

// What a fault sees of its surface when it acts.
struct FaultContext {
  double t_s = 0.0;
  double dt_s = 0.0;
  const SurfaceLimits* limits = nullptr;
  double previous_command_rad = 0.0;  // u_prev, the rate-limited, clipped command of the last step
  double previous_output_rad = 0.0;   // gamma of the last step
};

// The fault plug at chain steps 1 and 6. The default does nothing; fault models override.
class FaultStage {
 public:
  virtual ~FaultStage() = default;
  // Step 1: may replace the command before the rate limit.
  virtual double on_command(double u_rad, const FaultContext&) { return u_rad; }
  // Multiplier on the rate limit for this step (rate_degradation), in (0, 1].
  virtual double rate_limit_scale(const FaultContext&) { return 1.0; }
  // Step 4: widens the dead zone band or the backlash gap.
  virtual NonlinearityGrowth nonlinearity_growth(const FaultContext&) { return {}; }
  // Step 6: may change the clipped output gamma.
  virtual double on_output(double gamma_rad, const FaultContext&) { return gamma_rad; }
};

// What one step of one surface did, for diagnostics and metrics.
struct ActuatorStepReport {
  double command_rad = 0.0;  // after steps 1-3 (what the surface was driven to)
  double output_rad = 0.0;   // gamma after step 7
  bool rate_limited = false;
  bool position_limited = false;  // command clipped at step 3 or output clipped at step 5
};

class ActuatorChannel {
 public:
  ActuatorChannel(const SurfaceLimits& limits, const ActuatorPreset& preset);

  // Runs the chain once for command u (rad) at time t over dt.
  ActuatorStepReport step(double u_rad, double t_s, double dt_s);

  double output() const { return output_; }
  double previous_command() const { return u_prev_; }
  const SurfaceLimits& limits() const { return limits_; }
  const ActuatorPreset& preset() const { return preset_; }
  // Installs a fault stage (nullptr: none). The channel owns it.
  void set_fault_stage(std::unique_ptr<FaultStage> stage) { fault_ = std::move(stage); }
  FaultStage* fault_stage() const { return fault_.get(); }
  // Removes any fault stage (a cleared fault restores the healthy chain).
  void clear_fault() { fault_.reset(); }
  // Starts the chain at rest at command u (clipped to the position limits): the previous command is
  // u and the surface sits where u holds it (nonlinearity at u, clipped; the backlash memory there, the
  // lag settled). A restarted actuator_bank joining a running loop does this with its first command,
  // so the surfaces do not jump back to the initial state (docs/RESILIENCE.md).
  void start_at_rest(double u_rad);
  // Puts the surface at gamma (output and backlash memory), keeping the previous command: a model
  // re-anchored to the measured position every step predicts one step ahead of it (fcs/fdir.hpp).
  void anchor_output(double gamma_rad) {
    output_ = gamma_rad;
    backlash_.reset(gamma_rad);
  }

 private:
  double nonlinearity(double u, const NonlinearityGrowth& growth);

  SurfaceLimits limits_;
  ActuatorPreset preset_;
  Backlash backlash_;
  double u_prev_ = 0.0;
  double output_ = 0.0;  // gamma after the lag
  std::unique_ptr<FaultStage> fault_;
};

// The five surfaces together.
class ActuatorBank {
 public:
  ActuatorBank(const std::array<SurfaceLimits, kSurfaces>& limits, const ActuatorPreset& preset);
  // One step of every surface; reports (optional) per surface.
  SurfaceVector step(const SurfaceVector& u, double t_s, double dt_s,
                     std::array<ActuatorStepReport, kSurfaces>* reports = nullptr);
  SurfaceVector output() const;
  ActuatorChannel& channel(int i) { return channels_[static_cast<std::size_t>(i)]; }
  const ActuatorChannel& channel(int i) const { return channels_[static_cast<std::size_t>(i)]; }

 private:
  std::array<ActuatorChannel, kSurfaces> channels_;
};

}  // namespace fcs
