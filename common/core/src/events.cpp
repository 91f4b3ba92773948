#include "fcs/events.hpp"

namespace fcs {

const char* event_name(EventId id) {
  static constexpr const char* kNames[kEventIds] = {
      "fault_detected",  "fault_reclassified", "fault_recovered",  "failsafe_entered",
      "failsafe_exited", "standby_takeover",   "command_rejected", "allocator_switched",
      "watch_fired",     "watch_cleared",      "watch_stale",      "input_lost",
      "input_returned",  "peer_lost",          "peer_returned",    "parameter_changed"};
  return kNames[static_cast<int>(id)];
}

namespace {
constexpr const char* kSeverityNames[kSeverities] = {"info", "warning", "error", "critical"};
}  // namespace

const char* severity_name(Severity s) { return kSeverityNames[static_cast<int>(s)]; }

std::optional<Severity> severity_from_name(const std::string& name) {
  for (int i = 0; i < kSeverities; ++i)
    if (name == kSeverityNames[i]) return static_cast<Severity>(i);
  return std::nullopt;
}

}  // namespace fcs
