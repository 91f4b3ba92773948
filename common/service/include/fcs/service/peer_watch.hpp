// The other services as fcs/service_status tells them: which statuses to believe (only a service
// speaks for itself, SPEC §9), and which services went silent (their status liveliness lapsed and
// did not come back within silence_confirm_ms).
#pragma once

#include "fcs/bus/types.hpp"
#include "fcs/dds/bus.hpp"

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace fcs::service {

using bus::Rejection;
using bus::Verdict;
using dds::Bus;
using dds::Clock;
using dds::InstanceHandle;
using dds::SampleMeta;

class PeerWatch {
 public:
  using Reject = std::function<void(const Verdict&)>;
  PeerWatch(std::string self, const Bus& bus, double silence_confirm_ms, Reject reject);

  // A status sample: the status to act on, or none (rejected, our own, or its writer's participant
  // not discovered yet -- then it is held and handed back by retry_undiscovered()).
  std::optional<bus::ServiceStatus> on_sample(const bus::ServiceStatus& s, const SampleMeta& meta);
  // The held statuses whose writers are now discovered, vetted as on_sample does.
  std::vector<bus::ServiceStatus> retry_undiscovered();
  // A status writer's liveliness changed at `now`.
  void on_liveliness(const InstanceHandle& handle, bool alive, Clock::time_point now);
  // The services whose silence is confirmed at `now` (each reported once).
  std::vector<std::string> confirm_silences(Clock::time_point now);
  // When the next silence would be confirmed (none: no suspect).
  std::optional<Clock::time_point> next_confirmation() const;
  const std::map<std::string, bus::ServiceStatus>& peers() const { return peers_; }

 private:
  std::string self_;
  const Bus& bus_;
  double silence_confirm_ms_;
  Reject reject_;
  std::map<std::string, bus::ServiceStatus> peers_;
  std::vector<std::pair<InstanceHandle, std::string>> status_writers_;  // liveliness handle -> service
  std::map<std::string, Clock::time_point> silence_suspects_;           // lease lapsed -> when to confirm it
  std::vector<std::pair<bus::ServiceStatus, SampleMeta>> undiscovered_;
};

}  // namespace fcs::service
