#include "fcs/service/status.hpp"

#include "fcs/node/samples.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace fcs::service {

void LoopCounters::output(std::int64_t step, double sim_time_s, double processing_us) {
  ++steps_processed;
  last_step = step;
  last_sim_time_s = sim_time_s;
  processing_sum_us += processing_us;
  processing_max_us = std::max(processing_max_us, processing_us);
}

double LoopCounters::processing_mean_us() const {
  return steps_processed ? processing_sum_us / static_cast<double>(steps_processed) : 0.0;
}

bus::ServiceStatus status_sample(const StatusInputs& in) {
  using bus::Rejection;
  bus::ServiceStatus s;
  s.service = in.service;
  s.state = node::state_msg(in.state);
  s.mode = std::string(bus::mode_name(in.mode));
  s.deadline_misses_requested = in.deadline_misses_requested;
  s.deadline_misses_offered = in.deadline_misses_offered;
  s.rejected_non_finite = in.rejections[Rejection::kNonFinite];
  s.rejected_out_of_range = in.rejections[Rejection::kOutOfRange];
  s.rejected_stale = in.rejections[Rejection::kStale];
  s.rejected_duplicate = in.rejections[Rejection::kDuplicate];
  s.rejected_out_of_sequence = in.rejections[Rejection::kOutOfSequence];
  s.rejected_malformed = in.rejections[Rejection::kMalformed];
  s.rejected_unexpected_writer = in.rejections[Rejection::kUnexpectedWriter];
  s.loop.steps_processed = in.loop.steps_processed;
  s.loop.last_step = in.loop.last_step;
  s.loop.last_sim_time_s = in.loop.last_sim_time_s;
  s.loop.processing_time_mean_us = in.loop.processing_mean_us();
  s.loop.processing_time_max_us = in.loop.processing_max_us;
  s.detail = in.detail;
  return s;
}

RunIsolation::Decision RunIsolation::on_discovery(const std::vector<dds::RemoteIdentity>& foreign, bool running) {
  Decision d;
  std::string first_run;
  for (const auto& o : foreign) {
    if (o.started_ms > 0 && o.started_ms < started_ms_) first_run = o.run;
  }
  if (!running && !first_run.empty()) {
    std::string hosts;
    for (const auto& o : foreign) {
      if (o.run == first_run) hosts += (hosts.empty() ? "" : ", ") + o.name + (o.host.empty() ? "" : " on " + o.host);
    }
    d.refuse = fmt::format(
        "domain {} already carries run {} ({}): one loop per domain; stop it or choose another "
        "--domain",
        domain_id_, first_run, hosts);
    return d;
  }
  for (const auto& o : foreign) {
    if (seen_.emplace(o.run + "/" + o.name + "/" + o.host, o).second) d.newly_seen.push_back(o);
  }
  return d;
}

}  // namespace fcs::service
