// How a process joins the DDS domain. One host: the profile's loopback UDP transport, as before.
// Across hosts: the transport and discovery are built here from --interface/--peers/--discovery-server
// (Fast DDS 2.9's XML has no variable substitution); the loop's topic QoS stays in the XML.
// Every participant also carries its run identity: a DDS partition per run isolates one loop's
// samples from another's on the same domain, and propagated properties (fcs.run, fcs.role, fcs.host,
// fcs.started_ms) let a service see, name and refuse a second loop.
#pragma once

#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/builtin/data/ParticipantProxyData.h>
#include <fastdds/rtps/common/GuidPrefix_t.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace CLI {
class App;
}  // namespace CLI

namespace fcs::dds {

struct NetworkOptions {
  std::string interface;                       // own IPv4 address: bind and whitelist it (UDPv4 only)
  std::vector<std::string> peers;              // static unicast initial peers (IPv4 addresses)
  std::vector<std::string> discovery_servers;  // "IP:PORT"; the position is the server id
  bool empty() const { return interface.empty() && peers.empty() && discovery_servers.empty(); }
};

// Who joins: a loop service, a tool that acts on one run (fcs-fault, fcs-replay), or an observer
// that must see every topic (fcs-monitor, fcs-record, fcs-bridge: super clients of a discovery server).
enum class Role { kService, kTool, kObserver };
const char* role_name(Role r);

// The run of a process started without --run (or FCS_RUN).
inline constexpr const char* kDefaultRun = "default";
// --run for observers: every run on the domain.
inline constexpr const char* kAnyRun = "*";

struct ParticipantOptions {
  std::string name;  // participant name: the service ("plant") or tool ("fcs-fault")
  int domain_id = 0;
  Role role = Role::kService;
  NetworkOptions network;
  std::string run = kDefaultRun;  // kAnyRun: match every run's endpoints (observers only)
  std::string keystore;           // DDS-Security keystore directory ("" = plain DDS)
  std::string identity;           // the keystore's enclave ("" = the participant name)
  bool finds_run = false;         // without --run, the tool looks for the run on the domain (find_run)
  bool secure() const { return !keystore.empty(); }
  std::string enclave() const { return identity.empty() ? name : identity; }
};

// Options for `name` on `domain_id` in `run`, plain DDS, no network option (one host).
inline ParticipantOptions participant_options(std::string name, int domain_id, Role role,
                                              std::string run = kDefaultRun) {
  ParticipantOptions o;
  o.name = std::move(name);
  o.domain_id = domain_id;
  o.role = role;
  o.run = std::move(run);
  return o;
}

// Registers --interface, --peers, --discovery-server, --run and --keystore on `app`, each also read
// from its environment variable (FCS_INTERFACE, FCS_PEERS, FCS_DISCOVERY_SERVER, FCS_RUN,
// FCS_KEYSTORE) when not given; tools also take --identity (with_identity; services are their own
// enclave). Call check_participant_options after parsing.
void add_network_options(CLI::App& app, ParticipantOptions& o, bool with_identity = false);

// Validates what add_network_options parsed; throws config::ConfigError naming the option and the
// value: not an IPv4 address, not an address of this host (--interface), a bad port, a bad run id,
// a keystore with a discovery server (Fast DDS 2.9 has no secure discovery server) or without a run
// identity (the permissions grant the fcs.run.* partitions only). With a keystore, the enclave is
// checked here, before any DDS traffic (SecurityError naming the file and what is wrong).
void check_participant_options(const ParticipantOptions& o);

// The participant QoS: the fcs_participant profile (which must be loaded), then the network options
// and the run identity. Throws config::ConfigError when the profile is missing.
eprosima::fastdds::dds::DomainParticipantQos participant_qos(const ParticipantOptions& o);

// The DDS partitions of a run, for its publishers and subscribers: none (DDS's default partition,
// as before runs had an identity) for kDefaultRun, "fcs.run.<run>" for another, and for kAnyRun both
// the default partition and the pattern "fcs.run.*".
// Secure, kAnyRun leaves out the default partition: the permissions grant fcs.run.* only.
std::vector<std::string> run_partitions(const std::string& run, bool secure = false);
void apply_run_partition(eprosima::fastdds::dds::PartitionQosPolicy& partition, const ParticipantOptions& o);

// Registers the IDL type objects, then creates the participant from participant_qos(o), changed by
// `adjust` if given (e.g. larger receive buffers for a recorder). Throws std::runtime_error naming
// the domain when Fast DDS refuses.
eprosima::fastdds::dds::DomainParticipant* create_participant(
    const ParticipantOptions& o, eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr,
    const std::function<void(eprosima::fastdds::dds::DomainParticipantQos&)>& adjust = {});

// The GUID prefix of discovery server `id` (fast-discovery-server -i id), and its "IP:PORT".
eprosima::fastrtps::rtps::GuidPrefix_t discovery_server_prefix(int id);

// What a discovered participant says about itself (its propagated fcs.* properties).
struct RemoteIdentity {
  std::string name;
  std::string run;              // "" when it announced none (not an FCS participant)
  std::string role;             // "service" | "tool" | "observer" | ""
  std::string host;             // its --interface, else its host name; "" under security (not announced)
  std::int64_t started_ms = 0;  // its start, ms since the epoch
  // Secure: it passed authentication with this participant, and the enclave (certificate CN) its
  // GUID proves ("" when it has not authenticated or its GUID is not its certificate's).
  bool authenticated = false;
  std::string certified;
  bool authentication_failed = false;  // secure: its authentication failed (it will not authenticate)
};
// "allocator@host", or "allocator" for a participant that announced no host.
std::string located_name(const RemoteIdentity& who);
// Property names (in the clear participant announcement: under security fcs.host is left out, an
// outsider has no use for where each service runs).
inline constexpr const char* kRunProperty = "fcs.run";
inline constexpr const char* kRoleProperty = "fcs.role";
inline constexpr const char* kHostProperty = "fcs.host";
inline constexpr const char* kStartedProperty = "fcs.started_ms";

// When this process started (ms since the epoch), as announced in fcs.started_ms.
std::int64_t process_started_ms();

// What a discovered participant announced (its name and fcs.* properties).
RemoteIdentity remote_identity(const eprosima::fastrtps::rtps::ParticipantProxyData& data);

}  // namespace fcs::dds
