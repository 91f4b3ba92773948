#include "fcs/dds/topics.hpp"

namespace fcs::dds::profile {

const char* loop_writer(std::string_view topic_name, Mode mode) {
  return bus::topic_info(topic_name).writer_profile(mode);
}
const char* loop_reader(std::string_view topic_name, Mode mode) {
  return bus::topic_info(topic_name).reader_profile(mode);
}
const char* loop_writer(Mode mode) { return loop_writer(topic::kAircraftState, mode); }
const char* loop_reader(Mode mode) { return loop_reader(topic::kAircraftState, mode); }

const char* recorder_reader(std::string_view topic_name) {
  // fcs/event and the parameter requests and acknowledgements: the event profiles' history.
  if (std::string_view(bus::topic_info(topic_name).writer_lockstep) == kEventWriter) return "fcs_recorder_event_reader";
  if (bus::topic_info(topic_name).keyed) return "fcs_recorder_keyed_reader";
  return topic_name == topic::kVirtualCommand ? "fcs_recorder_command_reader" : "fcs_recorder_loop_reader";
}

const char* replay_writer(std::string_view topic_name, Mode mode) {
  // fcs/event: the live profile, whose 256 samples of history hold a run's events.
  if (!bus::topic_info(topic_name).loop) return loop_writer(topic_name, mode);
  const bool lockstep = mode == Mode::kLockstep;
  if (topic_name == topic::kVirtualCommand)
    return lockstep ? "fcs_replay_command_writer_lockstep" : "fcs_replay_command_writer_realtime";
  return lockstep ? "fcs_replay_loop_writer_lockstep" : "fcs_replay_loop_writer_realtime";
}

}  // namespace fcs::dds::profile
