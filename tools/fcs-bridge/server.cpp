#include "server.hpp"

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <map>

namespace fcs::bridge {

namespace {

using WsServer = websocketpp::server<websocketpp::config::asio>;
using websocketpp::connection_hdl;

// A client message larger than this is refused by websocketpp (fault commands are a few hundred bytes).
constexpr std::size_t kMaxClientMessageBytes = 64 * 1024;
// After SIGINT/SIGTERM: how long the close handshakes get before the thread stops regardless.
constexpr auto kCloseGrace = std::chrono::milliseconds(500);

Clock::duration period(double ms) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(ms));
}

}  // namespace

struct Server::Impl {
  Impl(const BridgeConfig& c, BridgeCore& k, const StaticFiles& f, SharedDropOldestQueue<BusSample>& b, Writers w)
      : config(c), core(k), files(f), bus(b), writers(std::move(w)), timer(io), signals(io, SIGINT, SIGTERM) {}

  const BridgeConfig& config;
  BridgeCore& core;
  const StaticFiles& files;
  SharedDropOldestQueue<BusSample>& bus;
  Writers writers;
  asio::io_context io;
  WsServer ws;
  asio::steady_timer timer;
  asio::signal_set signals;
  std::map<connection_hdl, ClientId, std::owner_less<connection_hdl>> ids;
  std::map<ClientId, connection_hdl> handles;
  bool stopping = false;
  Clock::time_point due{};  // when the next dispatch is due

  void setup() {
    // websocketpp's own log stays off: a client that goes away mid-write is routine here, and every
    // connection's end is reported by closed() with its reason.
    ws.clear_access_channels(websocketpp::log::alevel::all);
    ws.clear_error_channels(websocketpp::log::elevel::all);
    ws.init_asio(&io);
    ws.set_reuse_addr(true);
    // A fixed kernel send buffer: autotuned, it would hold megabytes for a client that stopped
    // reading. Set once the socket is accepted (it is not open yet when websocketpp creates it).
    ws.set_tcp_post_init_handler([this](connection_hdl h) {
      std::error_code ec;
      auto con = ws.get_con_from_hdl(h, ec);
      if (!ec) con->get_raw_socket().set_option(asio::socket_base::send_buffer_size(send_buffer_bytes()), ec);
      if (ec) std::fprintf(stderr, "fcs-bridge: cannot set a client socket's send buffer: %s\n", ec.message().c_str());
    });
    ws.set_max_message_size(kMaxClientMessageBytes);
    ws.set_validate_handler([this](connection_hdl h) { return validate(h); });
    ws.set_http_handler([this](connection_hdl h) { serve_file(h); });
    ws.set_open_handler([this](connection_hdl h) { opened(h); });
    ws.set_close_handler([this](connection_hdl h) { closed(h); });
    ws.set_fail_handler([this](connection_hdl h) { closed(h); });
    ws.set_message_handler([this](connection_hdl h, WsServer::message_ptr m) { received(h, m); });
  }

  int send_buffer_bytes() const {
    return static_cast<int>(std::min<std::size_t>(config.socket_send_buffer_bytes, 1u << 30));
  }

  // The handshake: one of the two v1 subprotocols, or 400 naming them.
  bool validate(connection_hdl h) {
    auto con = ws.get_con_from_hdl(h);
    const std::string chosen = choose_subprotocol(con->get_requested_subprotocols());
    if (chosen.empty()) {
      std::string offered;
      for (const auto& p : con->get_requested_subprotocols()) offered += (offered.empty() ? "" : ", ") + p;
      con->set_status(websocketpp::http::status_code::bad_request);
      con->set_body("fcs-bridge speaks the Foxglove WebSocket protocol: subprotocol " + std::string(kSubprotocolSdk) +
                    " or " + std::string(kSubprotocolWebsocket) + "; this client offered " +
                    (offered.empty() ? std::string("none") : offered) + "\n");
      return false;
    }
    con->select_subprotocol(chosen);
    return true;
  }

  void serve_file(connection_hdl h) {
    auto con = ws.get_con_from_hdl(h);
    const std::string resource = con->get_resource();
    const StaticFiles::File* f = con->get_request().get_method() == "GET" ? files.find(resource) : nullptr;
    con->append_header("Cache-Control", "no-store");
    if (f == nullptr) {
      con->set_status(websocketpp::http::status_code::not_found);
      con->append_header("Content-Type", "text/plain; charset=utf-8");
      con->set_body("fcs-bridge: no such page: " + resource + "\n");
      return;
    }
    con->set_status(websocketpp::http::status_code::ok);
    con->append_header("Content-Type", f->content_type);
    con->set_body(f->body);
  }

  void opened(connection_hdl h) {
    auto con = ws.get_con_from_hdl(h);
    std::error_code ec;
    const auto remote = con->get_raw_socket().remote_endpoint(ec);
    const std::string peer = ec ? "unknown" : remote.address().to_string() + ":" + std::to_string(remote.port());
    const ClientId id = core.connect(peer, Clock::now());
    core.set_subprotocol(id, con->get_subprotocol());
    ids[h] = id;
    handles[id] = h;
    std::fprintf(stderr, "fcs-bridge: client %llu connected from %s (%s)\n", static_cast<unsigned long long>(id),
                 peer.c_str(), con->get_subprotocol().c_str());
    flush(id);
  }

  void closed(connection_hdl h) {
    const auto it = ids.find(h);
    if (it == ids.end()) return;
    const ClientId id = it->second;
    if (const auto s = core.stats(id)) {
      std::error_code ec;
      const auto con = ws.get_con_from_hdl(h, ec);
      const std::string why = ec ? "" : con->get_ec() ? con->get_ec().message() : con->get_remote_close_reason();
      std::fprintf(stderr, "fcs-bridge: client %llu (%s) left%s%s: %llu messages queued, %llu of them dropped\n",
                   static_cast<unsigned long long>(id), s->peer.c_str(), why.empty() ? "" : ": ", why.c_str(),
                   static_cast<unsigned long long>(s->queued), static_cast<unsigned long long>(s->dropped));
    }
    core.disconnect(id);
    handles.erase(id);
    ids.erase(it);
  }

  void received(connection_hdl h, const WsServer::message_ptr& m) {
    const auto it = ids.find(h);
    if (it == ids.end()) return;
    const std::string& payload = m->get_payload();
    if (m->get_opcode() == websocketpp::frame::opcode::text) {
      core.on_text(it->second, payload);
    } else {
      core.on_binary(it->second, reinterpret_cast<const std::uint8_t*>(payload.data()), payload.size());
    }
    write_client_messages();
    flush(it->second);
  }

  void write_client_messages() {
    for (const auto& c : core.take_fault_commands()) {
      std::string why;
      if (!writers.fault(c, why)) core.fault_command_failed(c, why);
    }
    for (const auto& r : core.take_parameter_requests()) {
      std::string why;
      if (!writers.parameter(r, why)) core.parameter_request_failed(r, why);
    }
  }

  // Hands the outbox to the socket while the socket's own buffer is below its bound: a client that
  // does not read leaves its messages in the outbox, where the oldest are dropped.
  void flush(ClientId id) {
    const auto h = handles.find(id);
    auto* out = core.outbox(id);
    if (h == handles.end() || out == nullptr) return;
    std::error_code ec;
    auto con = ws.get_con_from_hdl(h->second, ec);
    if (ec || con->get_state() != websocketpp::session::state::open) return;
    while (!out->empty() && con->get_buffered_amount() < config.socket_buffer_max_bytes) {
      const Frame& f = out->front();
      const auto op = f.binary ? websocketpp::frame::opcode::binary : websocketpp::frame::opcode::text;
      if (con->send(f.data, op)) break;  // an error: the connection is closing
      out->pop();
    }
  }

  void dispatch() {
    // A dispatch much later than its period: the process got no CPU meanwhile.
    const auto now = Clock::now();
    if (due != Clock::time_point{}) {
      const double late_ms = std::chrono::duration<double, std::milli>(now - due).count();
      if (late_ms > config.stall_report_ms) {
        core.on_stall(late_ms);
        std::fprintf(stderr, "fcs-bridge: no CPU for %.0f ms (its dispatch that late): bus samples may be lost\n",
                     late_ms);
      }
    }
    std::uint64_t dropped = 0;
    for (const BusSample& s : bus.take_all(dropped)) core.on_sample(s);
    if (dropped > 0) core.on_bus_dropped(dropped);
    core.tick(Clock::now());
    write_client_messages();
    for (const ClientId id : core.clients()) flush(id);
    if (stopping) return;
    timer.expires_after(period(config.dispatch_period_ms));
    due = Clock::now() + period(config.dispatch_period_ms);
    timer.async_wait([this](const std::error_code& e) {
      if (!e) dispatch();
    });
  }

  void stop() {
    if (stopping) return;
    stopping = true;
    std::error_code ec;
    ws.stop_listening(ec);
    for (const auto& [id, h] : handles) ws.close(h, websocketpp::close::status::going_away, "fcs-bridge stopping", ec);
    timer.cancel();
    timer.expires_after(kCloseGrace);
    timer.async_wait([this](const std::error_code&) { io.stop(); });
  }
};

Server::Server(const BridgeConfig& config, BridgeCore& core, const StaticFiles& files,
               SharedDropOldestQueue<BusSample>& bus, Writers writers)
    : impl_(std::make_unique<Impl>(config, core, files, bus, std::move(writers))) {
  impl_->setup();
}

Server::~Server() = default;

std::uint16_t Server::listen(const std::string& address, std::uint16_t port) {
  std::error_code ec;
  const auto ip = asio::ip::make_address(address, ec);
  if (ec) throw std::runtime_error("--address '" + address + "': not an IP address (" + ec.message() + ")");
  impl_->ws.listen(asio::ip::tcp::endpoint(ip, port), ec);
  if (ec) throw std::runtime_error("cannot listen on " + address + ":" + std::to_string(port) + ": " + ec.message());
  impl_->ws.start_accept(ec);
  if (ec) throw std::runtime_error("cannot accept on " + address + ":" + std::to_string(port) + ": " + ec.message());
  const auto local = impl_->ws.get_local_endpoint(ec);
  if (ec) throw std::runtime_error("cannot read the bound port: " + ec.message());
  return local.port();
}

void Server::run() {
  impl_->signals.async_wait([this](const std::error_code& e, int) {
    if (!e) impl_->stop();
  });
  impl_->dispatch();
  impl_->io.run();
}

}  // namespace fcs::bridge
