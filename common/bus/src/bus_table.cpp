#include "fcs/bus/bus_table.hpp"

#include <stdexcept>

namespace fcs::bus {

std::string_view mode_name(Mode mode) { return mode == Mode::kLockstep ? "lockstep" : "realtime"; }

namespace {

constexpr const char* kLoopWriterLockstep = "fcs_loop_writer_lockstep";
constexpr const char* kLoopWriterRealtime = "fcs_loop_writer_realtime";
constexpr const char* kLoopReaderLockstep = "fcs_loop_reader_lockstep";
constexpr const char* kLoopReaderRealtime = "fcs_loop_reader_realtime";
constexpr const char* kKeyedWriter = profile::kSurfaceKeyedWriter;
constexpr const char* kKeyedReader = profile::kSurfaceKeyedReader;

// The loop topics, in chain order.
std::vector<TopicInfo> loop_topics() {
  using namespace name;
  return {
      {topic::kAircraftState,
       "fcs::msg::AircraftState",
       true,
       false,
       kPlant,
       {kGuidance, kController, {kFdir, When::kFdirWatchesAircraftState}},
       {kGuidance, kController, {kFdir, When::kFdirWatchesAircraftState}},
       kLoopWriterLockstep,
       kLoopWriterRealtime,
       kLoopReaderLockstep,
       kLoopReaderRealtime,
       "x_k: alpha, beta, p, q, r"},
      {topic::kReference,
       "fcs::msg::Reference",
       true,
       false,
       kGuidance,
       {kController},
       {kController},
       kLoopWriterLockstep,
       kLoopWriterRealtime,
       kLoopReaderLockstep,
       kLoopReaderRealtime,
       "r_k: alpha_ref, beta_ref, p_ref"},
      // EXCLUSIVE ownership: a hot standby's commands count only once the primary's deadline or liveliness lapses.
      {topic::kVirtualCommand,
       "fcs::msg::VirtualCommand",
       true,
       false,
       kController,
       {kAllocator},
       {kAllocator},
       "fcs_command_writer_lockstep",
       "fcs_command_writer_realtime",
       "fcs_command_reader_lockstep",
       "fcs_command_reader_realtime",
       "v_k and its terms, with r_k"},
      {topic::kSurfaceCommand,
       "fcs::msg::SurfaceCommand",
       true,
       false,
       kAllocator,
       {kActuatorBank},
       {kActuatorBank},
       kLoopWriterLockstep,
       kLoopWriterRealtime,
       kLoopReaderLockstep,
       kLoopReaderRealtime,
       "u_k, allocation error, saturation, with r_k, v_k"},
      // The loop's one health channel: the allocator pairs step k's health with step k. Lockstep: only
      // reconfiguring from the truth; realtime always (where the surfaces are: held command, rate box).
      {topic::kSurfaceState,
       "fcs::msg::SurfaceState",
       true,
       false,
       kActuatorBank,
       {kPlant, {kAllocator, When::kTruthReconfiguration}, {kFdir, When::kFdir}},
       {kPlant, kAllocator, {kFdir, When::kFdir}},
       kLoopWriterLockstep,
       kLoopWriterRealtime,
       kLoopReaderLockstep,
       kLoopReaderRealtime,
       "gamma_k, each surface's health, with r_k, v_k, u_k"},
      // Read by the allocator when it reconfigures from detection (reconfiguration: detected).
      {topic::kSurfaceDiagnosis,
       "fcs::msg::SurfaceDiagnosis",
       true,
       false,
       kFdir,
       {{kAllocator, When::kDetectedReconfiguration}},
       {{kAllocator, When::kDetectedReconfiguration}},
       kLoopWriterLockstep,
       kLoopWriterRealtime,
       kLoopReaderLockstep,
       kLoopReaderRealtime,
       "per surface: detected condition, estimates, confidence, detection step"},
  };
}

// The keyed state topics and the events.
std::vector<TopicInfo> state_topics() {
  using namespace name;
  return {
      // The plant reads it when the run has fdir: the faults injected during the run, for metrics.json `fdir`.
      {topic::kSurfaceHealth,
       "fcs::msg::SurfaceHealth",
       false,
       true,
       kActuatorBank,
       {{kPlant, When::kFdir}},
       {{kPlant, When::kFdir}},
       kKeyedWriter,
       kKeyedWriter,
       kKeyedReader,
       kKeyedReader,
       "per surface: fault, fail-safe, fault-command acknowledgement"},
      {topic::kFaultCommand,
       "fcs::msg::FaultCommand",
       false,
       true,
       kOperator,
       {kActuatorBank},
       {kActuatorBank},
       kKeyedWriter,
       kKeyedWriter,
       kKeyedReader,
       kKeyedReader,
       "a fault to inject or clear on one surface"},
      {topic::kServiceStatus,
       "fcs::msg::ServiceStatus",
       false,
       true,
       "every service",
       {},
       {},
       profile::kStatusWriter,
       profile::kStatusWriter,
       profile::kStatusReader,
       profile::kStatusReader,
       "state, counters and loop statistics of each service"},
      {topic::kEvent,
       "fcs::msg::Event",
       false,
       false,
       "every service",
       // The plant reads the FDIR's detections for metrics.json `fdir`.
       {{kPlant, When::kFdir}},
       {{kPlant, When::kFdir}},
       profile::kEventWriter,
       profile::kEventWriter,
       profile::kEventReader,
       profile::kEventReader,
       "detections, recoveries, fail-safe, standby takeover, rejected commands"},
  };
}

// Run-time parameters: requests from the operator's tool to every service that owns keys (the plant
// answers the keys nobody may tune), their acknowledgements, and the values in force per key.
std::vector<TopicInfo> parameter_topics() {
  using namespace name;
  const std::vector<Consumer> owners = {kPlant, kGuidance, kController, kAllocator, {kFdir, When::kFdir}};
  return {
      {topic::kParameterRequest, "fcs::msg::ParameterRequest", false, false, kParameterTool, owners, owners,
       "fcs_event_writer", "fcs_event_writer", "fcs_event_reader", "fcs_event_reader",
       "a new value for a run-time parameter, from a step on"},
      {topic::kParameterAck,
       "fcs::msg::ParameterAck",
       false,
       false,
       kTunableServices,
       {},
       {},
       "fcs_event_writer",
       "fcs_event_writer",
       "fcs_event_reader",
       "fcs_event_reader",
       "a parameter request scheduled, applied (with its step) or refused (with the reason)"},
      {topic::kParameterValue,
       "fcs::msg::ParameterValue",
       false,
       true,
       kTunableServices,
       {},
       {},
       profile::kParameterValueWriter,
       profile::kParameterValueWriter,
       profile::kParameterValueReader,
       profile::kParameterValueReader,
       "per run-time parameter: the value in force, since which step"},
  };
}

std::vector<TopicInfo> make_table() {
  std::vector<TopicInfo> t = loop_topics();
  for (TopicInfo& s : state_topics()) t.push_back(std::move(s));
  for (TopicInfo& s : parameter_topics()) t.push_back(std::move(s));
  return t;
}

}  // namespace

const std::vector<TopicInfo>& bus_table() {
  static const std::vector<TopicInfo> table = make_table();
  return table;
}

const TopicInfo& topic_info(std::string_view topic_name) {
  for (const TopicInfo& t : bus_table()) {
    if (topic_name == t.name) return t;
  }
  throw std::invalid_argument("unknown topic '" + std::string(topic_name) + "'");
}

const char* when_text(When w) {
  switch (w) {
    case When::kAlways:
      return "";
    case When::kFdir:
      return "with fdir";
    case When::kFdirWatchesAircraftState:
      return "when fdir's watches read it";
    case When::kDetectedReconfiguration:
      return "reconfiguration: detected";
    case When::kTruthReconfiguration:
      return "reconfiguration: truth";
  }
  return "";
}

bool holds(When when, const RunShape& shape) {
  switch (when) {
    case When::kAlways:
      return true;
    case When::kFdir:
      return shape.fdir;
    case When::kFdirWatchesAircraftState:
      return shape.fdir && shape.fdir_reads_aircraft_state;
    case When::kDetectedReconfiguration:
      return shape.detected_reconfiguration;
    case When::kTruthReconfiguration:
      return shape.truth_reconfiguration;
  }
  return false;
}

bool TopicInfo::ever_consumed_by(std::string_view service) const {
  for (const auto* list : {&consumers_lockstep, &consumers_realtime})
    for (const Consumer& c : *list)
      if (c.service == service) return true;
  return false;
}

std::vector<std::string> topic_readers(std::string_view topic_name, Mode mode, const RunShape& shape) {
  const TopicInfo& t = topic_info(topic_name);
  std::vector<std::string> readers;
  for (const Consumer& c : t.consumers(mode)) {
    if (holds(c.when, shape)) readers.emplace_back(c.service);
  }
  if (shape.standby_controller && (topic_name == topic::kAircraftState || topic_name == topic::kReference ||
                                   topic_name == topic::kParameterRequest)) {
    readers.emplace_back(name::kControllerStandby);
  }
  return readers;
}

std::string_view topic_producer(std::string_view topic_name) { return topic_info(topic_name).producer; }

bool produced_by(const TopicInfo& t, std::string_view service) {
  if (t.producer != name::kTunableServices) return is_instance_of(service, t.producer);
  for (const auto* list : {&topic_info(topic::kParameterRequest).consumers_lockstep,
                           &topic_info(topic::kParameterRequest).consumers_realtime})
    for (const Consumer& c : *list)
      if (is_instance_of(service, c.service)) return true;
  return false;
}

bool operator_tool(std::string_view participant) {
  return participant == name::kOperator || participant == name::kParameterTool;
}

bool is_instance_of(std::string_view participant, std::string_view service) {
  return participant.compare(0, service.size(), service) == 0 &&
         (participant.size() == service.size() || participant[service.size()] == '_');
}

std::optional<Verdict> check_writer(std::string_view topic_name, const std::string& participant) {
  const std::string_view producer = topic_producer(topic_name);
  if (is_instance_of(participant, producer)) return std::nullopt;
  return Verdict{Rejection::kUnexpectedWriter,
                 "written by participant '" + participant + "', not by the topic's producer " + std::string(producer)};
}

std::string bus_table_markdown() {
  const auto join = [](const std::vector<Consumer>& v) {
    std::string s;
    for (const Consumer& c : v) {
      s += (s.empty() ? "" : ", ") + std::string(c.service);
      if (c.when != When::kAlways) s += std::string(" (") + when_text(c.when) + ")";
    }
    return s.empty() ? std::string("(observers)") : s;
  };
  std::string md =
      "| topic | type | producer | consumers (lockstep) | consumers (realtime) | writer QoS (lockstep / "
      "realtime) | reader QoS (lockstep / realtime) | carries |\n|---|---|---|---|---|---|---|---|\n";
  for (const TopicInfo& t : bus_table()) {
    md += "| `" + std::string(t.name) + "` | `" + t.type + "` | " + std::string(t.producer) + " | " +
          join(t.consumers_lockstep) + " | " + join(t.consumers_realtime) + " | `" + t.writer_lockstep + "` / `" +
          t.writer_realtime + "` | `" + t.reader_lockstep + "` / `" + t.reader_realtime + "` | " + t.meaning + " |\n";
  }
  return md;
}

}  // namespace fcs::bus
