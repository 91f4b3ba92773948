#include "fcs/loop/fly.hpp"

#include "fcs/components.hpp"

namespace fcs {

Flight fly(ClosedLoop& loop, const RowSink& on_row) {
  const Scenario& s = loop.scenario();
  MetricsAccumulator metrics(s.aircraft.effectiveness(), s.aircraft.limits);
  TraceRow row;
  ControllerDiagnostics diag;
  while (!loop.done()) {
    loop.step(row, on_row ? &diag : nullptr);
    metrics.add(row);
    if (on_row) on_row(row, diag);
  }
  Flight f;
  f.metrics = metrics.result();
  if (s.fdir.enabled()) f.metrics.fdir = run_fdir_metrics(s, loop.fdir_detections());
  f.events = loop.events();
  return f;
}

Flight fly(const Scenario& scenario, const node::NodeSettings& settings, const RowSink& on_row) {
  ClosedLoop loop(scenario, settings);
  return fly(loop, on_row);
}

}  // namespace fcs
