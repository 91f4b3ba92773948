// What can happen to a run, as fcs/event names it: the event ids and their severities. The core's
// FDIR watch tables raise them; the nodes publish them (fcs/node/node.hpp EventRecord).
#pragma once

#include <optional>
#include <string>

namespace fcs {

// The names are the dictionary's event ids (idl/fcs.idl EventId, in the same order: a test holds them equal).
enum class EventId {
  kFaultDetected,      // fdir: a surface's residual persisted; the condition is isolated
  kFaultReclassified,  // fdir: a detected surface now shows another condition
  kFaultRecovered,     // fdir: the surface matches its healthy model again
  kFailsafeEntered,    // actuator_bank: surface commands stopped; holding, then slewing to fail-safe
  kFailsafeExited,     // actuator_bank: surface commands resumed
  kStandbyTakeover,    // controller_standby: the primary went silent; the standby's commands count
  kCommandRejected,    // actuator_bank: a fault command was refused
  kAllocatorSwitched,  // allocator: the FDIR's response switched the allocator preset
  kWatchFired,         // fdir: a watch of the table failed for its persistence; its action ran
  kWatchCleared,       // fdir: a watch that fired passes again
  kWatchStale,         // fdir: a watch's topic has no sample within its stale age
  kInputLost,          // any loop service (realtime): an input topic missed its deadline (condition: the topic)
  kInputReturned,      // any loop service (realtime): samples of that input came back
  kPeerLost,           // any service: a peer's service_status liveliness lapsed for good (condition: the peer)
  kPeerReturned,       // any service: a peer that went silent publishes its status again
  kParameterChanged,   // a tunable service: a run-time parameter took a new value at a step boundary
};
inline constexpr int kEventIds = 16;
const char* event_name(EventId id);  // "fault_detected", ...
enum class Severity { kInfo, kWarning, kError, kCritical };
inline constexpr int kSeverities = 4;
const char* severity_name(Severity s);  // "info", "warning", "error", "critical"
std::optional<Severity> severity_from_name(const std::string& name);

}  // namespace fcs
