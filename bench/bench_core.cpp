// Core benchmarks: one plant step, one actuator-bank step, one controller step, one allocation, and
// the whole 20 s paper scenario in process, reported as a real-time factor (sim seconds per wall second).
#include "fcs/components.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/config/node_settings.hpp"
#include "fcs/loop/fly.hpp"

#include <benchmark/benchmark.h>

#include <string>

namespace {

const fcs::Scenario& paper_deadzone() {
  static const fcs::Scenario s =
      fcs::config::load_scenario(std::string(FCS_SOURCE_DIR) + "/config/scenarios/paper-deadzone.yaml");
  return s;
}

void BM_PlantStep(benchmark::State& state) {
  const fcs::Scenario& s = paper_deadzone();
  const fcs::StateVector x0 = (fcs::StateVector() << 0.05, 0.01, 0.1, 0.02, 0.01).finished();
  fcs::Plant plant(s.aircraft, x0);
  const fcs::SurfaceVector gamma = fcs::SurfaceVector::Constant(0.01);
  const double t = 7.5;
  for (auto _ : state) {
    plant.reset(x0);  // the open loop is unstable: keep the state where a flight would be
    plant.step(gamma, t, s.step_s);
    benchmark::DoNotOptimize(plant.state());
  }
}
BENCHMARK(BM_PlantStep);

void BM_ActuatorBankStep(benchmark::State& state) {
  fcs::Scenario s = paper_deadzone();
  fcs::ActuatorBank bank = fcs::make_actuator_bank(s);
  fcs::SurfaceVector u = fcs::SurfaceVector::Constant(0.2);
  double t = 0.0;
  for (auto _ : state) {
    u = -u;  // keep the rate limiter and nonlinearity busy
    benchmark::DoNotOptimize(bank.step(u, t, s.step_s));
    t += s.step_s;
  }
}
BENCHMARK(BM_ActuatorBankStep);

void BM_ControllerStep(benchmark::State& state, const char* scenario) {
  const fcs::Scenario s = fcs::config::load_scenario(std::string(FCS_SOURCE_DIR) + "/config/scenarios/" + scenario);
  auto ctl = fcs::make_controller(s);
  const fcs::StateVector x = (fcs::StateVector() << 0.05, 0.01, 0.1, 0.02, 0.01).finished();
  const fcs::AxisVector r = (fcs::AxisVector() << 0.087, 0.0, 0.17).finished();
  for (auto _ : state) benchmark::DoNotOptimize(ctl->step(x, r, s.step_s, nullptr));
}
BENCHMARK_CAPTURE(BM_ControllerStep, adaptive_nn, "paper-deadzone.yaml");
BENCHMARK_CAPTURE(BM_ControllerStep, baseline, "paper-deadzone-baseline.yaml");

void BM_AllocatorSolve(benchmark::State& state) {
  const fcs::Scenario& s = paper_deadzone();
  fcs::AllocationStage stage = fcs::make_allocation_stage(s);
  fcs::AxisVector v = (fcs::AxisVector() << 0.5, -0.3, 0.1).finished();
  for (auto _ : state) {
    v = -v;
    benchmark::DoNotOptimize(stage.allocate(v, s.step_s));
  }
}
BENCHMARK(BM_AllocatorSolve);

// The whole paper scenario; counter real_time_factor = simulated seconds per wall second.
void BM_PaperScenario(benchmark::State& state, const char* scenario) {
  const std::string path = std::string(FCS_SOURCE_DIR) + "/config/scenarios/" + scenario;
  const fcs::Scenario s = fcs::config::load_scenario(path);
  const fcs::node::NodeSettings settings = fcs::config::node_settings_for(path);
  for (auto _ : state) {
    const fcs::Flight f = fcs::fly(s, settings);
    benchmark::DoNotOptimize(f.metrics.rms_alpha_deg);
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(s.duration_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["steps_per_s"] = benchmark::Counter(
      static_cast<double>(s.steps()) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_PaperScenario, paper_deadzone, "paper-deadzone.yaml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PaperScenario, paper_backlash, "paper-backlash.yaml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PaperScenario, paper_deadzone_baseline, "paper-deadzone-baseline.yaml")
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
