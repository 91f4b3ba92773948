// The other services as fcs/service_status tells them: which statuses to believe (only a service
// speaks for itself, SPEC §9), and which services went silent (their status liveliness lapsed and
// did not come back within silence_confirm_ms).
#pragma once

#include "fcs/bus/types.hpp"
#include "fcs/dds/bus.hpp"

#include <functional>
#include <map>
#include <optional>
#include <set>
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
  // The name of the participant a writer belongs to ("" while it is not discovered): the bus's.
  using ParticipantOf = std::function<std::string(const InstanceHandle&)>;
  PeerWatch(std::string self, ParticipantOf participant_of, double silence_confirm_ms, Reject reject);

  // A status sample: the status to act on, or none (rejected, our own, or its writer's participant
  // not discovered yet -- then it is held and handed back by retry_undiscovered()).
  std::optional<bus::ServiceStatus> on_sample(const bus::ServiceStatus& s, const SampleMeta& meta);
  // The held statuses whose writers are now discovered, vetted as on_sample does.
  std::vector<bus::ServiceStatus> retry_undiscovered();
  // A status writer's liveliness changed at `now`.
  void on_liveliness(const InstanceHandle& handle, bool alive, Clock::time_point now);
  // The services whose silence is confirmed at `now`: each once, until a status of it comes again.
  std::vector<std::string> confirm_silences(Clock::time_point now);
  // When the next silence would be confirmed (none: no suspect).
  std::optional<Clock::time_point> next_confirmation() const;
  const std::map<std::string, bus::ServiceStatus>& peers() const { return peers_; }

 private:
  std::string self_;
  ParticipantOf participant_of_;
  double silence_confirm_ms_;
  Reject reject_;
  std::map<std::string, bus::ServiceStatus> peers_;
  std::vector<std::pair<InstanceHandle, std::string>> status_writers_;  // liveliness handle -> service
  std::map<std::string, Clock::time_point> silence_suspects_;           // lease lapsed -> when to confirm it
  std::set<std::string> silent_;                                        // confirmed, and no status since
  std::vector<std::pair<bus::ServiceStatus, SampleMeta>> undiscovered_;
};

}  // namespace fcs::service
