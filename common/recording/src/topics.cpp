#include "fcs/recording/topics.hpp"

#include "fcs/dds/bus.hpp"
#include "fcs/dds/raw.hpp"
#include "fcs/dds/topics.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace fcs::recording {

std::unique_ptr<eprosima::fastdds::dds::TopicDataType> TopicInfo::make_type() const {
  return dds::generated_type(name);
}

const std::vector<TopicInfo>& topics() {
  static const std::vector<TopicInfo> all = [] {
    std::vector<TopicInfo> v;
    for (const bus::TopicInfo& t : bus::bus_table()) v.push_back({t.name, t.type, !t.loop, t.keyed});
    return v;
  }();
  return all;
}

const TopicInfo* find_topic(std::string_view name) {
  for (const auto& t : topics())
    if (t.name == name) return &t;
  return nullptr;
}

std::vector<const TopicInfo*> parse_topic_list(const std::string& list) {
  std::vector<const TopicInfo*> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t");
    const auto e = item.find_last_not_of(" \t");
    if (b == std::string::npos) continue;
    item = item.substr(b, e - b + 1);
    // "aircraft_state" is accepted for "fcs/aircraft_state".
    const TopicInfo* t = find_topic(item);
    if (t == nullptr) t = find_topic("fcs/" + item);
    if (t == nullptr) {
      std::string known;
      for (const auto& k : topics()) known += (known.empty() ? "" : ", ") + k.name;
      throw std::invalid_argument("unknown topic '" + item + "' (FCS topics: " + known + ")");
    }
    bool dup = false;
    for (const auto* o : out) dup |= o == t;
    if (!dup) out.push_back(t);
  }
  if (out.empty()) throw std::invalid_argument("empty topic list");
  return out;
}

void enlarge_receive_buffers(eprosima::fastdds::dds::DomainParticipantQos& qos) {
  std::uint32_t limit = 4U << 20;
  std::ifstream rmem("/proc/sys/net/core/rmem_max");
  std::uint64_t rmem_max = 0;
  if (rmem >> rmem_max && rmem_max > 0 && rmem_max < limit) limit = static_cast<std::uint32_t>(rmem_max);
  for (auto& d : qos.transport().user_transports) {
    auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(d);
    if (!udp || udp->receiveBufferSize >= limit) continue;
    auto bigger = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(*udp);
    bigger->receiveBufferSize = limit;
    d = bigger;
  }
}

config::ServicesConfig join_bus_config(const std::string& services_config_path, int& domain, std::string* qos_source) {
  config::ServicesConfig config = config::load_services_config(services_config_path);
  const std::string source = dds::load_qos_profiles(config.qos_profiles_file);
  if (qos_source != nullptr) *qos_source = source;
  if (domain < 0) domain = config.default_domain_id;
  return config;
}

}  // namespace fcs::recording
