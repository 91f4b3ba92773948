#include "fcs/bridge/core.hpp"

#include "fcs/bridge/fault_json.hpp"
#include "fcs/bridge/parameter_json.hpp"
#include "fcs/bridge/samples.hpp"
#include "fcs/dds/topics.hpp"
#include "fcs/fault_args.hpp"
#include "fcs/idl_text.hpp"
#include "fcs/node/parameters.hpp"
#include "fcs/node/samples.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace fcs::bridge {

using nlohmann::json;

namespace {

constexpr const char* kDropStatusId = "fcs-bridge.dropped";
constexpr const char* kBusDropStatusId = "fcs-bridge.bus-dropped";
constexpr const char* kRunStatusId = "fcs-bridge.run";
constexpr const char* kStallStatusId = "fcs-bridge.stall";
constexpr const char* kMissingStatusId = "fcs-bridge.bus-missing";
// A sim time this far behind the newest one is a new run (or a replay started over), not a late sample.
constexpr std::uint64_t kRestartBackstepNs = 1'000'000'000;

Clock::duration period(double ms) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(ms));
}

// Reads an unsigned 32-bit id out of a JSON field, or nothing when it is not one.
std::optional<std::uint32_t> id_field(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j.at(key).is_number_unsigned()) return std::nullopt;
  const auto v = j.at(key).get<std::uint64_t>();
  if (v > 0xFFFFFFFFull) return std::nullopt;
  return static_cast<std::uint32_t>(v);
}

std::uint32_t read_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

}  // namespace

BridgeCore::BridgeCore(CoreOptions options) : options_(std::move(options)) {
  if (!options_.command_ids) options_.command_ids = tools::new_command_id;
  const auto& topics = recording::topics();
  for (std::size_t i = 0; i < topics.size(); ++i) {
    channels_.push_back(ChannelInfo{static_cast<std::uint32_t>(i + 1), topics[i].name, "cdr", topics[i].type_name,
                                    "omgidl", idl::fcs_idl_text()});
  }
  ServerInfo info;
  info.name = "fcs-bridge";
  info.capabilities = {"time"};
  if (options_.allow_fault_commands || options_.allow_parameter_changes) {
    info.capabilities.push_back("clientPublish");
    info.supported_encodings = {"json"};
  }
  info.metadata = dashboard_metadata(options_.config.dashboard);
  info.metadata["fcs.fault_commands"] = options_.allow_fault_commands ? "allowed" : "off";
  info.metadata["fcs.parameter_changes"] = options_.allow_parameter_changes ? "allowed" : "off";
  for (const auto& [k, v] : options_.metadata) info.metadata[k] = v;
  info.session_id = std::to_string(std::chrono::system_clock::now().time_since_epoch().count());
  server_info_ = server_info_json(info);
  advertise_ = advertise_json(channels_);
}

ClientId BridgeCore::connect(std::string peer, Clock::time_point now) {
  const ClientId id = next_client_++;
  Client& c = clients_.emplace(id, Client(std::move(peer), options_.config)).first->second;
  c.last_drop_report = now;
  c.last_time_frame = now;
  c.bus_drops_reported = bus_dropped_;
  queue(c, Frame{false, server_info_}, true);
  queue(c, Frame{false, advertise_}, true);
  if (sim_time_ns_) {
    queue(c, Frame{true, time_frame(*sim_time_ns_)}, false);
    c.time_sent = sim_time_ns_;
  }
  return id;
}

void BridgeCore::disconnect(ClientId id) {
  clients_.erase(id);
  for (Pending* pending : {&pending_acks_, &pending_requests_}) {
    for (auto it = pending->begin(); it != pending->end();) {
      it = it->second.client == id ? pending->erase(it) : std::next(it);
    }
  }
}

void BridgeCore::set_subprotocol(ClientId id, std::string subprotocol) {
  const auto it = clients_.find(id);
  if (it != clients_.end()) it->second.subprotocol = std::move(subprotocol);
}

DropOldestQueue<Frame>* BridgeCore::outbox(ClientId id) {
  const auto it = clients_.find(id);
  return it == clients_.end() ? nullptr : &it->second.outbox;
}

std::vector<ClientId> BridgeCore::clients() const {
  std::vector<ClientId> ids;
  for (const auto& [id, c] : clients_) ids.push_back(id);
  return ids;
}

std::optional<BridgeCore::ClientStats> BridgeCore::stats(ClientId id) const {
  const auto it = clients_.find(id);
  if (it == clients_.end()) return std::nullopt;
  return ClientStats{it->second.peer, it->second.subprotocol, it->second.queued, it->second.outbox.dropped()};
}

void BridgeCore::queue(Client& c, Frame f, bool keep) {
  const std::size_t bytes = f.data.size();
  c.outbox.push(std::move(f), bytes, keep);
  ++c.queued;
}

void BridgeCore::status(Client& c, StatusLevel level, const std::string& message, std::string_view id) {
  queue(c, Frame{false, status_json(level, message, id)}, true);
}

void BridgeCore::on_text(ClientId id, std::string_view text) {
  const auto it = clients_.find(id);
  if (it == clients_.end()) return;
  Client& c = it->second;
  const json j = json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    status(c, StatusLevel::kError, "fcs-bridge: a text message must be a JSON object with an 'op'");
    return;
  }
  const std::string op = j.contains("op") && j.at("op").is_string() ? j.at("op").get<std::string>() : "";
  if (op == "subscribe") {
    subscribe(c, j);
  } else if (op == "unsubscribe") {
    unsubscribe(c, j);
  } else if (op == "advertise") {
    client_advertise(c, j);
  } else if (op == "unadvertise") {
    client_unadvertise(c, j);
  } else if (op.empty()) {
    status(c, StatusLevel::kError, "fcs-bridge: a text message without a string 'op'");
  } else {
    status(
        c, StatusLevel::kWarning,
        "fcs-bridge: operation '" + op + "' is not supported (capabilities: time" +
            std::string(options_.allow_fault_commands || options_.allow_parameter_changes ? ", clientPublish)" : ")"));
  }
}

void BridgeCore::subscribe(Client& c, const json& message) {
  if (!message.contains("subscriptions") || !message.at("subscriptions").is_array()) {
    status(c, StatusLevel::kError, "fcs-bridge: subscribe needs an array 'subscriptions'");
    return;
  }
  for (const auto& s : message.at("subscriptions")) {
    const auto sub = id_field(s, "id");
    const auto channel = id_field(s, "channelId");
    if (!sub || !channel) {
      status(c, StatusLevel::kError, "fcs-bridge: a subscription needs an unsigned 'id' and 'channelId': " + s.dump());
      continue;
    }
    if (*channel == 0 || *channel > channels_.size()) {
      status(c, StatusLevel::kError, "fcs-bridge: subscribe: there is no channel " + std::to_string(*channel));
      continue;
    }
    if (c.subscriptions.count(*sub)) {
      status(c, StatusLevel::kError, "fcs-bridge: subscribe: subscription id " + std::to_string(*sub) + " is in use");
      continue;
    }
    if (c.by_channel.count(*channel)) {
      status(c, StatusLevel::kError,
             "fcs-bridge: subscribe: channel " + std::to_string(*channel) + " is already subscribed (subscription " +
                 std::to_string(c.by_channel.at(*channel)) + ")");
      continue;
    }
    c.subscriptions[*sub] = *channel;
    c.by_channel[*channel] = *sub;
    // Late joiners: the latest sample of every key (every service's status, every surface's health) at once.
    const auto latest = latest_.find(*channel);
    if (latest == latest_.end()) continue;
    for (const auto& [key, l] : latest->second) {
      queue(c, Frame{true, message_data_frame(*sub, l.time_ns, l.bytes.data(), l.bytes.size())}, true);
    }
  }
}

void BridgeCore::unsubscribe(Client& c, const json& message) {
  if (!message.contains("subscriptionIds") || !message.at("subscriptionIds").is_array()) {
    status(c, StatusLevel::kError, "fcs-bridge: unsubscribe needs an array 'subscriptionIds'");
    return;
  }
  for (const auto& v : message.at("subscriptionIds")) {
    const auto it = v.is_number_unsigned() ? c.subscriptions.find(v.get<std::uint32_t>()) : c.subscriptions.end();
    if (it == c.subscriptions.end()) {
      status(c, StatusLevel::kWarning, "fcs-bridge: unsubscribe: no subscription " + v.dump());
      continue;
    }
    c.by_channel.erase(it->second);
    c.subscriptions.erase(it);
  }
}

std::string BridgeCore::publish_refusal(const std::string& topic) const {
  if (topic == dds::topic::kFaultCommand) {
    return options_.allow_fault_commands ? "" : "fault commands need fcs-bridge --allow-fault-commands";
  }
  if (topic == dds::topic::kParameterRequest) {
    return options_.allow_parameter_changes ? "" : "parameter requests need fcs-bridge --allow-parameter-changes";
  }
  return std::string("clients may publish only ") + dds::topic::kFaultCommand + " and " +
         dds::topic::kParameterRequest + ", not '" + topic + "'";
}

void BridgeCore::client_advertise(Client& c, const json& message) {
  if (!options_.allow_fault_commands && !options_.allow_parameter_changes) {
    status(c, StatusLevel::kError,
           "fcs-bridge: client publishing is off; fault commands need fcs-bridge --allow-fault-commands, parameter "
           "requests --allow-parameter-changes");
    return;
  }
  if (!message.contains("channels") || !message.at("channels").is_array()) {
    status(c, StatusLevel::kError, "fcs-bridge: advertise needs an array 'channels'");
    return;
  }
  for (const auto& ch : message.at("channels")) {
    const auto id = id_field(ch, "id");
    const std::string topic =
        ch.is_object() && ch.contains("topic") && ch.at("topic").is_string() ? ch.at("topic").get<std::string>() : "";
    const std::string encoding = ch.is_object() && ch.contains("encoding") && ch.at("encoding").is_string()
                                     ? ch.at("encoding").get<std::string>()
                                     : "";
    if (!id) {
      status(c, StatusLevel::kError, "fcs-bridge: a client channel needs an unsigned 'id': " + ch.dump());
    } else if (const std::string refusal = publish_refusal(topic); !refusal.empty()) {
      status(c, StatusLevel::kError, "fcs-bridge: " + refusal);
    } else if (encoding != "json") {
      status(c, StatusLevel::kError, "fcs-bridge: " + topic + " takes the encoding 'json', not '" + encoding + "'");
    } else {
      c.published[*id] = topic;
    }
  }
}

void BridgeCore::client_unadvertise(Client& c, const json& message) {
  if (!message.contains("channelIds") || !message.at("channelIds").is_array()) {
    status(c, StatusLevel::kError, "fcs-bridge: unadvertise needs an array 'channelIds'");
    return;
  }
  for (const auto& v : message.at("channelIds")) {
    if (v.is_number_unsigned()) c.published.erase(v.get<std::uint32_t>());
  }
}

void BridgeCore::on_binary(ClientId id, const std::uint8_t* data, std::size_t size) {
  const auto it = clients_.find(id);
  if (it == clients_.end()) return;
  Client& c = it->second;
  if (size == 0) {
    status(c, StatusLevel::kError, "fcs-bridge: an empty binary message");
    return;
  }
  if (data[0] != opcode::kClientMessageData) {
    status(c, StatusLevel::kError,
           "fcs-bridge: binary opcode " + std::to_string(data[0]) + " is not supported (only 1, client message data)");
    return;
  }
  if (!options_.allow_fault_commands && !options_.allow_parameter_changes) {
    status(c, StatusLevel::kError,
           "fcs-bridge: client message refused: client publishing is off (fcs-bridge --allow-fault-commands, "
           "--allow-parameter-changes)");
    return;
  }
  if (size < 5) {
    status(c, StatusLevel::kError, "fcs-bridge: a client message needs a 4-byte channel id");
    return;
  }
  const std::uint32_t channel = read_u32(data + 1);
  const auto published = c.published.find(channel);
  if (published == c.published.end()) {
    status(c, StatusLevel::kError,
           "fcs-bridge: client message refused: client channel " + std::to_string(channel) +
               " was not advertised (advertise fcs/fault_command or fcs/parameter_request with encoding json first)");
    return;
  }
  const std::string_view text(reinterpret_cast<const char*>(data + 5), size - 5);
  if (published->second == dds::topic::kParameterRequest) {
    on_parameter_json(id, c, text);
  } else {
    on_fault_json(id, c, text);
  }
}

std::uint64_t BridgeCore::next_command_id() {
  // Strictly increasing, with room for a clear of every surface (ids id .. id + kSurfaces - 1).
  last_command_id_ = std::max(options_.command_ids(), last_command_id_ + static_cast<std::uint64_t>(kSurfaces));
  return last_command_id_;
}

void BridgeCore::on_fault_json(ClientId id, Client& c, std::string_view text) {
  std::vector<bus::FaultCommand> commands;
  try {
    commands = fault_commands_of_json(text, options_.limits, next_command_id());
  } catch (const tools::FaultArgsError& e) {
    status(c, StatusLevel::kError, std::string("fcs-bridge: fault command refused: ") + e.what());
    return;
  }
  for (const auto& command : commands) {
    pending_acks_[command.command_id] = PendingAck{id, command.surface};
    status(c, StatusLevel::kInfo,
           "fcs-bridge: fault command " + std::to_string(command.command_id) + " (" +
               node::fault_type_msg_name(command.type) + " on " + command.surface +
               ") published; waiting for actuator_bank");
    fault_commands_.push_back(command);
  }
}

void BridgeCore::on_parameter_json(ClientId id, Client& c, std::string_view text) {
  bus::ParameterRequest r;
  try {
    r = parameter_request_of_json(text, next_command_id());
  } catch (const ParameterJsonError& e) {
    status(c, StatusLevel::kError, std::string("fcs-bridge: parameter request refused: ") + e.what());
    return;
  }
  pending_requests_[r.request_id] = PendingAck{id, ""};
  status(c, StatusLevel::kInfo,
         "fcs-bridge: parameter request " + std::to_string(r.request_id) + " (" + r.key + " = " +
             node::tunable_value_of(r.setting).text() + ") published; waiting for the service owning it");
  parameter_requests_.push_back(std::move(r));
}

std::vector<bus::ParameterRequest> BridgeCore::take_parameter_requests() {
  std::vector<bus::ParameterRequest> out;
  out.swap(parameter_requests_);
  return out;
}

void BridgeCore::parameter_request_failed(const bus::ParameterRequest& request, const std::string& why) {
  publish_failed(pending_requests_, request.request_id, "parameter request", why);
}

void BridgeCore::publish_failed(Pending& pending, std::uint64_t id, const std::string& what, const std::string& why) {
  const auto it = pending.find(id);
  if (it == pending.end()) return;
  const auto c = clients_.find(it->second.client);
  if (c != clients_.end()) {
    status(c->second, StatusLevel::kError,
           "fcs-bridge: " + what + " " + std::to_string(id) + " was not published: " + why);
  }
  pending.erase(it);
}

void BridgeCore::check_parameter_ack(const BusSample& sample) {
  if (pending_requests_.empty()) return;
  const auto a = decode_parameter_ack(sample.bytes.data(), sample.bytes.size());
  if (!a) return;
  const auto it = pending_requests_.find(a->request_id);
  if (it == pending_requests_.end()) return;
  const auto c = clients_.find(it->second.client);
  const std::string what = "parameter request " + std::to_string(a->request_id) + " (" + a->key + ")";
  if (a->outcome == bus::ParameterOutcome::PARAMETER_SCHEDULED) {
    if (c != clients_.end()) {
      status(c->second, StatusLevel::kInfo,
             a->service + " scheduled " + what + " from step " + std::to_string(a->step) + ": " + a->reason);
    }
    return;  // its application is acknowledged again
  }
  if (c != clients_.end()) {
    if (a->outcome == bus::ParameterOutcome::PARAMETER_REFUSED) {
      status(c->second, StatusLevel::kError, a->service + " refused " + what + ": " + a->reason);
    } else {
      status(c->second, StatusLevel::kInfo,
             a->service + " applied " + what + " from step " + std::to_string(a->step) + ": " + a->reason);
    }
  }
  pending_requests_.erase(it);
}

std::vector<bus::FaultCommand> BridgeCore::take_fault_commands() {
  std::vector<bus::FaultCommand> out;
  out.swap(fault_commands_);
  return out;
}

void BridgeCore::fault_command_failed(const bus::FaultCommand& command, const std::string& why) {
  publish_failed(pending_acks_, command.command_id, "fault command", why);
}

void BridgeCore::check_acknowledgement(const BusSample& sample) {
  if (pending_acks_.empty()) return;
  const auto h = decode_surface_health(sample.bytes.data(), sample.bytes.size());
  if (!h) return;
  const auto it = pending_acks_.find(h->last_command_id());
  if (it == pending_acks_.end() || it->second.surface != h->surface().to_string()) return;
  const auto c = clients_.find(it->second.client);
  if (c != clients_.end()) {
    const std::string what = "fault command " + std::to_string(h->last_command_id()) + " for " + it->second.surface;
    if (h->last_command_refused()) {
      status(c->second, StatusLevel::kError, "actuator_bank refused " + what + ": " + h->detail().to_string());
    } else {
      status(c->second, StatusLevel::kInfo, "actuator_bank accepted " + what + ": " + h->detail().to_string());
    }
  }
  pending_acks_.erase(it);
}

bool BridgeCore::note_run(const BusSample& sample) {
  if (sample.run.empty()) return true;
  if (forgotten_.count(sample.run) != 0) return false;
  const bool first_of_run = runs_.emplace(sample.run, false).second;
  if (sample.topic->name == dds::topic::kServiceStatus) {
    const auto s = decode_service_status(sample.bytes.data(), sample.bytes.size());
    if (s && s->service().to_string() == dds::name::kPlant) {
      const auto st = s->state();
      runs_[sample.run] = st == msg::SERVICE_FINISHED || st == msg::SERVICE_FAILED || st == msg::SERVICE_STOPPED;
    }
  }
  if (!first_of_run || runs_.size() < 2) return true;
  std::string forgotten;
  for (auto it = runs_.begin(); it != runs_.end();) {
    if (it->first == sample.run || !it->second) {
      ++it;
      continue;
    }
    forgotten += (forgotten.empty() ? "" : ", ") + it->first;
    for (auto& [channel, keys] : latest_) {
      for (auto k = keys.begin(); k != keys.end();) k = k->second.run == it->first ? keys.erase(k) : std::next(k);
    }
    forgotten_.insert(it->first);
    it = runs_.erase(it);
  }
  for (auto& [id, c] : clients_) {
    status(c, StatusLevel::kInfo,
           "fcs-bridge: run " + sample.run + " on the bus" +
               (forgotten.empty() ? std::string() : "; the ended run(s) " + forgotten + " forgotten"),
           kRunStatusId);
  }
  return true;
}

void BridgeCore::on_sample(const BusSample& sample) {
  if (sample.topic == nullptr) return;
  if (!note_run(sample)) {  // a late sample of a run the clients were told is over
    ++late_of_forgotten_;
    return;
  }
  const auto& topics = recording::topics();
  const auto index = static_cast<std::size_t>(sample.topic - topics.data());
  if (index >= topics.size()) return;
  const auto channel = static_cast<std::uint32_t>(index + 1);
  const auto t = sample_sim_time_ns(*sample.topic, sample.bytes.data(), sample.bytes.size());
  // The run's clock follows the loop topics only: a health report's time is its sender's (a restarted
  // actuator_bank reports t = 0 before its first step), not the run's.
  const bool loop = !sample.topic->transient_local;
  if (t && loop && (!sim_time_ns_ || *t > *sim_time_ns_ || *t + kRestartBackstepNs < *sim_time_ns_)) sim_time_ns_ = t;
  if (loop && sample.writer != 0 && sample.bytes.size() >= 12) {
    // Each loop writer sends one sample a step: a step it skipped in what reached us was lost on the
    // way (steps it never sent, dead or not yet started, come from no writer).
    std::int64_t step = 0;
    for (int i = 0; i < 8; ++i) {
      const auto b = static_cast<std::uint64_t>(sample.bytes[4 + static_cast<std::size_t>(i)]);
      step = static_cast<std::int64_t>(static_cast<std::uint64_t>(step) |
                                       (sample.bytes[1] == 1 ? b << (8 * i) : b << (8 * (7 - i))));
    }
    const auto last = last_step_.find(sample.writer);
    if (last != last_step_.end() && step > last->second + 1) {
      const auto skipped = static_cast<std::uint64_t>(step - last->second - 1);
      missing_steps_[sample.topic->name] += skipped;
      missing_total_ += skipped;
    }
    if (last == last_step_.end() || step > last->second) last_step_[sample.writer] = step;
  }
  // Samples without a sim time of their own (statuses, fault commands) are stamped with the run's.
  const std::uint64_t stamp = t ? *t : sim_time_ns_.value_or(0);
  if (sample.topic->keyed) {
    const std::string key = sample_key(*sample.topic, sample.bytes.data(), sample.bytes.size());
    if (!key.empty()) latest_[channel][sample.run + "/" + key] = Latest{stamp, sample.bytes, sample.run};
    if (sample.topic->name == dds::topic::kSurfaceHealth) check_acknowledgement(sample);
  }
  if (sample.topic->name == dds::topic::kParameterAck) check_parameter_ack(sample);
  // The state topics (statuses, health, fault commands) and the events are a few samples a second,
  // each one news: a slow client loses loop samples first.
  for (auto& [id, c] : clients_) {
    const auto sub = c.by_channel.find(channel);
    if (sub == c.by_channel.end()) continue;
    queue(c, Frame{true, message_data_frame(sub->second, stamp, sample.bytes.data(), sample.bytes.size())},
          sample.topic->transient_local);
  }
}

void BridgeCore::on_bus_dropped(std::uint64_t samples) { bus_dropped_ += samples; }

void BridgeCore::on_stall(double late_ms) {
  ++stalls_;
  longest_stall_ms_ = std::max(longest_stall_ms_, late_ms);
  char text[64];
  std::snprintf(text, sizeof text, "%.0f", late_ms);
  for (auto& [id, c] : clients_) {
    status(c, StatusLevel::kWarning,
           std::string("fcs-bridge: the bridge got no CPU for ") + text +
               " ms: what the bus sent meanwhile may be lost (steps missing are reported)",
           kStallStatusId);
  }
}

void BridgeCore::tick(Clock::time_point now) {
  for (auto& [id, c] : clients_) {
    if (sim_time_ns_ && c.time_sent != sim_time_ns_ &&
        now - c.last_time_frame >= period(options_.config.time_period_ms)) {
      queue(c, Frame{true, time_frame(*sim_time_ns_)}, false);
      c.time_sent = sim_time_ns_;
      c.last_time_frame = now;
    }
    if (now - c.last_drop_report < period(options_.config.drop_status_period_ms)) continue;
    const std::uint64_t dropped = c.outbox.dropped();
    if (dropped > c.drops_reported) {
      status(c, StatusLevel::kWarning,
             "fcs-bridge: this client reads too slowly: dropped its " + std::to_string(dropped - c.drops_reported) +
                 " oldest messages (" + std::to_string(dropped) + " since it connected); the bridge keeps at most " +
                 std::to_string(c.outbox.max_entries()) + " messages or " + std::to_string(c.outbox.max_bytes()) +
                 " bytes per client and never holds up the loop",
             kDropStatusId);
      c.drops_reported = c.outbox.dropped();
      c.last_drop_report = now;
    }
    if (missing_total_ > c.missing_reported) {
      std::string per_topic;
      for (const auto& [topic, n] : missing_steps_)
        per_topic += (per_topic.empty() ? "" : ", ") + topic + " " + std::to_string(n);
      status(c, StatusLevel::kWarning,
             "fcs-bridge: " + std::to_string(missing_total_ - c.missing_reported) +
                 " loop samples never reached the bridge (steps missing, in all: " + per_topic + ")",
             kMissingStatusId);
      c.missing_reported = missing_total_;
      c.last_drop_report = now;
    }
    if (bus_dropped_ > c.bus_drops_reported) {
      status(c, StatusLevel::kWarning,
             "fcs-bridge: the bridge fell behind the bus and dropped " +
                 std::to_string(bus_dropped_ - c.bus_drops_reported) + " samples before any client got them",
             kBusDropStatusId);
      c.bus_drops_reported = bus_dropped_;
      c.last_drop_report = now;
    }
  }
}

}  // namespace fcs::bridge
