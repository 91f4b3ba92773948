// The bus of SPEC §2 as one table: every fcs topic with its IDL type, its producer, the services that
// consume it in each mode and the QoS profile (config/qos/fcs_profiles.xml) its writers and readers
// take in each mode. The services, fcs-record, fcs-replay, fcs-monitor, fcs-fault, the test probes and
// the README's topic table all read it; nothing else restates the bus.
#pragma once

#include "fcs/bus/verdict.hpp"

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fcs::bus {

enum class Mode { kLockstep, kRealtime };
std::string_view mode_name(Mode mode);

namespace topic {
inline constexpr const char* kAircraftState = "fcs/aircraft_state";
inline constexpr const char* kReference = "fcs/reference";
inline constexpr const char* kVirtualCommand = "fcs/virtual_command";
inline constexpr const char* kSurfaceCommand = "fcs/surface_command";
inline constexpr const char* kSurfaceState = "fcs/surface_state";
inline constexpr const char* kSurfaceDiagnosis = "fcs/surface_diagnosis";
inline constexpr const char* kSurfaceHealth = "fcs/surface_health";
inline constexpr const char* kFaultCommand = "fcs/fault_command";
inline constexpr const char* kServiceStatus = "fcs/service_status";
inline constexpr const char* kEvent = "fcs/event";
inline constexpr const char* kParameterRequest = "fcs/parameter_request";
inline constexpr const char* kParameterAck = "fcs/parameter_ack";
inline constexpr const char* kParameterValue = "fcs/parameter_value";
}  // namespace topic

// Service names: the keys of fcs/service_status and the process names (fcs-<name with '-'>).
namespace name {
inline constexpr std::string_view kPlant = "plant";
inline constexpr std::string_view kGuidance = "guidance";
inline constexpr std::string_view kController = "controller";
inline constexpr std::string_view kAllocator = "allocator";
inline constexpr std::string_view kActuatorBank = "actuator_bank";
// Fault detection from measurements (fcs-fdir): in the run when its scenario names an fdir preset.
inline constexpr std::string_view kFdir = "fdir";
// The hot-standby controller (fcs-controller --standby): a second controller in shadow on the same
// inputs, not one of the five.
inline constexpr std::string_view kControllerStandby = "controller_standby";
// fcs-record's participant (it publishes no status), awaited by --await-recorder.
inline constexpr std::string_view kRecorder = "fcs-record";
// fcs-fault's participant: the operator's tool, the producer of fcs/fault_command.
inline constexpr std::string_view kOperator = "fcs-fault";
// fcs-param's participant: the operator's tool for run-time parameters, the producer of fcs/parameter_request.
inline constexpr std::string_view kParameterTool = "fcs-param";
// The producer of fcs/parameter_ack and fcs/parameter_value: each service that reads fcs/parameter_request.
inline constexpr std::string_view kTunableServices = "every service that reads parameter requests";
}  // namespace name
inline constexpr std::array<std::string_view, 5> kServiceNames = {name::kPlant, name::kGuidance, name::kController,
                                                                  name::kAllocator, name::kActuatorBank};

// Every service a run can have: the five, and fdir (instances "<name>_<role>" included).
inline constexpr std::array<std::string_view, 6> kAllServiceNames = {
    name::kPlant, name::kGuidance, name::kController, name::kAllocator, name::kActuatorBank, name::kFdir};

// QoS profile names (config/qos/fcs_profiles.xml) of the participant and of the topics that are
// not loop topics; the loop topics' are their rows'.
namespace profile {
inline constexpr const char* kParticipant = "fcs_participant";
inline constexpr const char* kSurfaceKeyedWriter = "fcs_surface_keyed_writer";
inline constexpr const char* kSurfaceKeyedReader = "fcs_surface_keyed_reader";
inline constexpr const char* kStatusWriter = "fcs_status_writer";
inline constexpr const char* kStatusReader = "fcs_status_reader";
inline constexpr const char* kEventWriter = "fcs_event_writer";
inline constexpr const char* kEventReader = "fcs_event_reader";
inline constexpr const char* kParameterValueWriter = "fcs_parameter_value_writer";
inline constexpr const char* kParameterValueReader = "fcs_parameter_value_reader";
}  // namespace profile

// When a consumer reads a topic: always, or only in runs of a shape (RunShape).
enum class When {
  kAlways,
  kFdir,                      // the run has fdir (its scenario names an fdir preset)
  kFdirWatchesAircraftState,  // and fdir's watch table reads fcs/aircraft_state
  kDetectedReconfiguration,   // the allocator reconfigures from the FDIR's diagnosis
  kTruthReconfiguration,      // the allocator reconfigures from the health the bank reports
};
struct Consumer {
  Consumer(std::string_view s, When w = When::kAlways) : service(s), when(w) {}  // NOLINT: a bare name reads always
  std::string_view service;
  When when;
};
// "with fdir", ...: how docs say a condition ("" for kAlways).
const char* when_text(When w);

struct TopicInfo {
  const char* name;
  const char* type;  // IDL type name
  bool loop;         // one sample per step, step-gated
  bool keyed;        // keyed by surface or service
  std::string_view producer;
  std::vector<Consumer> consumers_lockstep;
  std::vector<Consumer> consumers_realtime;
  // QoS profile names per mode: writer lockstep, writer realtime, reader lockstep, reader realtime.
  const char* writer_lockstep;
  const char* writer_realtime;
  const char* reader_lockstep;
  const char* reader_realtime;
  const char* meaning;

  const char* writer_profile(Mode m) const { return m == Mode::kLockstep ? writer_lockstep : writer_realtime; }
  const char* reader_profile(Mode m) const { return m == Mode::kLockstep ? reader_lockstep : reader_realtime; }
  const std::vector<Consumer>& consumers(Mode m) const {
    return m == Mode::kLockstep ? consumers_lockstep : consumers_realtime;
  }
  // `service` reads this topic in some mode and run (the security grants).
  bool ever_consumed_by(std::string_view service) const;
};

// Every fcs topic, loop topics in chain order first.
const std::vector<TopicInfo>& bus_table();
// The row of a topic; throws std::invalid_argument for a name not in the table.
const TopicInfo& topic_info(std::string_view topic_name);
// Which optional readers a run has (fcs/node/loop_node.hpp run_shape: from the scenario).
struct RunShape {
  bool standby_controller = false;         // controller_standby reads aircraft_state and reference too
  bool fdir = false;                       // fdir reads surface_state
  bool fdir_reads_aircraft_state = false;  // and aircraft_state, when a watch of its table does
  bool detected_reconfiguration = false;   // the allocator reads surface_diagnosis
  bool truth_reconfiguration = false;      // the allocator reads surface_state in lockstep too
};
// Whether a consumer's condition holds in a run of `shape`.
bool holds(When when, const RunShape& shape);
// The services that read a topic in `mode` in a run of `shape` (a loop topic's writer waits for all
// of them before READY). With a hot standby, controller_standby reads aircraft_state, reference and
// parameter_request too.
std::vector<std::string> topic_readers(std::string_view topic_name, Mode mode, const RunShape& shape = {});
// The service that publishes a topic.
std::string_view topic_producer(std::string_view topic_name);
// Whether `service` (or an instance of it, "<name>_<role>") writes the topic: its producer, or one of
// the group its producer names (kTunableServices: the readers of fcs/parameter_request in either mode).
bool produced_by(const TopicInfo& t, std::string_view service);
// The tools that speak for the operator (fcs-fault, fcs-param): their topics are the operator's grant.
bool operator_tool(std::string_view participant);
// "<name>" or an instance of it "<name>_<role>" (a hot-standby controller).
bool is_instance_of(std::string_view participant, std::string_view service);
// Who may write a topic that one service produces (SPEC §2, §9): that service or an instance of it;
// a sample from a participant of any other name -- a second publisher on the topic -- is rejected
// (kUnexpectedWriter), however plausible its values. `participant`: "" if not discovered.
std::optional<Verdict> check_writer(std::string_view topic_name, const std::string& participant);
// The bus table as a Markdown table (README, docs).
std::string bus_table_markdown();

}  // namespace fcs::bus
