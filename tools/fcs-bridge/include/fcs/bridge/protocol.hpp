// The Foxglove WebSocket protocol (v1, docs/BRIDGE.md) as fcs-bridge speaks it: the subprotocols it
// accepts, and the server's JSON and binary messages. Binary integers are little-endian.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace fcs::bridge {

// Both names of protocol v1: the Foxglove SDK's and the original ws-protocol's.
inline constexpr std::string_view kSubprotocolSdk = "foxglove.sdk.v1";
inline constexpr std::string_view kSubprotocolWebsocket = "foxglove.websocket.v1";
// The first of the client's offers (its order of preference) that is one of ours; "" when none is.
std::string choose_subprotocol(const std::vector<std::string>& offered);

namespace opcode {
inline constexpr std::uint8_t kMessageData = 0x01;         // server -> client
inline constexpr std::uint8_t kTime = 0x02;                // server -> client
inline constexpr std::uint8_t kClientMessageData = 0x01;   // client -> server
inline constexpr std::uint8_t kServiceCallRequest = 0x02;  // client -> server (not offered here)
}  // namespace opcode

enum class StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };

struct ServerInfo {
  std::string name;
  std::vector<std::string> capabilities;         // "time", "clientPublish"
  std::vector<std::string> supported_encodings;  // of client publishing: "json"
  std::map<std::string, std::string> metadata;
  std::string session_id;
};

struct ChannelInfo {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding;         // "cdr"
  std::string schema_name;      // "fcs::msg::AircraftState"
  std::string schema_encoding;  // "omgidl"
  std::string_view schema;      // the IDL text
};

std::string server_info_json(const ServerInfo& info);
std::string advertise_json(const std::vector<ChannelInfo>& channels);
// id: a status with the same id replaces the previous one in Foxglove ("" for none).
std::string status_json(StatusLevel level, std::string_view message, std::string_view id = "");

// Message Data: opcode, subscription id (u32), log time (u64 ns), payload.
std::string message_data_frame(std::uint32_t subscription_id, std::uint64_t time_ns, const std::uint8_t* payload,
                               std::size_t size);
// Time: opcode, timestamp (u64 ns).
std::string time_frame(std::uint64_t time_ns);

}  // namespace fcs::bridge
