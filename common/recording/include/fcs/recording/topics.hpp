// What fcs-record, fcs-replay and fcs-export know about the FCS bus (SPEC §2): every topic, its
// IDL type, its durability, and the IDL text recorded as each channel's schema.
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include "fcs/config/services.hpp"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace fcs::recording {

// A bus-table topic (fcs/node/bus_table.hpp) as the recording tools use it.
struct TopicInfo {
  std::string name;       // "fcs/aircraft_state"
  std::string type_name;  // "fcs::msg::AircraftState" (the IDL's fully qualified name, also the MCAP schema name)
  bool transient_local;   // the topics that are not loop topics: keyed state topics and fcs/event
  bool keyed;
  // The PubSubType fastddsgen generated for the type.
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> make_type() const;
};

// The FCS topics, in the bus table's order.
const std::vector<TopicInfo>& topics();
// nullptr for a topic that is not an FCS topic.
const TopicInfo* find_topic(std::string_view name);
// Comma-separated topic list -> infos; throws std::invalid_argument naming an unknown topic.
std::vector<const TopicInfo*> parse_topic_list(const std::string& list);

// For a participant that reads every loop topic at once (fcs-record, fcs-bridge): UDP receive
// buffers of up to 4 MiB (what net.core.rmem_max allows), so that a moment without CPU does not
// overflow the kernel's default ~200 kB and drop datagrams that the writers' short keep-last
// histories can no longer repair.
void enlarge_receive_buffers(eprosima::fastdds::dds::DomainParticipantQos& qos);

// What a recording tool needs before it joins the bus, as the services do it: the services config,
// its QoS profiles loaded, and the domain (a negative `domain` becomes default_domain_id).
// `qos_source` (optional) gets the QoS profile file in use (FASTRTPS_DEFAULT_PROFILES_FILE's, or
// the config's). Throws config::ConfigError / std::runtime_error naming the file.
config::ServicesConfig join_bus_config(const std::string& services_config_path, int& domain,
                                       std::string* qos_source = nullptr);

}  // namespace fcs::recording
