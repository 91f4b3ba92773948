#include "fcs/bridge/samples.hpp"

#include "fcs/dds/raw.hpp"
#include "fcs/dds/topics.hpp"
#include "fcs/dds/types.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

namespace fcs::bridge {

namespace {

template <class PubSub, class T>
std::optional<T> decode_as(const std::uint8_t* bytes, std::size_t size) {
  static PubSub type;  // stateless; used on the websocket thread only
  T sample;
  if (!dds::decode(type, bytes, size, &sample)) return std::nullopt;
  return sample;
}

}  // namespace

std::optional<std::uint64_t> sample_sim_time_ns(const recording::TopicInfo& topic, const std::uint8_t* bytes,
                                                std::size_t size) {
  if (topic.name == dds::topic::kSurfaceHealth) {
    const auto h = decode_surface_health(bytes, size);
    if (!h || !std::isfinite(h->sim_time_s()) || h->sim_time_s() < 0.0) return std::nullopt;
    return static_cast<std::uint64_t>(std::llround(h->sim_time_s() * 1e9));
  }
  // Only the loop topics' types begin with step and sim_time_s (an event begins with its serial).
  if (topic.transient_local) return std::nullopt;
  // Plain CDR (encapsulation 0x0000 big-endian, 0x0001 little-endian), then the body: step (int64)
  // at offset 0 and sim_time_s (double) at 8, both 8-aligned from the body's start.
  constexpr std::size_t kHeader = 4;
  if (size < kHeader + 16 || bytes[0] != 0 || bytes[1] > 1) return std::nullopt;
  const bool little = bytes[1] == 1;
  std::uint64_t raw = 0;
  for (int i = 0; i < 8; ++i) {
    const std::uint64_t b = bytes[kHeader + 8 + static_cast<std::size_t>(i)];
    raw |= little ? b << (8 * i) : b << (8 * (7 - i));
  }
  double t = 0.0;
  std::memcpy(&t, &raw, sizeof t);
  if (!std::isfinite(t) || t < 0.0 || t > 1e9) return std::nullopt;
  return static_cast<std::uint64_t>(std::llround(t * 1e9));
}

std::string sample_key(const recording::TopicInfo& topic, const std::uint8_t* bytes, std::size_t size) {
  namespace t = dds::topic;
  if (topic.name == t::kSurfaceHealth) {
    const auto h = decode_surface_health(bytes, size);
    return h ? h->surface().to_string() : "";
  }
  if (topic.name == t::kFaultCommand) {
    const auto c = decode_as<msg::FaultCommandPubSubType, msg::FaultCommand>(bytes, size);
    return c ? c->surface().to_string() : "";
  }
  if (topic.name == t::kServiceStatus) {
    const auto s = decode_service_status(bytes, size);
    return s ? s->service().to_string() : "";
  }
  return "";
}

std::optional<msg::SurfaceHealth> decode_surface_health(const std::uint8_t* bytes, std::size_t size) {
  return decode_as<msg::SurfaceHealthPubSubType, msg::SurfaceHealth>(bytes, size);
}

std::optional<msg::ServiceStatus> decode_service_status(const std::uint8_t* bytes, std::size_t size) {
  return decode_as<msg::ServiceStatusPubSubType, msg::ServiceStatus>(bytes, size);
}

std::optional<bus::ParameterAck> decode_parameter_ack(const std::uint8_t* bytes, std::size_t size) {
  const auto m = decode_as<msg::ParameterAckPubSubType, msg::ParameterAck>(bytes, size);
  if (!m) return std::nullopt;
  bus::ParameterAck a;
  dds::from_dds(*m, a);
  return a;
}

namespace {

// A plain sample (fcs/bus/types.hpp) as its topic's CDR bytes; `what` names it in an error.
template <class Plain>
std::vector<std::uint8_t> encode(const Plain& sample, const std::string& what) {
  static typename dds::DdsType<Plain>::PubSub type;  // stateless; used on the websocket thread only
  typename dds::DdsType<Plain>::Msg m;
  dds::to_dds(sample, m);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  if (!type.serialize(&m, &payload)) throw std::runtime_error("cannot serialize " + what);
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

}  // namespace

std::vector<std::uint8_t> encode_fault_command(const bus::FaultCommand& command) {
  return encode(command, "the fault command for " + command.surface);
}

std::vector<std::uint8_t> encode_parameter_request(const bus::ParameterRequest& request) {
  return encode(request, "the parameter request for " + request.key);
}

}  // namespace fcs::bridge
