// What the bridge reads out of a raw CDR sample (the bytes it forwards unchanged) and how it
// writes one: the sim time a message is stamped with, the instance key of the keyed state topics,
// the acknowledgements it reports to clients, and the fault commands and parameter requests it publishes.
#pragma once

#include "fcs/bus/types.hpp"
#include "fcs/idl/fcs.h"
#include "fcs/recording/topics.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace fcs::bridge {

// The sim time of a loop-topic sample (every loop type begins with step, sim_time_s) or of a
// surface_health sample, in ns; none for the other topics (fcs/event begins with its serial, not a
// step) and for bytes that do not decode.
std::optional<std::uint64_t> sample_sim_time_ns(const recording::TopicInfo& topic, const std::uint8_t* bytes,
                                                std::size_t size);

// The instance key of a keyed topic's sample: the surface (surface_health, fault_command) or the
// service (service_status); "" for loop topics and for bytes that do not decode.
std::string sample_key(const recording::TopicInfo& topic, const std::uint8_t* bytes, std::size_t size);

std::optional<msg::SurfaceHealth> decode_surface_health(const std::uint8_t* bytes, std::size_t size);
std::optional<msg::ServiceStatus> decode_service_status(const std::uint8_t* bytes, std::size_t size);
std::optional<bus::ParameterAck> decode_parameter_ack(const std::uint8_t* bytes, std::size_t size);

// A fault command or a parameter request as CDR bytes (encapsulation header + body), as the raw
// writer publishes it.
std::vector<std::uint8_t> encode_fault_command(const bus::FaultCommand& command);
std::vector<std::uint8_t> encode_parameter_request(const bus::ParameterRequest& request);

}  // namespace fcs::bridge
