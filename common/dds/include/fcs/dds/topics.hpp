// The bus as the services see it: the names and the per-topic QoS profiles of the bus table
// (fcs/node/bus_table.hpp), and the profiles of the keyed and status topics.
#pragma once

#include "fcs/bus/bus_table.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace fcs::dds {

using bus::Mode;
using bus::mode_name;
namespace topic = bus::topic;
namespace name = bus::name;
using bus::kServiceNames;

namespace profile {
using bus::profile::kEventReader;
using bus::profile::kEventWriter;
using bus::profile::kParameterValueReader;
using bus::profile::kParameterValueWriter;
using bus::profile::kParticipant;
using bus::profile::kStatusReader;
using bus::profile::kStatusWriter;
using bus::profile::kSurfaceKeyedReader;
using bus::profile::kSurfaceKeyedWriter;
// The profiles a topic's writers and readers take in `mode` (the bus table's).
const char* loop_writer(std::string_view topic_name, Mode mode);
const char* loop_reader(std::string_view topic_name, Mode mode);
// The plain loop profiles (every loop topic but fcs/virtual_command, which has EXCLUSIVE ownership).
const char* loop_writer(Mode mode);
const char* loop_reader(Mode mode);
// fcs-record's readers (fcs-replay's comparison readers too): every sample kept, no deadline.
const char* recorder_reader(std::string_view topic_name);
// fcs-replay's writers: of a loop topic, the live profile of `mode` with keep-all history; of
// another unkeyed topic (fcs/event), the live profile.
const char* replay_writer(std::string_view topic_name, Mode mode);
}  // namespace profile

using bus::topic_readers;
// The service that publishes a loop topic (for stall and gap messages).
inline std::string_view loop_topic_producer(std::string_view topic_name) { return bus::topic_producer(topic_name); }

}  // namespace fcs::dds
