// Flying a campaign's runs in process: every run with every variant, through fcs::ClosedLoop and the
// same metrics accumulator fcs-sim uses, on as many threads as asked. Results come back in run order
// whatever the thread count, so what is written of them does not depend on it.
#pragma once

#include "fcs/campaign/campaign.hpp"
#include "fcs/campaign/sample.hpp"
#include "fcs/loop/fly.hpp"
#include "fcs/metrics.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace fcs::campaign {

// What the FDIR made of one drawn fault of a run (campaigns of kind fdir).
struct FaultOutcome {
  bool detected = false;        // a detection on its surface while it was in force
  std::string condition;        // the first diagnosis ("" when missed)
  std::string final_condition;  // the surface's diagnosis when the fault ends, or the run does ("healthy"
                                // after a recovery; "" when missed)
  double latency_ms = 0.0;      // from the onset to the detection
};

struct FdirOutcome {
  std::int64_t detections = 0, false_alarms = 0, missed = 0;  // metrics.json fdir's lists, counted
  // The first false alarm: its surface, diagnosis and time ("" and NaN without one).
  std::string false_alarm_surface, false_alarm_condition;
  double false_alarm_t_s = 0.0;
  std::vector<FaultOutcome> faults;  // one per drawn fault (Campaign::fault_count)
};

struct VariantRun {
  std::string error;  // empty: flown; otherwise why its scenario could not be built or flown
  RunMetrics metrics;
  std::vector<double> envelope;  // alpha (rad), beta (rad), p (rad/s) at each envelope sample, interleaved
  FdirOutcome fdir;              // campaigns of kind fdir
};

struct RunResult {
  Sample sample;
  std::vector<VariantRun> variants;        // one per Campaign::variants
  std::vector<double> reference_envelope;  // alpha_ref, beta_ref, p_ref at each envelope sample
};

// Run `run` of the campaign, flown with every variant.
RunResult fly_run(const Campaign& c, std::uint64_t seed, std::int64_t run);

// Runs [first, last) on `threads` threads (>= 1), in run order. on_done(n) is called after each run
// with the number of runs finished so far, from the thread that finished it (serialised).
// An exception of any run (other than a variant's own failure, which is recorded) is rethrown here.
std::vector<RunResult> fly_runs(const Campaign& c, std::uint64_t seed, std::int64_t first, std::int64_t last,
                                int threads, const std::function<void(std::int64_t)>& on_done = {});

// The runs listed (any order) on `threads` threads; on_run(result) is called after each, from the
// thread that flew it (serialised, in the order they finish). Failures as fly_runs.
void fly_run_list(const Campaign& c, std::uint64_t seed, const std::vector<std::int64_t>& runs, int threads,
                  const std::function<void(RunResult&&)>& on_run);

// What the FDIR made of the drawn faults of the scenario `s` flew (campaigns of kind fdir).
FdirOutcome fdir_outcome(const Campaign& c, const Scenario& s, const Flight& flight);

// Whether a flown run departed: unbounded, or a max |error| beyond the campaign's departure limits.
bool departed(const Campaign& c, const RunMetrics& m);

}  // namespace fcs::campaign
