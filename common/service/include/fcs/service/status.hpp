// What a service says of itself on fcs/service_status, assembled from its counters; and the decision
// a service takes about another loop on its domain. Both pure, so the skeleton's tests need no DDS.
#pragma once

#include "fcs/bus/types.hpp"
#include "fcs/bus/verdict.hpp"
#include "fcs/dds/participant.hpp"
#include "fcs/node/node.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fcs::service {

// The loop statistics of a service: outputs and how long each took from its input.
struct LoopCounters {
  std::uint64_t steps_processed = 0;
  std::int64_t last_step = -1;
  double last_sim_time_s = 0.0;
  double processing_sum_us = 0.0;
  double processing_max_us = 0.0;
  void output(std::int64_t step, double sim_time_s, double processing_us);
  double processing_mean_us() const;
};

struct StatusInputs {
  std::string service;
  node::ServiceState state = node::ServiceState::kStarting;
  bus::Mode mode = bus::Mode::kLockstep;
  std::uint64_t deadline_misses_requested = 0;
  std::uint64_t deadline_misses_offered = 0;
  bus::RejectionCounters rejections;
  LoopCounters loop;
  std::string detail;  // cut to the IDL's bound on the wire (the log has the whole text)
};
bus::ServiceStatus status_sample(const StatusInputs& in);

// Other loops on this service's domain: a service that is not running yet refuses to start when a
// loop of another run was there first (its oldest service started before this one), so that loop
// flies on untouched; otherwise the other run's services are noted, each once (run, name, host).
class RunIsolation {
 public:
  RunIsolation(int domain_id, std::int64_t started_ms) : domain_id_(domain_id), started_ms_(started_ms) {}
  struct Decision {
    std::optional<std::string> refuse;            // why this service must not start
    std::vector<dds::RemoteIdentity> newly_seen;  // other runs' services not seen before
  };
  Decision on_discovery(const std::vector<dds::RemoteIdentity>& foreign, bool running);
  std::size_t ignored() const { return seen_.size(); }

 private:
  int domain_id_;
  std::int64_t started_ms_;
  std::map<std::string, dds::RemoteIdentity> seen_;  // by run + name + host
};

}  // namespace fcs::service
