// The protocol side of fcs-bridge, without sockets or DDS (tools/fcs-bridge/main.cpp wires it to
// both; tests/bridge drives it directly): one channel per FCS topic, each client's subscriptions
// and bounded outbox, the latest sample of every key of the keyed state topics for late joiners,
// the run's sim time as the clock, and client-published fault commands and parameter requests
// (each answered to its client from the bus: actuator_bank's health, fcs/parameter_ack). Everything runs on one
// thread (the websocket thread); the bus side only fills a SharedDropOldestQueue.
#pragma once

#include "fcs/bridge/config.hpp"
#include "fcs/bridge/protocol.hpp"
#include "fcs/bridge/queues.hpp"
#include "fcs/bus/types.hpp"
#include "fcs/idl/fcs.h"
#include "fcs/model.hpp"
#include "fcs/recording/topics.hpp"

#include <nlohmann/json_fwd.hpp>

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace fcs::bridge {

using Clock = std::chrono::steady_clock;
using ClientId = std::uint64_t;

// One WebSocket message to a client.
struct Frame {
  bool binary = false;
  std::string data;
};

// A sample taken from the bus: its topic, the serialized payload exactly as published, and the run
// of the participant that wrote it ("" when not known yet).
struct BusSample {
  const recording::TopicInfo* topic = nullptr;
  std::vector<std::uint8_t> bytes;
  std::string run;
  std::uint64_t writer = 0;  // which writer (a hash of its GUID; 0: not known), for its step sequence
};

struct CoreOptions {
  BridgeConfig config;
  bool allow_fault_commands = false;              // --allow-fault-commands
  bool allow_parameter_changes = false;           // --allow-parameter-changes
  std::array<SurfaceLimits, kSurfaces> limits{};  // the surfaces' limits, for checking fault commands
  std::map<std::string, std::string> metadata;    // added to serverInfo's (domain, ...)
  std::function<std::uint64_t()> command_ids;     // fault command and request ids (default tools::new_command_id)
};

class BridgeCore {
 public:
  explicit BridgeCore(CoreOptions options);

  // A client connected (peer: its address, for messages): queues serverInfo, the channels and the
  // current sim time.
  ClientId connect(std::string peer, Clock::time_point now);
  void disconnect(ClientId id);
  // A text (JSON) or binary message from a client. Anything refused is answered with a status.
  void on_text(ClientId id, std::string_view text);
  void on_binary(ClientId id, const std::uint8_t* data, std::size_t size);

  // A sample from the bus: stamped with its sim time, kept as its key's latest (keyed topics),
  // queued for every client subscribed to its channel. The first sample of a run not seen before
  // forgets the latest samples of the runs whose plant has ended (FINISHED, FAILED, STOPPED): a late
  // joiner gets the services of the runs on the bus, not of earlier ones; every client is told
  // (status id "fcs-bridge.run"), and the dashboard clears its tables.
  void on_sample(const BusSample& sample);
  // The bus queue dropped this many samples before the websocket thread took them.
  void on_bus_dropped(std::uint64_t samples);
  // The websocket thread ran `late_ms` late (the process got no CPU): every client is told that what
  // the bus sent meanwhile may be lost (status id "fcs-bridge.stall").
  void on_stall(double late_ms);
  // Periodic: time messages, and the statuses of clients (and of the bus queue) that dropped messages.
  void tick(Clock::time_point now);

  // A client's outbox, oldest first; nullptr for an unknown client.
  DropOldestQueue<Frame>* outbox(ClientId id);
  std::vector<ClientId> clients() const;
  // Fault commands accepted from clients since the last call, to be written on fcs/fault_command.
  std::vector<bus::FaultCommand> take_fault_commands();
  // Writing one of them failed: its client is told why.
  void fault_command_failed(const bus::FaultCommand& command, const std::string& why);
  // Parameter requests accepted from clients since the last call, to be written on
  // fcs/parameter_request; and a write that failed (its client is told why).
  std::vector<bus::ParameterRequest> take_parameter_requests();
  void parameter_request_failed(const bus::ParameterRequest& request, const std::string& why);

  const std::vector<ChannelInfo>& channels() const { return channels_; }
  std::optional<std::uint64_t> sim_time_ns() const { return sim_time_ns_; }

  struct ClientStats {
    std::string peer;
    std::string subprotocol;
    std::uint64_t queued = 0;   // messages put in its outbox
    std::uint64_t dropped = 0;  // of those, dropped (oldest first) because it read too slowly
  };
  std::optional<ClientStats> stats(ClientId id) const;
  void set_subprotocol(ClientId id, std::string subprotocol);
  std::uint64_t bus_dropped() const { return bus_dropped_; }
  // Samples of a forgotten run that arrived after it was forgotten (not forwarded).
  std::uint64_t late_of_forgotten_runs() const { return late_of_forgotten_; }
  // Steps a loop topic's writer skipped in what reached the bridge (samples DDS could no longer
  // repair for it), per topic; and the stalls.
  const std::map<std::string, std::uint64_t>& missing_steps() const { return missing_steps_; }
  std::uint64_t stalls() const { return stalls_; }
  double longest_stall_ms() const { return longest_stall_ms_; }

 private:
  struct Client {
    Client(std::string p, const BridgeConfig& c)
        : peer(std::move(p)), outbox(c.client_queue_max_messages, c.client_queue_max_bytes) {}
    std::string peer;
    std::string subprotocol;
    DropOldestQueue<Frame> outbox;
    std::uint64_t queued = 0;
    std::map<std::uint32_t, std::uint32_t> subscriptions;  // subscription id -> channel id
    std::map<std::uint32_t, std::uint32_t> by_channel;     // channel id -> subscription id
    std::map<std::uint32_t, std::string> published;        // client channel id -> topic it publishes
    std::uint64_t drops_reported = 0;
    Clock::time_point last_drop_report{};
    std::optional<std::uint64_t> time_sent;
    Clock::time_point last_time_frame{};
    std::uint64_t bus_drops_reported = 0;
    std::uint64_t missing_reported = 0;
  };
  struct Latest {
    std::uint64_t time_ns = 0;
    std::vector<std::uint8_t> bytes;
    std::string run;
  };
  struct PendingAck {
    ClientId client = 0;
    std::string surface;  // fault commands: the surface its acknowledgement names
  };
  using Pending = std::map<std::uint64_t, PendingAck>;  // command or request id -> who sent it

  // keep: a frame the outbox drops only when nothing else can go (statuses, state topics, events).
  void queue(Client& c, Frame f, bool keep);
  void status(Client& c, StatusLevel level, const std::string& message, std::string_view id = "");
  void subscribe(Client& c, const nlohmann::json& message);
  void unsubscribe(Client& c, const nlohmann::json& message);
  void client_advertise(Client& c, const nlohmann::json& message);
  void client_unadvertise(Client& c, const nlohmann::json& message);
  void on_fault_json(ClientId id, Client& c, std::string_view text);
  void on_parameter_json(ClientId id, Client& c, std::string_view text);
  void check_acknowledgement(const BusSample& sample);
  // A write on the bus failed: `what` id's client is told why, and it is no longer pending.
  void publish_failed(Pending& pending, std::uint64_t id, const std::string& what, const std::string& why);
  void check_parameter_ack(const BusSample& sample);
  // "fault commands need --allow-fault-commands" for a topic clients may not publish now ("": they may).
  std::string publish_refusal(const std::string& topic) const;
  // False for a sample of a run already forgotten (a late one): it is no news of a new run.
  bool note_run(const BusSample& sample);
  std::uint64_t next_command_id();

  CoreOptions options_;
  std::vector<ChannelInfo> channels_;  // id = index + 1, in recording::topics() order
  std::map<ClientId, Client> clients_;
  ClientId next_client_ = 1;
  std::optional<std::uint64_t> sim_time_ns_;
  std::map<std::uint32_t, std::map<std::string, Latest>> latest_;  // keyed channels: run/key -> latest
  std::map<std::string, bool> runs_;                               // the runs seen: run -> its plant has ended
  std::set<std::string> forgotten_;                                // ended runs forgotten for a newer one
  std::uint64_t late_of_forgotten_ = 0;
  std::vector<bus::FaultCommand> fault_commands_;
  Pending pending_acks_;  // fault command ids
  std::vector<bus::ParameterRequest> parameter_requests_;
  Pending pending_requests_;  // parameter request ids
  std::uint64_t last_command_id_ = 0;
  std::uint64_t bus_dropped_ = 0;
  std::map<std::uint64_t, std::int64_t> last_step_;     // loop writer -> the last step it sent us
  std::map<std::string, std::uint64_t> missing_steps_;  // loop topic -> steps skipped
  std::uint64_t missing_total_ = 0;
  std::uint64_t stalls_ = 0;
  double longest_stall_ms_ = 0.0;
  std::string server_info_;
  std::string advertise_;
};

}  // namespace fcs::bridge
