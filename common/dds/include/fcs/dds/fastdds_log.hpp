// Fast DDS's own log (an XML file it cannot parse, an endpoint access control refused, a port in
// use) as lines of ours: through spdlog on stderr, "Fast DDS <category>: <message>" at the entry's
// level, instead of Fast DDS's coloured consumer writing beside our messages.
#pragma once

#include <string>

namespace fcs::dds {

// Fast DDS's log goes to spdlog's default logger (a service's own stderr logger): call once that
// logger is set. Idempotent; the last call decides where the lines go.
void route_fastdds_log_to_default_logger();

// Fast DDS's log goes to a stderr logger whose lines start with "<program>: " (a tool's name).
// load_qos_profiles and create_participant route it this way, named after the executable, unless
// a route was chosen before.
void route_fastdds_log(const std::string& program);
void route_fastdds_log_if_unrouted();

// Waits until every entry Fast DDS logged so far has been written (its log has a thread of its own):
// before a message of ours that follows from it, and before exiting.
void flush_fastdds_log();

}  // namespace fcs::dds
