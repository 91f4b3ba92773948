#include "fcs/node/bus_table.hpp"

#include <stdexcept>

namespace fcs::node {

namespace {

constexpr const char* kLoopWriterLockstep = "fcs_loop_writer_lockstep";
constexpr const char* kLoopWriterRealtime = "fcs_loop_writer_realtime";
constexpr const char* kLoopReaderLockstep = "fcs_loop_reader_lockstep";
constexpr const char* kLoopReaderRealtime = "fcs_loop_reader_realtime";
constexpr const char* kKeyedWriter = "fcs_surface_keyed_writer";
constexpr const char* kKeyedReader = "fcs_surface_keyed_reader";

// The loop topics, in chain order.
std::vector<TopicInfo> loop_topics() {
  using namespace name;
  return {
      {topic::kAircraftState,
       "fcs::msg::AircraftState",
       true,
       false,
       kPlant,
       // fdir: when its watch table reads aircraft_state
       {kGuidance, kController, kFdir},
       // realtime: the actuator_bank's fail-safe is clocked by the aircraft states
       {kGuidance, kController, kActuatorBank, kFdir},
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
      // The loop's one health channel: the allocator pairs step k's health with step k.
      {topic::kSurfaceState,
       "fcs::msg::SurfaceState",
       true,
       false,
       kActuatorBank,
       {kPlant, kAllocator, kFdir},
       {kPlant, kAllocator, kFdir},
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
       {kAllocator},
       {kAllocator},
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
      {topic::kSurfaceHealth,
       "fcs::msg::SurfaceHealth",
       false,
       true,
       kActuatorBank,
       {},
       {},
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
       "fcs_status_writer",
       "fcs_status_writer",
       "fcs_status_reader",
       "fcs_status_reader",
       "state, counters and loop statistics of each service"},
      {topic::kEvent,
       "fcs::msg::Event",
       false,
       false,
       "every service",
       {kPlant},
       {kPlant},
       "fcs_event_writer",
       "fcs_event_writer",
       "fcs_event_reader",
       "fcs_event_reader",
       "detections, recoveries, fail-safe, standby takeover, rejected commands"},
  };
}

std::vector<TopicInfo> make_table() {
  std::vector<TopicInfo> t = loop_topics();
  for (TopicInfo& s : state_topics()) t.push_back(std::move(s));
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

RunShape run_shape(const Scenario& scenario, bool standby_controller) {
  RunShape s;
  s.standby_controller = standby_controller;
  s.fdir = scenario.fdir.enabled();
  for (const FdirWatch& w : scenario.fdir.watches)
    s.fdir_reads_aircraft_state |= s.fdir && w.topic == topic::kAircraftState;
  s.detected_reconfiguration = scenario.allocator.reconfiguration == Reconfiguration::kDetected;
  return s;
}

std::vector<std::string> loop_topic_readers(std::string_view topic_name, Mode mode, const RunShape& shape) {
  const TopicInfo& t = topic_info(topic_name);
  std::vector<std::string> readers;
  for (std::string_view c : t.consumers(mode)) {
    if (c == name::kFdir && !shape.fdir) continue;
    if (c == name::kFdir && topic_name == topic::kAircraftState && !shape.fdir_reads_aircraft_state) continue;
    if (topic_name == topic::kSurfaceDiagnosis && !shape.detected_reconfiguration) continue;
    readers.emplace_back(c);
  }
  if (shape.standby_controller && (topic_name == topic::kAircraftState || topic_name == topic::kReference)) {
    readers.emplace_back(name::kControllerStandby);
  }
  return readers;
}

std::string_view topic_producer(std::string_view topic_name) { return topic_info(topic_name).producer; }

bool is_instance_of(std::string_view participant, std::string_view service) {
  return participant.compare(0, service.size(), service) == 0 &&
         (participant.size() == service.size() || participant[service.size()] == '_');
}

std::string bus_table_markdown() {
  const auto join = [](const std::vector<std::string_view>& v) {
    std::string s;
    for (std::string_view x : v) s += (s.empty() ? "" : ", ") + std::string(x);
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

}  // namespace fcs::node
