#include "fcs/dds/participant.hpp"

#include "fcs/config/loader.hpp"
#include "fcs/dds/bus.hpp"
#include "fcs/dds/fastdds_log.hpp"
#include "fcs/dds/security.hpp"
#include "fcs/dds/topics.hpp"

#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <mutex>

namespace fcs::dds {

namespace fastdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

using config::ConfigError;

bool is_ipv4(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

// The IPv4 addresses of this host's interfaces (of this network namespace).
std::vector<std::string> host_addresses() {
  std::vector<std::string> out;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return out;
  for (const ifaddrs* i = list; i != nullptr; i = i->ifa_next) {
    if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET) continue;
    char text[INET_ADDRSTRLEN] = {};
    const auto* sin = reinterpret_cast<const sockaddr_in*>(i->ifa_addr);
    if (inet_ntop(AF_INET, &sin->sin_addr, text, sizeof text) != nullptr) out.emplace_back(text);
  }
  freeifaddrs(list);
  return out;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

struct ServerAddress {
  std::string ip;
  int port = 0;
};

// "IP:PORT", or a ConfigError naming the option's item.
ServerAddress parse_server(const std::string& item) {
  const std::size_t colon = item.rfind(':');
  const std::string where = "--discovery-server (FCS_DISCOVERY_SERVER) '" + item + "'";
  if (colon == std::string::npos) throw ConfigError(where + ": expected IP:PORT, e.g. 10.0.0.1:11811");
  ServerAddress a{item.substr(0, colon), 0};
  if (!is_ipv4(a.ip)) throw ConfigError(where + ": '" + a.ip + "' is not an IPv4 address");
  const std::string port = item.substr(colon + 1);
  const bool digits = !port.empty() && port.size() <= 5 &&
                      std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; });
  a.port = digits ? std::stoi(port) : 0;
  if (a.port < 1 || a.port > 65535) throw ConfigError(where + ": port '" + port + "' is not in 1..65535");
  return a;
}

rtps::Locator_t udp_locator(const std::string& ip, int port) {
  rtps::Locator_t loc;
  loc.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(loc, ip);
  loc.port = static_cast<std::uint32_t>(port);
  return loc;
}

std::string host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

namespace transport = eprosima::fastdds::rtps;

// The UDPv4 transport of `interface` that also listens on 127.0.0.1, at the port of every unicast
// channel it opens on the interface. A Fast DDS 2.9 discovery server without an interface whitelist
// (`fast-discovery-server -i 0 -l IP -p PORT`) answers a client of its own host at 127.0.0.1: it
// finds the client's address among its own and, loopback being allowed to it, sends there instead
// (UDPTransportInterface::transform_remote_locator). Sending, announced locators and every other
// decision stay the interface transport's; only the reception gains the loopback sockets.
class InterfaceWithLoopbackEar;

struct InterfaceWithLoopbackEarDescriptor final : transport::ChainingTransportDescriptor {
  InterfaceWithLoopbackEarDescriptor(const std::shared_ptr<transport::UDPv4TransportDescriptor>& udp, std::string ip)
      : ChainingTransportDescriptor(udp),
        interface(std::move(ip)),
        ear(std::make_shared<transport::UDPv4TransportDescriptor>(*udp)) {
    ear->interfaceWhiteList = {"127.0.0.1"};
  }
  transport::TransportInterface* create_transport() const override;

  std::string interface;
  std::shared_ptr<transport::UDPv4TransportDescriptor> ear;  // loopback-only, used for reception alone
};

class InterfaceWithLoopbackEar final : public transport::ChainingTransport {
 public:
  explicit InterfaceWithLoopbackEar(const InterfaceWithLoopbackEarDescriptor& d)
      : ChainingTransport(d), descriptor_(d) {}

  bool init(const rtps::PropertyPolicy* properties) override {
    if (!ChainingTransport::init(properties)) return false;
    ear_.reset(descriptor_.ear->create_transport());
    return ear_ != nullptr && ear_->init(properties);
  }
  transport::TransportDescriptorInterface* get_configuration() override { return &descriptor_; }

  // The interface's channel, and for a unicast one on the interface the same port on loopback;
  // both or neither (so that Fast DDS moves on to the next port when either is taken). The samples
  // go straight to Fast DDS's receiver, as the output channels' go straight to the sockets.
  bool OpenInputChannel(const rtps::Locator_t& loc, transport::TransportReceiverInterface* receiver,
                        std::uint32_t max_message_size) override {
    if (!low_level_transport_->OpenInputChannel(loc, receiver, max_message_size)) return false;
    if (!on_interface(loc) || ear_->OpenInputChannel(loopback(loc), receiver, max_message_size)) return true;
    low_level_transport_->CloseInputChannel(loc);
    return false;
  }
  bool CloseInputChannel(const rtps::Locator_t& loc) override {
    if (on_interface(loc)) ear_->CloseInputChannel(loopback(loc));
    return low_level_transport_->CloseInputChannel(loc);
  }
  bool OpenOutputChannel(transport::SendResourceList& senders, const rtps::Locator_t& loc) override {
    return low_level_transport_->OpenOutputChannel(senders, loc);
  }
  // Unused (no channel above is wrapped), but ChainingTransport asks for them.
  bool send(rtps::SenderResource* low_sender_resource, const rtps::octet* buffer, std::uint32_t size,
            rtps::LocatorsIterator* begin, rtps::LocatorsIterator* end,
            const std::chrono::steady_clock::time_point& timeout) override {
    return low_sender_resource->send(buffer, size, begin, end, timeout);
  }
  void receive(transport::TransportReceiverInterface* next, const rtps::octet* buffer, std::uint32_t size,
               const rtps::Locator_t& local, const rtps::Locator_t& remote) override {
    next->OnDataReceived(buffer, size, local, remote);
  }

 private:
  bool on_interface(const rtps::Locator_t& loc) const {
    return loc.kind == LOCATOR_KIND_UDPv4 && !rtps::IPLocator::isMulticast(loc) &&
           rtps::IPLocator::toIPv4string(loc) == descriptor_.interface;
  }
  static rtps::Locator_t loopback(rtps::Locator_t loc) {
    rtps::IPLocator::setIPv4(loc, "127.0.0.1");
    return loc;
  }

  InterfaceWithLoopbackEarDescriptor descriptor_;
  std::unique_ptr<transport::TransportInterface> ear_;
};

transport::TransportInterface* InterfaceWithLoopbackEarDescriptor::create_transport() const {
  return new InterfaceWithLoopbackEar(*this);
}

// The profile's UDPv4 transport (buffer sizes, initial peers range), bound to `interface` only; with
// `loopback_ear`, also listening on 127.0.0.1 (InterfaceWithLoopbackEar).
void bind_interface(fastdds::DomainParticipantQos& qos, const std::string& interface, bool loopback_ear) {
  std::shared_ptr<transport::UDPv4TransportDescriptor> udp;
  for (const auto& t : qos.transport().user_transports) {
    if (auto u = std::dynamic_pointer_cast<transport::UDPv4TransportDescriptor>(t)) {
      udp = std::make_shared<transport::UDPv4TransportDescriptor>(*u);
      break;
    }
  }
  if (!udp) udp = std::make_shared<transport::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {interface};
  qos.transport().use_builtin_transports = false;  // UDP only: no shared memory across hosts
  if (loopback_ear) {
    qos.transport().user_transports = {std::make_shared<InterfaceWithLoopbackEarDescriptor>(udp, interface)};
  } else {
    qos.transport().user_transports = {udp};
  }
}

// A discovery server of the list listens on an address of this host.
bool server_on_this_host(const NetworkOptions& n) {
  const auto here = host_addresses();
  return std::any_of(n.discovery_servers.begin(), n.discovery_servers.end(), [&](const std::string& s) {
    return std::find(here.begin(), here.end(), parse_server(s).ip) != here.end();
  });
}

void use_peers(fastdds::DomainParticipantQos& qos, const NetworkOptions& n) {
  auto& builtin = qos.wire_protocol().builtin;
  builtin.initialPeersList.clear();
  for (const auto& p : n.peers) builtin.initialPeersList.push_back(udp_locator(p, 0));
  // Discovery by unicast only: metatraffic on our own address (port chosen from the participant id),
  // no multicast locator.
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(udp_locator(n.interface, 0));
}

void use_discovery_servers(fastdds::DomainParticipantQos& qos, const NetworkOptions& n, Role role) {
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.discoveryProtocol =
      role == Role::kObserver ? rtps::DiscoveryProtocol_t::SUPER_CLIENT : rtps::DiscoveryProtocol_t::CLIENT;
  discovery.m_DiscoveryServers.clear();
  for (std::size_t id = 0; id < n.discovery_servers.size(); ++id) {
    const ServerAddress a = parse_server(n.discovery_servers[id]);
    rtps::RemoteServerAttributes server;
    server.guidPrefix = discovery_server_prefix(static_cast<int>(id));
    server.metatrafficUnicastLocatorList.push_back(udp_locator(a.ip, a.port));
    discovery.m_DiscoveryServers.push_back(server);
  }
  qos.wire_protocol().builtin.initialPeersList.clear();  // the servers are the only discovery peers
}

}  // namespace

const char* role_name(Role r) {
  switch (r) {
    case Role::kService:
      return "service";
    case Role::kTool:
      return "tool";
    case Role::kObserver:
      return "observer";
  }
  return "?";
}

std::int64_t process_started_ms() {
  static const std::int64_t started =
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count();
  return started;
}

void add_network_options(CLI::App& app, ParticipantOptions& o, bool with_identity) {
  process_started_ms();  // the process's start, fixed before any discovery
  app.add_option("--interface", o.network.interface,
                 "this host's IPv4 address: bind and whitelist it, UDP only (default: loopback, one host)")
      ->envname("FCS_INTERFACE");
  app.add_option("--peers", o.network.peers, "static unicast discovery peers IP[,IP...] (every host of the loop)")
      ->envname("FCS_PEERS")
      ->delimiter(',');
  app.add_option("--discovery-server", o.network.discovery_servers,
                 "client of Fast DDS discovery servers IP:PORT[,IP:PORT...]; the position is the server id "
                 "(fast-discovery-server -i ID -l IP -p PORT)")
      ->envname("FCS_DISCOVERY_SERVER")
      ->delimiter(',');
  app.add_option("--run", o.run, "run identity (DDS partition fcs.run.ID); deploy/launch.sh gives each run its own")
      ->envname("FCS_RUN");
  app.add_option("--keystore", o.keystore,
                 "DDS-Security keystore (deploy/security/make-keystore.sh): authenticate, encrypt, and act only "
                 "as the enclave's permissions allow")
      ->envname("FCS_KEYSTORE");
  if (with_identity) {
    app.add_option("--identity", o.identity, "the keystore's enclave to act as (default: " + o.enclave() + ")");
  }
}

void check_participant_options(const ParticipantOptions& o) {
  const NetworkOptions& n = o.network;
  if (!n.interface.empty()) {
    if (!is_ipv4(n.interface))
      throw ConfigError("--interface (FCS_INTERFACE) '" + n.interface + "': not an IPv4 address");
    const auto here = host_addresses();
    if (std::find(here.begin(), here.end(), n.interface) == here.end()) {
      throw ConfigError("--interface (FCS_INTERFACE) " + n.interface +
                        ": no interface of this host has that address (here: " + joined(here) + ")");
    }
  }
  for (const auto& p : n.peers) {
    if (!is_ipv4(p)) throw ConfigError("--peers (FCS_PEERS) '" + p + "': not an IPv4 address");
  }
  if (!n.peers.empty() && n.interface.empty()) {
    throw ConfigError("--peers (FCS_PEERS) needs --interface (FCS_INTERFACE): the address to reach this host at");
  }
  if (!n.peers.empty() && !n.discovery_servers.empty()) {
    throw ConfigError("--peers and --discovery-server exclude each other: static peers or a discovery server");
  }
  for (const auto& s : n.discovery_servers) parse_server(s);
  const bool any = o.run == kAnyRun;
  if (any && o.role != Role::kObserver) throw ConfigError("--run '*' (every run) is for observers only");
  const bool valid = !o.run.empty() && o.run.size() <= 64 && std::all_of(o.run.begin(), o.run.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_' ||
           c == '.';
  });
  if (!any && !valid) {
    throw ConfigError("--run (FCS_RUN) '" + o.run + "': 1 to 64 characters of A-Z a-z 0-9 . _ -");
  }
  if (!o.secure()) return;
  if (!n.discovery_servers.empty()) {
    throw ConfigError(
        "--keystore with --discovery-server: Fast DDS 2.9 has no secure discovery server; a secure run across hosts "
        "uses --peers (docs/SECURITY.md)");
  }
  if (o.run == kDefaultRun && !o.finds_run) {
    throw ConfigError(
        "--keystore needs a run identity (--run ID, FCS_RUN): the permissions grant the fcs.run.* "
        "partitions only");
  }
  if (o.enclave().empty()) return;  // checked per participant once named (fcs-replay's stand-ins)
  try {
    check_enclave(SecurityOptions{o.keystore, o.enclave()});
  } catch (const SecurityError& e) {
    throw ConfigError(std::string("--keystore (FCS_KEYSTORE): ") + e.what());
  }
}

fastdds::DomainParticipantQos participant_qos(const ParticipantOptions& o) {
  fastdds::DomainParticipantQos qos;
  if (fastdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(profile::kParticipant, qos) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    detail::missing_profile("participant", profile::kParticipant);
  }
  qos.name(o.name);
  const NetworkOptions& n = o.network;
  if (!n.interface.empty()) bind_interface(qos, n.interface, server_on_this_host(n));
  if (!n.peers.empty()) use_peers(qos, n);
  if (!n.discovery_servers.empty()) use_discovery_servers(qos, n, o.role);
  apply_security(qos, SecurityOptions{o.keystore, o.enclave()});
  auto& props = qos.properties().properties();
  props.emplace_back(kRunProperty, o.run, true);
  props.emplace_back(kRoleProperty, role_name(o.role), true);
  if (!o.secure()) props.emplace_back(kHostProperty, n.interface.empty() ? host_name() : n.interface, true);
  props.emplace_back(kStartedProperty, std::to_string(process_started_ms()), true);
  return qos;
}

std::vector<std::string> run_partitions(const std::string& run, bool secure) {
  if (run == kDefaultRun) return {};
  if (run == kAnyRun && secure) return {"fcs.run.*"};
  if (run == kAnyRun) return {"", "fcs.run.*"};
  return {"fcs.run." + run};
}

void apply_run_partition(fastdds::PartitionQosPolicy& partition, const ParticipantOptions& o) {
  partition.clear();
  for (const auto& name : run_partitions(o.run, o.secure())) partition.push_back(name.c_str());
}

fastdds::DomainParticipant* create_participant(const ParticipantOptions& o,
                                               fastdds::DomainParticipantListener* listener,
                                               const std::function<void(fastdds::DomainParticipantQos&)>& adjust) {
  // Fast DDS logs its errors to stdout by default, into a tool's --json output: through ours instead.
  route_fastdds_log_if_unrouted();
  register_idl_type_objects();  // before the participant (see bus.hpp)
  fastdds::DomainParticipantQos qos = participant_qos(o);
  if (adjust) adjust(qos);
  fastdds::DomainParticipant* p = fastdds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<fastdds::DomainId_t>(o.domain_id), qos, listener, fastdds::StatusMask::none());
  if (p == nullptr) {
    flush_fastdds_log();
    throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(o.domain_id) +
                             (o.network.interface.empty() ? std::string() : " on " + o.network.interface) +
                             " (Fast DDS's log says why)");
  }
  return p;
}

std::string located_name(const RemoteIdentity& who) { return who.host.empty() ? who.name : who.name + "@" + who.host; }

RemoteIdentity remote_identity(const rtps::ParticipantProxyData& data) {
  RemoteIdentity r;
  r.name = data.m_participantName.to_string();
  for (auto it = data.m_properties.begin(); it != data.m_properties.end(); ++it) {
    const std::string key = it->first();
    if (key == kRunProperty) r.run = it->second();
    if (key == kRoleProperty) r.role = it->second();
    if (key == kHostProperty) r.host = it->second();
    if (key == kStartedProperty) {
      try {
        r.started_ms = std::stoll(it->second());
      } catch (const std::exception&) {
        r.started_ms = 0;  // not ours to judge: the participant is only never "older"
      }
    }
  }
  return r;
}

rtps::GuidPrefix_t discovery_server_prefix(int id) {
  rtps::GuidPrefix_t prefix;
  rtps::get_server_client_default_guidPrefix(id, prefix);
  return prefix;
}

}  // namespace fcs::dds
