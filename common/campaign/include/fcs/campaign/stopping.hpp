// fcs-campaign --until: a target on the uncertainty of a campaign's figures, read off the runs flown
// so far exactly as summary.json states it, e.g.
//   departed.upper<0.05             the one-sided upper bound on P(departed) of every variant below 0.05
//   baseline.departed.halfwidth<0.02  the half-width of baseline's Clopper-Pearson interval on it
//   rms.alpha_deg.p95.halfwidth<0.1   the half-width of the bootstrap interval of every variant's p95 RMS alpha
//   false_alarm.upper<0.003         (kind fdir) the upper bound on P(a run has a false alarm)
// [VARIANT.]QUANTITY.MEASURE(<|>)NUMBER: QUANTITY departed, bounded, false_alarm or METRIC.STAT (a real
// metric of metrics.json and mean, p50, p95 or p99); MEASURE upper, lower (a proportion's one-sided
// bounds; a statistic's interval ends) or halfwidth (half the two-sided interval's width).
#pragma once

#include "fcs/campaign/campaign.hpp"
#include "fcs/campaign/outputs.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace fcs::campaign {

struct StopTarget {
  enum class Measure { kUpper, kLower, kHalfWidth };
  std::string text;       // as given
  std::string variant;    // "": every variant
  std::string quantity;   // "departed", "bounded", "false_alarm", or a metric name
  std::string statistic;  // a metric's: "mean", "p50", "p95", "p99"; a proportion's: ""
  Measure measure = Measure::kUpper;
  bool below = true;  // '<' (else '>')
  double value = 0.0;
};

// Throws std::invalid_argument saying what is wrong with the text for this campaign.
StopTarget parse_stop_target(const std::string& text, const Campaign& c);

// The target's measure per variant it names, read on the rows of t (runs 0 .. rows - 1, in order) as
// summary.json would state it for a campaign of that many runs; NaN when it cannot be read yet
// (no run flown), which does not meet the target.
struct TargetReading {
  std::string variant;
  double value = 0.0;
  bool met = false;
};
std::vector<TargetReading> read_target(const Campaign& c, const RunsTable& t, std::uint64_t seed,
                                       const StopTarget& target);

}  // namespace fcs::campaign
