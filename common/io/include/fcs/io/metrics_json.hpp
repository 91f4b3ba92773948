// metrics.json (SPEC §10).
#pragma once

#include "fcs/metrics.hpp"

#include <map>
#include <string>

namespace fcs::io {

// Extra top-level numeric fields (e.g. loop latency in realtime mode) go in `extra`, keyed by
// dotted path ("loop_latency_us.p50" becomes {"loop_latency_us": {"p50": ...}}).
std::string metrics_to_json(const RunMetrics& m, const std::string& scenario_name,
                            const std::map<std::string, double>& extra = {});
void write_metrics_json(const std::string& path, const RunMetrics& m, const std::string& scenario_name,
                        const std::map<std::string, double>& extra = {});

}  // namespace fcs::io
