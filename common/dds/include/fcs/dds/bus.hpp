// One DomainParticipant per service, with QoS from the FCS profile file, and typed readers and
// writers. Loop samples are handled on the listener thread that took them, under the service's
// lock (one thread wake-up per hop instead of two: the lockstep chain is five hops long); every
// other listener event (status samples, matches, deadline misses, liveliness) is posted to the
// service's EventQueue and runs on the service thread, under the same lock.
#pragma once

#include "fcs/dds/event_queue.hpp"
#include "fcs/dds/participant.hpp"
#include "fcs/dds/types.hpp"

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastrtps/config.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

namespace fcs::dds {

namespace fastdds = eprosima::fastdds::dds;
using InstanceHandle = eprosima::fastrtps::rtps::InstanceHandle_t;

// A default-valued fastddsgen sample. fastddsgen's default constructors re-register every type
// object each time (a lock and map look-ups per call); copying a prototype avoids that on the
// per-step path.
template <class Msg>
Msg blank() {
  static const Msg prototype;
  return prototype;
}

// The fastddsgen type an endpoint of T carries: T's (a plain type of fcs/bus/types.hpp), or T itself
// (a fastddsgen type, for tools that read the IDL's accessors directly).
template <class T, class = void>
struct WireOf {
  using type = typename DdsType<T>::Msg;
  static void to_wire(const T& s, type& m) { to_dds(s, m); }
  static void from_wire(const type& m, T& s) { from_dds(m, s); }
};
template <class T>
struct WireOf<T, std::void_t<typename PlainOf<T>::type>> {
  using type = T;
  static void to_wire(const T& s, type& m) { m = s; }
  static void from_wire(const type& m, T& s) { s = m; }
};

// What a change of a reader's liveliness status says of one writer: it became alive, it was lost
// (its lease lapsed, or it went away while alive), or nothing new -- a writer already lost being
// removed (its participant's lease ending later) is not a second loss.
enum class LivelinessTransition { kNone, kAlive, kLost };
LivelinessTransition liveliness_transition(int alive_count_change, int not_alive_count_change);

// Payloads that did not deserialize in this process (bad CDR), over every reader and topic.
std::uint64_t malformed_payloads();
namespace detail {
void count_malformed_payload();
}  // namespace detail

// The generated type support, hardened: fastcdr throws on a bad encapsulation or a short buffer,
// and Fast DDS 2.9's DataReader calls deserialize directly, so the exception would escape
// take_next_sample() on the listener thread and end the process on one rogue sample. Here it is a
// failed deserialization, which Fast DDS drops; the count is reported as rejected (malformed).
// Also malformed: a payload longer than the type's maximum serialized size (an oversized array or
// trailing bytes the generated code would ignore; with the shipped, preallocated reader histories
// Fast DDS already refuses those before deserializing) and a string longer than its IDL bound (the
// generated code would cut it silently: an oversized "left_elevon_and_then_some..." would arrive cut
// to 32 characters).
template <class Generated>
class CheckedPubSubType final : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      using Plain = typename PlainOf<typename Generated::type>::type;
      if (payload->length <= this->m_typeSize && strings_within_bounds<Plain>(payload->data, payload->length) &&
          Generated::deserialize(payload, data)) {
        return true;
      }
    } catch (const eprosima::fastcdr::exception::Exception&) {
    }
    detail::count_malformed_payload();
    return false;
  }
};

// Where the QoS profiles come from: FASTRTPS_DEFAULT_PROFILES_FILE when set (Fast DDS loads it
// itself), else the file named by config/services.yaml, loaded explicitly. Throws
// config::ConfigError when the file does not load or lacks one of the FCS profile names.
std::string load_qos_profiles(const std::string& configured_file);

// What a reader knows about a sample besides its value.
struct SampleMeta {
  Clock::time_point received;         // when the listener took it (for latency)
  InstanceHandle publication_handle;  // which writer sent it
};

class Bus;
class RawReader;
class RawWriter;
struct RawSample;
struct RawSampleInfo;
namespace detail {
// Fast DDS refused to create an endpoint: throws std::runtime_error saying so (with a keystore, the
// likely cause: the enclave's permissions).
[[noreturn]] void endpoint_refused(const Bus& bus, const char* kind, const char* topic_name);
}  // namespace detail

// Builds the type objects of every FCS topic type (fastddsgen's registerfcsTypes, once per process).
// Call it before the first DomainParticipant: Bus does, and so must anything else creating one.
void register_idl_type_objects();

// A non-owning reference to a callable, valid for the call it is passed to. A sample's handler goes
// to the inline runner through it: a std::function of the capturing lambda would allocate on the
// heap for every sample (its captures exceed the small-buffer size).
class FunctionRef {
 public:
  template <class F, class = std::enable_if_t<!std::is_same_v<std::decay_t<F>, FunctionRef>>>
  FunctionRef(F& f) : object_(&f), call_([](void* o) { (*static_cast<F*>(o))(); }) {}  // NOLINT: implicit on purpose
  void operator()() const { call_(object_); }

 private:
  void* object_;
  void (*call_)(void*);
};

// The expected services among the participants of an endpoint's matched remote endpoints that are
// missing ("controller, plant"; "" when all are there): a participant of another name -- a recorder,
// a rogue, "controllers" -- stands in for none.
std::string missing_peers(const std::vector<std::string>& expected, const std::vector<std::string>& matched);

// The name a participant is believed to have: the one it announced -- under security only once it
// authenticated ("" before, as for one not discovered), and the name of a service (or of an instance
// of one) only with that service's certificate; else "NAME (certificate CN)", which is no service's
// name, so that the writer checks reject what it writes in a service's name.
std::string believed_name(const RemoteIdentity& who, bool secure);

// Match bookkeeping shared by readers and writers. An endpoint counts as matched once it has
// matched an endpoint of every service it expects (by participant name), so a third participant
// on the domain -- a recorder, a rogue publisher -- can neither stand in for a service nor delay it.
class Endpoint {
 public:
  Endpoint(Bus& bus, std::string topic, std::string kind, std::vector<std::string> expected_peers)
      : bus_(bus), topic_(std::move(topic)), kind_(std::move(kind)), expected_peers_(std::move(expected_peers)) {}
  virtual ~Endpoint() = default;
  const std::string& topic() const { return topic_; }
  const std::string& kind() const { return kind_; }  // "reader" | "writer"
  // Remote endpoints matched now, whoever they belong to.
  int matches() const;
  // Every expected service has a matched endpoint.
  bool matched() const { return missing_peers().empty(); }
  // The expected services not matched yet, e.g. "controller, plant".
  std::string missing_peers() const;
  std::uint64_t deadline_misses() const { return deadline_misses_.load(); }
  // Readers with Dispatch::kInlineNewest: samples skipped because a newer one came with them.
  std::uint64_t superseded() const { return superseded_.load(); }

 protected:
  // From a listener: a remote endpoint (handle) matched (+1) or unmatched (-1).
  void match_changed(const InstanceHandle& remote, int count_change);

  Bus& bus_;
  std::string topic_;
  std::string kind_;
  std::vector<std::string> expected_peers_;
  mutable std::mutex match_mutex_;
  std::vector<InstanceHandle> matched_;
  std::atomic<std::uint64_t> deadline_misses_{0};
  std::atomic<std::uint64_t> superseded_{0};
};

// A writer of a topic whose samples are T: a plain type (fcs/bus/types.hpp), written as fastddsgen's,
// or a fastddsgen type.
template <class T>
class Writer final : public Endpoint, private fastdds::DataWriterListener {
 public:
  // ownership_strength: set when the profile has EXCLUSIVE ownership (fcs/virtual_command), else unused.
  Writer(Bus& bus, const char* topic, const char* profile, std::vector<std::string> expected_readers,
         std::uint32_t ownership_strength = 0);
  ~Writer() override;
  // The profile asks for EXCLUSIVE ownership (the writer of the highest strength owns the topic).
  bool exclusive_ownership() const;
  // False when DDS refuses the sample (logged by the caller).
  bool write(const T& sample) {
    if constexpr (std::is_same_v<typename WireOf<T>::type, T>) {
      return writer_->write(const_cast<T*>(&sample));
    } else {
      typename WireOf<T>::type m = blank<typename WireOf<T>::type>();
      WireOf<T>::to_wire(sample, m);
      return writer_->write(&m);
    }
  }
  // Waits until every matched reader acknowledged what was written; false on timeout.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout);
  // Deadline the writer offers (infinite: none), in seconds.
  double deadline_s() const;
  // Called on the service thread after each offered-deadline miss.
  void on_deadline_missed(std::function<void()> f) { deadline_handler_ = std::move(f); }

 private:
  void on_publication_matched(fastdds::DataWriter*, const fastdds::PublicationMatchedStatus& s) override;
  void on_offered_deadline_missed(fastdds::DataWriter*, const fastdds::OfferedDeadlineMissedStatus& s) override;
  void on_offered_incompatible_qos(fastdds::DataWriter*, const fastdds::OfferedIncompatibleQosStatus& s) override;

  fastdds::DataWriter* writer_ = nullptr;
  std::function<void()> deadline_handler_;
};

enum class Dispatch {
  kInline,        // on the listener thread, under the service lock (queued until the service runs)
  kInlineNewest,  // as kInline, but of the samples taken in one go only the newest is handled: a
                  // realtime stage that fell behind acts on the latest input, not on a backlog
  kQueued         // posted to the EventQueue
};

// A reader of a topic whose samples are T: a plain type, taken as fastddsgen's and converted, or a
// fastddsgen type.
template <class T>
class Reader final : public Endpoint, private fastdds::DataReaderListener {
 public:
  using Handler = std::function<void(const T&, const SampleMeta&)>;
  Reader(Bus& bus, const char* topic, const char* profile, std::vector<std::string> expected_writers, Dispatch dispatch,
         Handler handler);
  ~Reader() override;
  double deadline_s() const;
  // Called on the service thread after each requested-deadline miss.
  void on_deadline_missed(std::function<void()> f) { deadline_handler_ = std::move(f); }
  // Called on the service thread when a matched writer's liveliness changes (alive = false: lost).
  void on_liveliness_changed(std::function<void(const InstanceHandle&, bool alive)> f) {
    liveliness_handler_ = std::move(f);
  }

 private:
  void on_data_available(fastdds::DataReader* reader) override;
  void deliver(const T& sample, const SampleMeta& meta);
  void on_subscription_matched(fastdds::DataReader*, const fastdds::SubscriptionMatchedStatus& s) override;
  void on_requested_deadline_missed(fastdds::DataReader*, const fastdds::RequestedDeadlineMissedStatus& s) override;
  void on_liveliness_changed(fastdds::DataReader*, const fastdds::LivelinessChangedStatus& s) override;
  void on_requested_incompatible_qos(fastdds::DataReader*, const fastdds::RequestedIncompatibleQosStatus& s) override;

  Dispatch dispatch_;
  Handler handler_;
  fastdds::DataReader* reader_ = nullptr;
  std::function<void()> deadline_handler_;
  std::function<void(const InstanceHandle&, bool)> liveliness_handler_;
};

class Bus final : private fastdds::DomainParticipantListener {
 public:
  // Creates the participant (participant_qos: the fcs_participant profile, network options, run
  // identity) with its publisher and subscriber in the run's partition. The profiles must already be
  // loaded (load_qos_profiles); `adjust` may change the participant QoS first (a recorder's larger
  // receive buffers). Throws std::runtime_error.
  Bus(const ParticipantOptions& options, EventQueue& events,
      const std::function<void(fastdds::DomainParticipantQos&)>& adjust = {});
  ~Bus();
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  // expected_*: the services whose endpoints this one must match before the service is READY.
  template <class T>
  Writer<T>& writer(const char* topic, const char* profile, std::vector<std::string> expected_readers,
                    std::uint32_t ownership_strength = 0) {
    auto w = std::make_unique<Writer<T>>(*this, topic, profile, std::move(expected_readers), ownership_strength);
    Writer<T>& ref = *w;
    endpoints_.push_back(std::move(w));
    return ref;
  }
  template <class T>
  Reader<T>& reader(const char* topic, const char* profile, std::vector<std::string> expected_writers,
                    Dispatch dispatch, typename Reader<T>::Handler h) {
    auto r = std::make_unique<Reader<T>>(*this, topic, profile, std::move(expected_writers), dispatch, std::move(h));
    Reader<T>& ref = *r;
    endpoints_.push_back(std::move(r));
    return ref;
  }

  // Type-erased endpoints (fcs/service/raw.hpp): samples as their serialized bytes. A topic takes
  // typed or raw endpoints in one participant, not both (std::logic_error).
  RawWriter& raw_writer(const char* topic, const char* profile, std::vector<std::string> expected_readers,
                        std::uint32_t ownership_strength = 0, std::uint32_t max_size_bytes = 0);
  RawReader& raw_reader(const char* topic, const char* profile, std::vector<std::string> expected_writers,
                        std::function<void(const RawSample&, const RawSampleInfo&)> handler = {});

  // Deletes one endpoint of this bus (its DDS reader or writer); a reference to it dangles afterwards.
  void remove(const Endpoint& endpoint);

  // True when every endpoint has matched at least its expected number of peers.
  bool all_matched() const;
  // "reader fcs/reference: waiting for guidance; writer fcs/surface_command: waiting for plant".
  std::string unmatched() const;
  // The name of the participant an endpoint belongs to: ours, or a discovered one's as believed
  // (believed_name; "" if not discovered, or under security not authenticated yet).
  std::string participant_of(const InstanceHandle& remote_endpoint) const;
  // What the participant of an endpoint announced about itself (empty name if not discovered).
  RemoteIdentity identity_of(const InstanceHandle& remote_endpoint) const;
  // The discovered loop services of other runs than ours (another loop on the domain); under
  // security only those that authenticated: an announcement is no proof.
  std::vector<RemoteIdentity> foreign_services() const;
  // Every discovered participant that announced an identity (authenticated or not: see the fields),
  // and under security those whose authentication failed, though Fast DDS has dropped them.
  std::vector<RemoteIdentity> discovered() const;
  // Remote participants whose authentication failed (secure only).
  std::uint64_t authentications_failed() const { return authentications_failed_.load(); }
  // The configured discovery servers not discovered yet: "discovery server 0 at 10.0.0.1:11811" ("" if none).
  std::string unreached_servers() const;
  const ParticipantOptions& options() const { return options_; }
  // Narrows a bus that joined every run (kAnyRun) to `run`: its publisher and subscriber go into that
  // run's partitions. Before any endpoint is created (throws std::logic_error after).
  void set_run(const std::string& run);
  // Sum of the deadline misses of all readers (requested) or all writers (offered).
  std::uint64_t requested_deadline_misses() const;
  std::uint64_t offered_deadline_misses() const;
  std::uint64_t superseded_samples() const;
  // Called on the service thread whenever a match count changes.
  void on_match_changed(std::function<void()> f) { match_handler_ = std::move(f); }
  // Runs an inline handler: returns false when it could not run now (the reader then queues it).
  using InlineRunner = std::function<bool(FunctionRef)>;
  void set_inline_runner(InlineRunner runner) { inline_runner_ = std::move(runner); }
  bool run_inline(FunctionRef f) { return inline_runner_ && inline_runner_(f); }

  // Deletes every DDS entity; no listener runs afterwards. Idempotent.
  void shutdown();

  // For the endpoints.
  EventQueue& events() { return events_; }
  void post_match_changed();
  // The topic of that name, created with `type` the first time; `raw`: a RawTopicType.
  fastdds::Topic* topic(const char* name, const fastdds::TypeSupport& type, bool raw = false);
  fastdds::Publisher* publisher() { return publisher_; }
  fastdds::Subscriber* subscriber() { return subscriber_; }

 private:
  void on_participant_discovery(fastdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
#if HAVE_SECURITY
  void onParticipantAuthentication(fastdds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;
#endif
  // What `prefix` announced, with what its authentication proved (under participants_mutex_).
  RemoteIdentity identity_locked(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) const;

  EventQueue& events_;
  ParticipantOptions options_;
  const std::string& name_ = options_.name;  // this participant's
  mutable std::mutex participants_mutex_;
  std::map<eprosima::fastrtps::rtps::GuidPrefix_t, RemoteIdentity> participants_;  // discovered
  std::set<eprosima::fastrtps::rtps::GuidPrefix_t> authenticated_;                 // secure: authorized
  // Secure: participants whose authentication failed, kept after Fast DDS drops them.
  std::map<eprosima::fastrtps::rtps::GuidPrefix_t, RemoteIdentity> failed_;
  std::atomic<std::uint64_t> authentications_failed_{0};
  fastdds::DomainParticipant* participant_ = nullptr;
  fastdds::Publisher* publisher_ = nullptr;
  fastdds::Subscriber* subscriber_ = nullptr;
  struct TopicEntry {
    fastdds::Topic* topic;
    bool raw;
  };
  std::map<std::string, TopicEntry> topics_;
  std::vector<std::unique_ptr<Endpoint>> endpoints_;
  std::function<void()> match_handler_;
  InlineRunner inline_runner_;
};

// The run a tool acts on when --run is not given: `bus` joined every run (kAnyRun); the run of the
// `service` participants it discovers within timeout_s (then settle_ms more for others to show up),
// running `events` meanwhile. Throws std::runtime_error when there is none, or several runs (naming
// each with its hosts: pick one with --run). Its endpoints created afterwards then reach that run
// only (the only one there is, after set_run) and every participant already discovered.
std::string find_run(Bus& bus, EventQueue& events, std::string_view service, double timeout_s, double settle_ms);

}  // namespace fcs::dds

#include "fcs/dds/bus_impl.hpp"
