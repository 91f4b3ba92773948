#include "fcs/bridge/protocol.hpp"

#include <nlohmann/json.hpp>

namespace fcs::bridge {

using nlohmann::json;

std::string choose_subprotocol(const std::vector<std::string>& offered) {
  for (const auto& p : offered) {
    if (p == kSubprotocolSdk || p == kSubprotocolWebsocket) return p;
  }
  return "";
}

std::string server_info_json(const ServerInfo& info) {
  json j = {{"op", "serverInfo"},
            {"name", info.name},
            {"capabilities", info.capabilities},
            {"metadata", info.metadata},
            {"sessionId", info.session_id}};
  if (!info.supported_encodings.empty()) j["supportedEncodings"] = info.supported_encodings;
  return j.dump();
}

std::string advertise_json(const std::vector<ChannelInfo>& channels) {
  json list = json::array();
  for (const auto& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schemaEncoding", c.schema_encoding},
                    {"schema", std::string(c.schema)}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string status_json(StatusLevel level, std::string_view message, std::string_view id) {
  json j = {{"op", "status"}, {"level", static_cast<int>(level)}, {"message", std::string(message)}};
  if (!id.empty()) j["id"] = std::string(id);
  return j.dump();
}

namespace {
void put_u32(std::string& out, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out[at + static_cast<std::size_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xFF);
}
void put_u64(std::string& out, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out[at + static_cast<std::size_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xFF);
}
}  // namespace

std::string message_data_frame(std::uint32_t subscription_id, std::uint64_t time_ns, const std::uint8_t* payload,
                               std::size_t size) {
  std::string out(13 + size, '\0');
  out[0] = static_cast<char>(opcode::kMessageData);
  put_u32(out, 1, subscription_id);
  put_u64(out, 5, time_ns);
  if (size > 0) out.replace(13, size, reinterpret_cast<const char*>(payload), size);
  return out;
}

std::string time_frame(std::uint64_t time_ns) {
  std::string out(9, '\0');
  out[0] = static_cast<char>(opcode::kTime);
  put_u64(out, 1, time_ns);
  return out;
}

}  // namespace fcs::bridge
