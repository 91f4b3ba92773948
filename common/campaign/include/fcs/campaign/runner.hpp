// Flying a campaign's runs in process: every run with every variant, through fcs::ClosedLoop and the
// same metrics accumulator fcs-sim uses, on as many threads as asked. Results come back in run order
// whatever the thread count, so what is written of them does not depend on it.
#pragma once

#include "fcs/campaign/campaign.hpp"
#include "fcs/campaign/sample.hpp"
#include "fcs/metrics.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace fcs::campaign {

struct VariantRun {
  std::string error;  // empty: flown; otherwise why its scenario could not be built or flown
  RunMetrics metrics;
  std::vector<double> envelope;  // alpha (rad), beta (rad), p (rad/s) at each envelope sample, interleaved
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

// Whether a flown run departed: unbounded, or a max |error| beyond the campaign's departure limits.
bool departed(const Campaign& c, const RunMetrics& m);

}  // namespace fcs::campaign
