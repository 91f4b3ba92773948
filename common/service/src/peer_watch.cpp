#include "fcs/service/peer_watch.hpp"

#include "fcs/dds/topics.hpp"
#include "fcs/node/samples.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

namespace fcs::service {

PeerWatch::PeerWatch(std::string self, ParticipantOf participant_of, double silence_confirm_ms, Reject reject)
    : self_(std::move(self)),
      participant_of_(std::move(participant_of)),
      silence_confirm_ms_(silence_confirm_ms),
      reject_(std::move(reject)) {}

std::optional<bus::ServiceStatus> PeerWatch::on_sample(const bus::ServiceStatus& s, const SampleMeta& meta) {
  const std::string who = s.service;
  // A status keyed by a service name but written by a participant of another name (a rogue
  // announcing "plant FINISHED") is rejected, as is a status for no known service or in a state the
  // IDL does not define.
  if (std::none_of(bus::kAllServiceNames.begin(), bus::kAllServiceNames.end(),
                   [&](std::string_view n) { return bus::is_instance_of(who, n); })) {
    reject_(Verdict{Rejection::kOutOfRange, "status for unknown service '" + who + "'"});
    return std::nullopt;
  }
  const std::string writer = participant_of_(meta.publication_handle);
  // A transient-local status can arrive before its writer's participant is announced to us.
  constexpr std::size_t kMaxUndiscovered = 64;
  if (writer.empty() && undiscovered_.size() < kMaxUndiscovered) {
    undiscovered_.emplace_back(s, meta);
    return std::nullopt;
  }
  if (!bus::is_instance_of(writer, who)) {
    reject_(Verdict{Rejection::kUnexpectedWriter, "status of " + who + " written by participant '" + writer + "'"});
    return std::nullopt;
  }
  if (who == self_) return std::nullopt;  // our own status, back from our own writer
  silence_suspects_.erase(who);           // a sample: not silent
  silent_.erase(who);
  const bool known = std::any_of(status_writers_.begin(), status_writers_.end(),
                                 [&](const auto& p) { return p.first == meta.publication_handle; });
  if (!known) status_writers_.emplace_back(meta.publication_handle, who);
  const auto it = peers_.find(who);
  if (it == peers_.end() || it->second.state != s.state) {
    spdlog::info("{}: {} is {}{}{}", self_, who, node::state_name(node::state_of(s.state)),
                 s.detail.empty() ? "" : ": ", s.detail);
  }
  peers_[who] = s;
  return s;
}

std::vector<bus::ServiceStatus> PeerWatch::retry_undiscovered() {
  std::vector<std::pair<bus::ServiceStatus, SampleMeta>> pending;
  pending.swap(undiscovered_);
  std::vector<bus::ServiceStatus> vetted;
  for (const auto& [s, meta] : pending) {
    if (auto v = on_sample(s, meta)) vetted.push_back(*v);
  }
  return vetted;
}

void PeerWatch::on_liveliness(const InstanceHandle& handle, bool alive, Clock::time_point now) {
  for (const auto& [h, who] : status_writers_) {
    if (!(h == handle)) continue;
    if (alive) {
      if (silence_suspects_.erase(who) > 0)
        spdlog::info("{}: {} is alive again (service_status liveliness)", self_, who);
      return;
    }
    const auto it = peers_.find(who);
    if (it != peers_.end() && node::terminal(node::state_of(it->second.state))) return;
    if (silent_.count(who) > 0) return;  // already confirmed silent: the same silence
    // Confirmed only if it stays silent for silence_confirm_ms: a service that was itself frozen
    // (SIGSTOP) sees every peer's lease lapse at once when it resumes, before their samples come in.
    if (silence_suspects_.count(who) == 0) {
      spdlog::warn("{}: {} service_status liveliness lapsed; silent unless it is back within {:g} ms", self_, who,
                   silence_confirm_ms_);
    }
    silence_suspects_.emplace(who, node::after_ms(now, silence_confirm_ms_));
    return;
  }
}

std::vector<std::string> PeerWatch::confirm_silences(Clock::time_point now) {
  std::vector<std::string> silent;
  for (auto it = silence_suspects_.begin(); it != silence_suspects_.end();) {
    if (now < it->second) {
      ++it;
      continue;
    }
    spdlog::error("{}: {} went silent (service_status liveliness lost)", self_, it->first);
    silent.push_back(it->first);
    silent_.insert(it->first);
    it = silence_suspects_.erase(it);
  }
  return silent;
}

std::optional<Clock::time_point> PeerWatch::next_confirmation() const {
  std::optional<Clock::time_point> next;
  for (const auto& [who, at] : silence_suspects_) next = next ? std::min(*next, at) : at;
  return next;
}

}  // namespace fcs::service
