// The bus layout of SPEC §2 in one place: topic names, service names, QoS profile names (of
// config/qos/fcs_profiles.xml) and who reads what, which sets the startup match counts.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace fcs::service {

enum class Mode { kLockstep, kRealtime };
std::string_view mode_name(Mode mode);

namespace topic {
inline constexpr const char* kAircraftState = "fcs/aircraft_state";
inline constexpr const char* kReference = "fcs/reference";
inline constexpr const char* kVirtualCommand = "fcs/virtual_command";
inline constexpr const char* kSurfaceCommand = "fcs/surface_command";
inline constexpr const char* kSurfaceState = "fcs/surface_state";
inline constexpr const char* kSurfaceHealth = "fcs/surface_health";
inline constexpr const char* kFaultCommand = "fcs/fault_command";
inline constexpr const char* kServiceStatus = "fcs/service_status";
}  // namespace topic

// Service names: the keys of fcs/service_status and the process names (fcs-<name with '-'>).
namespace name {
inline constexpr std::string_view kPlant = "plant";
inline constexpr std::string_view kGuidance = "guidance";
inline constexpr std::string_view kController = "controller";
inline constexpr std::string_view kAllocator = "allocator";
inline constexpr std::string_view kActuatorBank = "actuator_bank";
// The hot-standby controller (fcs-controller --standby, deploy/launch.sh --standby-controller): a
// second controller in shadow on the same inputs, not one of the five.
inline constexpr std::string_view kControllerStandby = "controller_standby";
// The participant name of fcs-record (not a service: it publishes no status), awaited by --await-recorder.
inline constexpr std::string_view kRecorder = "fcs-record";
}  // namespace name
inline constexpr std::array<std::string_view, 5> kServiceNames = {name::kPlant, name::kGuidance, name::kController,
                                                                   name::kAllocator, name::kActuatorBank};

namespace profile {
inline constexpr const char* kParticipant = "fcs_participant";
inline constexpr const char* kSurfaceKeyedWriter = "fcs_surface_keyed_writer";
inline constexpr const char* kSurfaceKeyedReader = "fcs_surface_keyed_reader";
inline constexpr const char* kStatusWriter = "fcs_status_writer";
inline constexpr const char* kStatusReader = "fcs_status_reader";
// Loop topics: lockstep profiles carry no deadline, realtime ones do.
const char* loop_writer(Mode mode);
const char* loop_reader(Mode mode);
// The profile of one loop topic: fcs/virtual_command has its own (EXCLUSIVE ownership, so that a
// hot-standby controller's samples count only once the primary's deadline or liveliness lapses);
// the others use loop_writer/loop_reader(mode).
const char* loop_writer(std::string_view topic_name, Mode mode);
const char* loop_reader(std::string_view topic_name, Mode mode);
}  // namespace profile

// The services that read a loop topic in `mode`. Its writer waits for all of them before the service
// reports READY, so that no sample of step 0 is lost to a late match.
// With standby_controller (the run has a hot-standby controller), controller_standby reads
// aircraft_state and reference too: it must see every sample from step 0 to stay in step.
std::vector<std::string> loop_topic_readers(std::string_view topic_name, Mode mode, bool standby_controller = false);
// The service that publishes a loop topic (for stall messages).
std::string_view loop_topic_producer(std::string_view topic_name);

}  // namespace fcs::service
