#include "fcs/service/topics.hpp"

namespace fcs::service {

std::string_view mode_name(Mode mode) { return mode == Mode::kLockstep ? "lockstep" : "realtime"; }

namespace profile {
const char* loop_writer(Mode mode) {
  return mode == Mode::kLockstep ? "fcs_loop_writer_lockstep" : "fcs_loop_writer_realtime";
}
const char* loop_reader(Mode mode) {
  return mode == Mode::kLockstep ? "fcs_loop_reader_lockstep" : "fcs_loop_reader_realtime";
}
const char* loop_writer(std::string_view topic_name, Mode mode) {
  if (topic_name != topic::kVirtualCommand) return loop_writer(mode);
  return mode == Mode::kLockstep ? "fcs_command_writer_lockstep" : "fcs_command_writer_realtime";
}
const char* loop_reader(std::string_view topic_name, Mode mode) {
  if (topic_name != topic::kVirtualCommand) return loop_reader(mode);
  return mode == Mode::kLockstep ? "fcs_command_reader_lockstep" : "fcs_command_reader_realtime";
}
}  // namespace profile

std::vector<std::string> loop_topic_readers(std::string_view t, Mode mode, bool standby_controller) {
  const auto names = [](std::initializer_list<std::string_view> l) {
    return std::vector<std::string>(l.begin(), l.end());
  };
  if (standby_controller && (t == topic::kAircraftState || t == topic::kReference)) {
    std::vector<std::string> readers = loop_topic_readers(t, mode, false);
    readers.emplace_back(name::kControllerStandby);
    return readers;
  }
  // aircraft_state: in realtime the actuator_bank reads it too (the fail-safe's clock).
  if (t == topic::kAircraftState) {
    return mode == Mode::kRealtime ? names({name::kGuidance, name::kController, name::kActuatorBank})
                                   : names({name::kGuidance, name::kController});
  }
  // The plant traces r, v and u from fcs/surface_state's lineage, not from these topics: one reader
  // each, one datagram per step each.
  if (t == topic::kReference) return names({name::kController});
  if (t == topic::kVirtualCommand) return names({name::kAllocator});
  if (t == topic::kSurfaceCommand) return names({name::kActuatorBank});
  // The allocator reads it for the surfaces' health (fault reconfiguration, SPEC §5).
  if (t == topic::kSurfaceState) return names({name::kPlant, name::kAllocator});
  return {};
}

std::string_view loop_topic_producer(std::string_view t) {
  if (t == topic::kAircraftState) return name::kPlant;
  if (t == topic::kReference) return name::kGuidance;
  if (t == topic::kVirtualCommand) return name::kController;
  if (t == topic::kSurfaceCommand) return name::kAllocator;
  if (t == topic::kSurfaceState) return name::kActuatorBank;
  return "?";
}

}  // namespace fcs::service
