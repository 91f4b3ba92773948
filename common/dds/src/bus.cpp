#include "fcs/dds/bus.hpp"

#include "fcs/dds/type_support.hpp"

#include "fcs/bus/bus_table.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/dds/fastdds_log.hpp"
#include "fcs/dds/security.hpp"
#include "fcs/dds/topics.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastrtps/config.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>

namespace fcs::dds {

namespace {
std::atomic<std::uint64_t> g_malformed_payloads{0};
}  // namespace

std::uint64_t malformed_payloads() { return g_malformed_payloads.load(); }

void detail::count_malformed_payload() { g_malformed_payloads.fetch_add(1); }

LivelinessTransition liveliness_transition(int alive_count_change, int not_alive_count_change) {
  if (alive_count_change > 0) return LivelinessTransition::kAlive;
  if (not_alive_count_change > 0 || alive_count_change < 0) return LivelinessTransition::kLost;
  return LivelinessTransition::kNone;
}

namespace {
using eprosima::fastrtps::types::ReturnCode_t;
std::string g_qos_source;      // the profile file in use, for error messages
std::string g_qos_configured;  // the one the services config names
}  // namespace

namespace detail {

double seconds_of(const eprosima::fastrtps::Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return HUGE_VAL;
  return static_cast<double>(d.seconds) + 1e-9 * static_cast<double>(d.nanosec);
}

void missing_profile(const char* kind, const char* profile) {
  flush_fastdds_log();  // what Fast DDS said of the file comes before our conclusion
  std::string why = g_qos_source + ": no <" + kind + "> profile named '" + profile + "'";
  // A stale variable left in the environment is the usual cause: name it.
  if (!g_qos_configured.empty() && g_qos_source != g_qos_configured) {
    why += " (FASTRTPS_DEFAULT_PROFILES_FILE names this file instead of " + g_qos_configured +
           ", the services config's; unset the variable or point it at a file with the FCS profiles)";
  }
  throw config::ConfigError(why);
}

void endpoint_refused(const Bus& bus, const char* kind, const char* topic_name) {
  flush_fastdds_log();
  const ParticipantOptions& o = bus.options();
  std::string why = std::string("cannot create the ") + kind + " of " + topic_name;
  if (o.secure()) why += ": refused by access control (enclave " + o.enclave() + " of " + o.keystore + ")";
  throw std::runtime_error(why);
}

void delete_writer(fastdds::Publisher* p, fastdds::DataWriter* w) {
  if (p == nullptr || w == nullptr) return;
  w->set_listener(nullptr);
  p->delete_datawriter(w);
}

void delete_reader(fastdds::Subscriber* s, fastdds::DataReader* r) {
  if (s == nullptr || r == nullptr) return;
  r->set_listener(nullptr);
  s->delete_datareader(r);
}

}  // namespace detail

std::string load_qos_profiles(const std::string& configured_file) {
  route_fastdds_log_if_unrouted();  // the XML parser's complaints come as our lines
  auto* factory = fastdds::DomainParticipantFactory::get_instance();
  const char* env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  if (env != nullptr && *env != '\0') {
    // Fast DDS reads this file itself; loading ours as well would define every profile twice.
    g_qos_source = env;
    g_qos_configured = configured_file;
    if (factory->load_profiles() != ReturnCode_t::RETCODE_OK) {
      flush_fastdds_log();
      throw config::ConfigError(g_qos_source + " (FASTRTPS_DEFAULT_PROFILES_FILE): Fast DDS could not load it");
    }
  } else {
    g_qos_source = configured_file;
    g_qos_configured = configured_file;
    if (factory->load_XML_profiles_file(configured_file) != ReturnCode_t::RETCODE_OK) {
      flush_fastdds_log();
      throw config::ConfigError(configured_file + ": Fast DDS could not load the QoS profiles (its log says why)");
    }
  }
  fastdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile::kParticipant, qos) != ReturnCode_t::RETCODE_OK) {
    detail::missing_profile("participant", profile::kParticipant);
  }
  return g_qos_source;
}

Bus::Bus(const ParticipantOptions& options, EventQueue& events,
         const std::function<void(fastdds::DomainParticipantQos&)>& adjust)
    : events_(events), options_(options) {
  // The XTypes type objects of our types, and Fast DDS's TypeObjectFactory singleton with them, are
  // built (in create_participant) before the participant exists. Built lazily (the first reader's
  // createData), their construction raced the receive thread building the dynamic type of a remote
  // endpoint's type object from the same factory during discovery (Fast DDS 2.9.1).
  participant_ = create_participant(options_, this, adjust);
  fastdds::PublisherQos pub_qos = fastdds::PUBLISHER_QOS_DEFAULT;
  fastdds::SubscriberQos sub_qos = fastdds::SUBSCRIBER_QOS_DEFAULT;
  apply_run_partition(pub_qos.partition(), options_);
  apply_run_partition(sub_qos.partition(), options_);
  publisher_ = participant_->create_publisher(pub_qos);
  subscriber_ = participant_->create_subscriber(sub_qos);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    shutdown();
    throw std::runtime_error("cannot create the DDS publisher/subscriber");
  }
}

Bus::~Bus() { shutdown(); }

void Bus::set_run(const std::string& run) {
  if (!endpoints_.empty()) throw std::logic_error("Bus::set_run after an endpoint was created");
  options_.run = run;
  fastdds::PublisherQos pub_qos = publisher_->get_qos();
  fastdds::SubscriberQos sub_qos = subscriber_->get_qos();
  apply_run_partition(pub_qos.partition(), options_);
  apply_run_partition(sub_qos.partition(), options_);
  if (publisher_->set_qos(pub_qos) != ReturnCode_t::RETCODE_OK ||
      subscriber_->set_qos(sub_qos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("cannot move the publisher/subscriber to run " + run);
  }
}

void Bus::shutdown() {
  if (participant_ == nullptr) return;
  endpoints_.clear();  // each deletes its DataReader/DataWriter (listener detached first)
  for (auto& [name, t] : topics_) participant_->delete_topic(t.topic);
  topics_.clear();
  if (publisher_) participant_->delete_publisher(publisher_);
  if (subscriber_) participant_->delete_subscriber(subscriber_);
  publisher_ = nullptr;
  subscriber_ = nullptr;
  fastdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
}

fastdds::Topic* Bus::topic(const char* name, const fastdds::TypeSupport& type, bool raw) {
  auto it = topics_.find(name);
  if (it != topics_.end()) {
    if (it->second.raw != raw)
      throw std::logic_error(std::string(name) + ": typed and raw endpoints in one participant");
    return it->second.topic;
  }
  if (fcs::dds::register_type(participant_, type) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error(std::string("cannot register type ") + type.get_type_name());
  }
  fastdds::Topic* t = participant_->create_topic(name, type.get_type_name(), fastdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw std::runtime_error(std::string("cannot create topic ") + name);
  topics_.emplace(name, TopicEntry{t, raw});
  return t;
}

void Bus::on_participant_discovery(fastdds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
  {
    std::lock_guard<std::mutex> lock(participants_mutex_);
    const auto& prefix = info.info.m_guid.guidPrefix;
    if (info.status == Status::DISCOVERED_PARTICIPANT || info.status == Status::CHANGED_QOS_PARTICIPANT) {
      RemoteIdentity who = remote_identity(info.info);
#if HAVE_SECURITY
      // Secure: what a participant without an identity token (plain DDS, never authenticated)
      // announces is not believed -- it could otherwise pose as an older run and stop ours.
      if (options_.secure() && info.info.identity_token_.class_id().empty()) {
        RemoteIdentity unproven;
        unproven.name = who.name;
        who = unproven;
      }
      // The subject its identity token claims, kept only if its GUID comes from it: once the
      // participant authenticates, the handshake has checked that GUID against its certificate.
      if (options_.secure()) {
        for (const auto& p : info.info.identity_token_.properties()) {
          if (p.name() != "dds.cert.sn") continue;
          GuidPrefixBytes bytes{};
          std::copy(std::begin(prefix.value), std::end(prefix.value), bytes.begin());
          who.certified = certified_enclave(bytes, p.value());
        }
      }
#endif
      participants_[prefix] = who;
    } else {
      // Secure: one dropped before it authenticated (Fast DDS drops a failed handshake's peer) is
      // remembered as never authenticated.
      const auto it = participants_.find(prefix);
      if (options_.secure() && it != participants_.end() && authenticated_.count(prefix) == 0 &&
          !it->second.run.empty()) {
        RemoteIdentity who = it->second;
        who.certified.clear();
        who.authentication_failed = true;
        failed_[prefix] = who;
      }
      participants_.erase(prefix);
      authenticated_.erase(prefix);
    }
  }
  post_match_changed();  // a match may have been waiting for its participant's name
}

#if HAVE_SECURITY
void Bus::onParticipantAuthentication(fastdds::DomainParticipant*,
                                      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHENTICATION_STATUS;
  {
    std::lock_guard<std::mutex> lock(participants_mutex_);
    const auto& prefix = info.guid.guidPrefix;
    if (info.status == Status::AUTHORIZED_PARTICIPANT) {
      authenticated_.insert(prefix);
      failed_.erase(prefix);
    } else {
      authenticated_.erase(prefix);
      authentications_failed_.fetch_add(1);
      const auto it = participants_.find(prefix);
      RemoteIdentity who = it == participants_.end() ? RemoteIdentity{} : it->second;
      who.certified.clear();
      who.authentication_failed = true;
      if (!who.run.empty()) failed_[prefix] = who;
    }
  }
  post_match_changed();  // statuses held for it, run isolation and snapshots may be decided now
}
#endif

std::string believed_name(const RemoteIdentity& who, bool secure) {
  if (!secure || who.name.empty()) return who.name;
  if (!who.authenticated) return "";
  const bool claims_service =
      std::any_of(bus::kAllServiceNames.begin(), bus::kAllServiceNames.end(),
                  [&](std::string_view service) { return bus::is_instance_of(who.name, service); });
  if (!claims_service || who.certified == who.name) return who.name;
  return who.name + " (certificate " + (who.certified.empty() ? std::string("not its GUID's") : who.certified) + ")";
}

std::string Bus::participant_of(const InstanceHandle& remote_endpoint) const {
  return believed_name(identity_of(remote_endpoint), options_.secure());
}

RemoteIdentity Bus::identity_locked(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) const {
  const auto it = participants_.find(prefix);
  if (it == participants_.end()) return RemoteIdentity{};
  RemoteIdentity who = it->second;
  who.authenticated = authenticated_.count(prefix) > 0;
  who.authentication_failed = failed_.count(prefix) > 0;
  if (!who.authenticated) who.certified.clear();
  return who;
}

RemoteIdentity Bus::identity_of(const InstanceHandle& remote_endpoint) const {
  const auto guid = eprosima::fastrtps::rtps::iHandle2GUID(remote_endpoint);
  if (participant_ != nullptr && guid.guidPrefix == participant_->guid().guidPrefix) {  // our own endpoint
    return RemoteIdentity{name_, options_.run,      role_name(options_.role), "", process_started_ms(),
                          true,  options_.enclave()};
  }
  std::lock_guard<std::mutex> lock(participants_mutex_);
  return identity_locked(guid.guidPrefix);
}

std::vector<RemoteIdentity> Bus::foreign_services() const {
  std::vector<RemoteIdentity> out;
  std::lock_guard<std::mutex> lock(participants_mutex_);
  for (const auto& [prefix, announced] : participants_) {
    const RemoteIdentity who = identity_locked(prefix);
    if (options_.secure() && !who.authenticated) continue;
    if (who.role == role_name(Role::kService) && !who.run.empty() && who.run != options_.run) out.push_back(who);
  }
  return out;
}

std::vector<RemoteIdentity> Bus::discovered() const {
  std::vector<RemoteIdentity> out;
  std::lock_guard<std::mutex> lock(participants_mutex_);
  for (const auto& [prefix, announced] : participants_)
    if (!announced.run.empty()) out.push_back(identity_locked(prefix));
  for (const auto& [prefix, who] : failed_)
    if (participants_.count(prefix) == 0) out.push_back(who);
  return out;
}

std::string find_run(Bus& bus, EventQueue& events, std::string_view service, double timeout_s, double settle_ms) {
  using namespace std::chrono_literals;
  const int domain = bus.options().domain_id;
  const auto until =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  std::optional<Clock::time_point> settle;
  std::map<std::string, std::string> runs;  // run -> its hosts of `service`
  while (Clock::now() < until && !(settle && Clock::now() >= *settle)) {
    EventQueue::Event e;
    if (events.pop_until(std::min(until, Clock::now() + 20ms), e)) e();
    for (const auto& who : bus.discovered()) {
      if (who.name != service || who.role != role_name(Role::kService)) continue;
      std::string& hosts = runs[who.run];
      if (!who.host.empty() && hosts.find(who.host) == std::string::npos)
        hosts += (hosts.empty() ? "" : ", ") + who.host;
      if (!settle)
        settle = Clock::now() +
                 std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(settle_ms));
    }
  }
  if (runs.empty()) {
    throw std::runtime_error("no " + std::string(service) + " answered on domain " + std::to_string(domain) +
                             " within " + fmt::format("{:.1f}", timeout_s) + " s (none discovered)");
  }
  if (runs.size() > 1) {
    std::string list;
    for (const auto& [run, hosts] : runs)
      list += fmt::format("{}{}{}", list.empty() ? "" : "; ", run, hosts.empty() ? "" : " (" + hosts + ")");
    throw std::runtime_error("domain " + std::to_string(domain) + " carries several runs: " + list +
                             "; pick one with --run");
  }
  return runs.begin()->first;
}

std::string Bus::unreached_servers() const {
  std::string s;
  std::lock_guard<std::mutex> lock(participants_mutex_);
  const auto& servers = options_.network.discovery_servers;
  for (std::size_t id = 0; id < servers.size(); ++id) {
    if (participants_.count(discovery_server_prefix(static_cast<int>(id))) > 0) continue;
    s += (s.empty() ? "" : ", ") + ("discovery server " + std::to_string(id) + " at " + servers[id]);
  }
  return s;
}

int Endpoint::matches() const {
  std::lock_guard<std::mutex> lock(match_mutex_);
  return static_cast<int>(matched_.size());
}

std::string missing_peers(const std::vector<std::string>& expected, const std::vector<std::string>& matched) {
  std::string missing;
  for (const auto& want : expected) {
    if (std::find(matched.begin(), matched.end(), want) != matched.end()) continue;
    missing += (missing.empty() ? "" : ", ") + want;
  }
  return missing;
}

std::string Endpoint::missing_peers() const {
  std::vector<std::string> present;
  {
    std::lock_guard<std::mutex> lock(match_mutex_);
    for (const auto& h : matched_) present.push_back(bus_.participant_of(h));
  }
  return dds::missing_peers(expected_peers_, present);
}

void Endpoint::match_changed(const InstanceHandle& remote, int count_change) {
  {
    std::lock_guard<std::mutex> lock(match_mutex_);
    if (count_change > 0) {
      matched_.push_back(remote);
    } else if (count_change < 0) {
      const auto it = std::find(matched_.begin(), matched_.end(), remote);
      if (it != matched_.end()) matched_.erase(it);
    }
  }
  bus_.post_match_changed();
}

void Bus::post_match_changed() {
  events_.post([this] {
    if (match_handler_) match_handler_();
  });
}

void Bus::remove(const Endpoint& endpoint) {
  const auto it =
      std::find_if(endpoints_.begin(), endpoints_.end(), [&](const auto& e) { return e.get() == &endpoint; });
  if (it == endpoints_.end()) throw std::logic_error("Bus::remove: not an endpoint of this bus");
  endpoints_.erase(it);
}

bool Bus::all_matched() const {
  for (const auto& e : endpoints_)
    if (!e->matched()) return false;
  return true;
}

std::string Bus::unmatched() const {
  std::string s = unreached_servers();
  if (!s.empty()) s = "never reached " + s;
  for (const auto& e : endpoints_) {
    const std::string missing = e->missing_peers();
    if (missing.empty()) continue;
    if (!s.empty()) s += "; ";
    s += e->kind() + " " + e->topic() + ": waiting for " + missing;
  }
  return s;
}

std::uint64_t Bus::requested_deadline_misses() const {
  std::uint64_t n = 0;
  for (const auto& e : endpoints_)
    if (e->kind() == "reader") n += e->deadline_misses();
  return n;
}

std::uint64_t Bus::superseded_samples() const {
  std::uint64_t n = 0;
  for (const auto& e : endpoints_) n += e->superseded();
  return n;
}

std::uint64_t Bus::offered_deadline_misses() const {
  std::uint64_t n = 0;
  for (const auto& e : endpoints_)
    if (e->kind() == "writer") n += e->deadline_misses();
  return n;
}

}  // namespace fcs::dds
