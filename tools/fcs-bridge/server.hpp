// fcs-bridge's websocket side: websocketpp on standalone asio, all of it on the one thread that
// calls run(). It serves the Foxglove protocol (BridgeCore) on WebSocket upgrades and the dashboard's
// files on plain HTTP GETs, takes the bus queue every dispatch_period_ms, and hands each client's
// outbox to its socket only while the socket has less than socket_buffer_max_bytes unsent.
#pragma once

#include "fcs/bridge/core.hpp"
#include "fcs/bridge/queues.hpp"
#include "fcs/bridge/static_files.hpp"
#include "fcs/bus/types.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace fcs::bridge {

class Server {
 public:
  // Publish what clients sent on the bus; false with the reason when they could not.
  struct Writers {
    std::function<bool(const bus::FaultCommand&, std::string& why)> fault;
    std::function<bool(const bus::ParameterRequest&, std::string& why)> parameter;
  };

  Server(const BridgeConfig& config, BridgeCore& core, const StaticFiles& files, SharedDropOldestQueue<BusSample>& bus,
         Writers writers);
  ~Server();
  // Binds address:port (port 0: any free port). Throws std::runtime_error naming the address.
  // Returns the port bound.
  std::uint16_t listen(const std::string& address, std::uint16_t port);
  // Serves until SIGINT or SIGTERM, then closes every connection.
  void run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fcs::bridge
