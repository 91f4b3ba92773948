// Flying a scenario in process to its result: the one loop fcs-sim, the campaign runner, the benches
// and the tests share (ClosedLoop stepped to the end, the metrics accumulated as the plant accumulates
// them, the FDIR's metrics computed as the plant computes them).
#pragma once

#include "fcs/loop/closed_loop.hpp"
#include "fcs/metrics.hpp"

#include <functional>
#include <vector>

namespace fcs {

struct Flight {
  RunMetrics metrics;                     // metrics.json; `fdir` when the scenario has FDIR
  std::vector<node::EventRecord> events;  // the run's events, oldest first
};

// Called with each step's trace row (t_k, x_k, r_k, v_k, u_k, gamma_k) and the controller's terms.
using RowSink = std::function<void(const TraceRow& row, const ControllerDiagnostics& diag)>;

// Flies `loop` from its current step to the end.
Flight fly(ClosedLoop& loop, const RowSink& on_row = {});
// Builds the loop of `scenario` and flies it.
Flight fly(const Scenario& scenario, const node::NodeSettings& settings, const RowSink& on_row = {});

}  // namespace fcs
