// fcs-test-bus-probe: extra participants on an FCS domain, for the integration tests.
//   hostile: stands in for fcs-guidance (same references, bit for bit) and, at a few steps, holds the
//            loop before answering: while every stage waits for r_k it sends one table of hostile
//            samples -- topic x kind -- on every topic a service reads, then answers and the run goes
//            on. The loop is paused, so each reader's last accepted step is known, and each sample's
//            verdict is too: the probe prints the expected rejection count per service, topic and
//            kind (test_rogue_publisher.sh compares them with the services' logs and counters).
//   rogue-fault: one NaN fault command (actuator_bank must refuse it)
//   watch: fcs/surface_health, fcs/service_status, fcs/event -> one line per sample on stdout, with
//          reception times (and the last fcs/surface_command's, for the fail-safe timing)
#include "fcs/config/loader.hpp"
#include "fcs/config/services.hpp"
#include "fcs/dds/bus.hpp"
#include "fcs/dds/raw.hpp"
#include "fcs/dds/topics.hpp"
#include "fcs/dds/type_support.hpp"
#include "fcs/node/guidance.hpp"
#include "fcs/node/samples.hpp"
#include "fcs/reference.hpp"
#include "fcs/service/service.hpp"
#include "fcs/trace.hpp"

#include <CLI/CLI.hpp>
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <thread>
#include <tuple>

namespace fcs::dds {
namespace {

using namespace std::chrono_literals;
using bus::kRejectionKinds;
using bus::Rejection;
using bus::rejection_name;
using bus::topic_readers;
using eprosima::fastrtps::rtps::SerializedPayload_t;

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }

struct ProbeOptions {
  int domain = 0;
  std::string scenario;
  std::string services_config;
  double duration_s = 0.0;
  std::vector<std::int64_t> burst_steps;
  double settle_ms = 30.0;
};

// Runs queued listener events until `until` or a stop signal.
void pump(EventQueue& events, Clock::time_point until) {
  while (!g_stop && Clock::now() < until) {
    EventQueue::Event e;
    if (events.pop_until(std::min(until, Clock::now() + 50ms), e)) e();
  }
}

// ------------------------------------------------------------------ raw payloads

// What a raw writer sends: the whole serialized payload (4-byte encapsulation header included), and
// for keyed types the sample the instance key is taken from.
template <class T>
struct RawSample {
  std::vector<unsigned char> bytes;
  T key_source;
};

// Room for oversized payloads (a string beyond its IDL bound) beside the type's own maximum.
constexpr std::uint32_t kMaxProbePayloadBytes = 4096;

// A sample as the generated type support serializes it.
template <class T>
std::vector<unsigned char> cdr_of(const T& sample) {
  typename DdsType<typename PlainOf<T>::type>::PubSub type;
  T copy = sample;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&copy)());
  if (!type.serialize(&copy, &payload)) throw std::runtime_error("cannot serialize a sample");
  return std::vector<unsigned char>(payload.data, payload.data + payload.length);
}

// A payload written field by field (for what the generated code cannot produce: oversized strings).
std::vector<unsigned char> manual_cdr(const std::function<void(eprosima::fastcdr::Cdr&)>& body) {
  std::vector<char> buffer(4096);
  eprosima::fastcdr::FastBuffer fb(buffer.data(), buffer.size());
  eprosima::fastcdr::Cdr cdr(fb, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  body(cdr);
  return std::vector<unsigned char>(buffer.begin(),
                                    buffer.begin() + static_cast<std::ptrdiff_t>(cdr.getSerializedDataLength()));
}

// An encapsulation kind that does not exist: no CDR reader can decode it.
std::vector<unsigned char> garbage_cdr() { return {0x7f, 0x7f, 0x00, 0x00, 0xde, 0xad, 0xbe, 0xef}; }

// The probe's participants reach every run on the domain (the default partition and fcs.run.*).
ParticipantOptions probe_participant(const std::string& name, int domain) {
  return participant_options(name, domain, Role::kTool, kAnyRun);
}

// One participant of a given name writing raw payloads (its name decides who it passes for).
class RawParticipant {
 public:
  RawParticipant(int domain, const std::string& name) : name_(name), bus_(probe_participant(name, domain), events_) {
    events_.close();  // the bus's match and discovery notices are not acted on: dropped
  }
  ~RawParticipant() { bus_.shutdown(); }
  RawParticipant(const RawParticipant&) = delete;
  RawParticipant& operator=(const RawParticipant&) = delete;

  // ownership_strength: for a profile with EXCLUSIVE ownership (fcs/virtual_command).
  void add(const char* topic_name, const char* writer_profile, std::uint32_t ownership_strength = 0) {
    writers_[topic_name] = &bus_.raw_writer(topic_name, writer_profile, {}, ownership_strength, kMaxProbePayloadBytes);
  }
  void remove(const char* topic_name) {
    const auto it = writers_.find(topic_name);
    if (it == writers_.end()) return;
    bus_.remove(*it->second);
    writers_.erase(it);
  }
  template <class T>
  bool write(const char* topic_name, const RawSample<T>& sample) {
    const auto it = writers_.find(topic_name);
    if (it == writers_.end()) throw std::runtime_error(name_ + " has no writer on " + topic_name);
    return it->second->write(dds::RawSample{sample.bytes, cdr_of(sample.key_source)});
  }
  template <class T>
  bool write(const char* topic_name, const T& sample) {
    return write(topic_name, RawSample<T>{cdr_of(sample), sample});
  }
  // The writers of the topics in `readers` matched at least that many readers each, within `timeout`.
  bool wait_matched(const std::map<std::string, int>& readers, Clock::duration timeout) const {
    const auto until = Clock::now() + timeout;
    for (;;) {
      bool all = true;
      for (const auto& [topic_name, w] : writers_) {
        const auto want = readers.find(topic_name);
        if (want != readers.end()) all = all && w->matches() >= want->second;
      }
      if (all) return true;
      if (Clock::now() > until) return false;
      std::this_thread::sleep_for(10ms);
    }
  }
  bool wait_acknowledged() const {
    bool ok = true;
    for (const auto& [topic_name, w] : writers_) ok = w->wait_for_acknowledgments(2s) && ok;
    return ok;
  }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  EventQueue events_;
  Bus bus_;
  std::map<std::string, RawWriter*> writers_;
};

// ------------------------------------------------------------------ the hostile table

// Who reads what in lockstep (topics.hpp), and whether the reader is the plant (whose gates also
// refuse any step beyond the latest published state).
std::vector<std::string> readers_of(const char* topic_name) {
  if (std::strcmp(topic_name, topic::kServiceStatus) == 0) {
    return std::vector<std::string>(kServiceNames.begin(), kServiceNames.end());
  }
  if (std::strcmp(topic_name, topic::kFaultCommand) == 0) return {std::string(name::kActuatorBank)};
  return topic_readers(topic_name, Mode::kLockstep);
}

// Expected rejections: (service, topic, kind) -> count.
using Key = std::tuple<std::string, std::string, std::string>;

class Expectations {
 public:
  void add(const std::string& service, const char* topic_name, Rejection r) {
    ++counts_[Key{service, topic_name, rejection_name(r)}];
  }
  void print() const {
    std::map<std::pair<std::string, std::string>, std::uint64_t> totals;
    for (const auto& [k, n] : counts_) {
      std::printf("expect %s %s %s %llu\n", std::get<0>(k).c_str(), std::get<1>(k).c_str(), std::get<2>(k).c_str(),
                  static_cast<unsigned long long>(n));
      totals[{std::get<0>(k), std::get<2>(k)}] += n;
    }
    for (std::string_view s : kServiceNames) {
      for (int i = 0; i < kRejectionKinds; ++i) {
        const char* kind = rejection_name(static_cast<Rejection>(i));
        const auto it = totals.find({std::string(s), kind});
        std::printf("expect-total %s %s %llu\n", std::string(s).c_str(), kind,
                    static_cast<unsigned long long>(it == totals.end() ? 0 : it->second));
      }
    }
    std::fflush(stdout);
  }

 private:
  std::map<Key, std::uint64_t> counts_;
};

// A plain sample as fastddsgen's type, as a foreign writer puts it on the bus.
template <class T>
typename DdsType<T>::Msg wire(const T& plain) {
  typename DdsType<T>::Msg m = blank<typename DdsType<T>::Msg>();
  to_dds(plain, m);
  return m;
}

msg::FaultCommand make_fault_command(const std::string& surface, std::uint64_t id, bool clear, const FaultSpec& f) {
  return wire(node::fault_command_sample(surface, id, clear, f));
}

// A loop sample of `topic_name` for `step` at `t_s` with every main value `value` (x, r, v, u, gamma).
template <class T>
T loop_sample(std::int64_t step, double t_s, double value);
template <>
msg::AircraftState loop_sample(std::int64_t step, double t_s, double value) {
  bus::AircraftState x = node::state_sample(step, t_s, StateVector::Constant(value));
  x.publish_time_ns = to_ns(Clock::now());
  return wire(x);
}
template <>
msg::Reference loop_sample(std::int64_t step, double t_s, double value) {
  bus::Reference r;
  r.step = step;
  r.sim_time_s = t_s;
  r.r = to_array<kAxes>(AxisVector::Constant(value));
  return wire(r);
}
template <>
msg::VirtualCommand loop_sample(std::int64_t step, double t_s, double value) {
  return wire(node::virtual_command_sample(step, t_s, AxisVector::Constant(value), ControllerDiagnostics{},
                                           AxisVector::Zero()));
}
template <>
msg::SurfaceCommand loop_sample(std::int64_t step, double t_s, double value) {
  AllocationResult a;
  a.u = SurfaceVector::Constant(value);
  return wire(node::surface_command_sample(step, t_s, a, node::Lineage{}));
}
template <>
msg::SurfaceState loop_sample(std::int64_t step, double t_s, double value) {
  return wire(node::surface_state_sample(step, t_s, SurfaceVector::Constant(value), false, node::Lineage{}));
}

class Hostile {
 public:
  Hostile(int domain, const Scenario& scenario) : scenario_(scenario), steps_(scenario.steps()), dt_(scenario.step_s) {
    const char* loop = profile::loop_writer(Mode::kLockstep);
    // Each producer's name, passing for it (its samples reach the value and step checks) ...
    impostors_.emplace(std::string(name::kPlant), std::make_unique<RawParticipant>(domain, std::string(name::kPlant)));
    for (const char* t : kLoopTopics) {
      const std::string producer(loop_topic_producer(t));
      if (impostors_.count(producer) == 0)
        impostors_.emplace(producer, std::make_unique<RawParticipant>(domain, producer));
    }
    impostors_.at(std::string(name::kPlant))->add(topic::kAircraftState, loop);
    impostors_.at(std::string(name::kPlant))->add(topic::kServiceStatus, profile::kStatusWriter);
    impostors_.at(std::string(name::kGuidance))->add(topic::kReference, loop);
    impostors_.at(std::string(name::kAllocator))->add(topic::kSurfaceCommand, loop);
    impostors_.at(std::string(name::kActuatorBank))->add(topic::kSurfaceState, loop);
    // ... and a second publisher under its own name on every topic.
    rogue_ = std::make_unique<RawParticipant>(domain, "rogue");
    rogue_->add(topic::kAircraftState, loop);
    rogue_->add(topic::kReference, loop);
    rogue_->add(topic::kSurfaceCommand, loop);
    rogue_->add(topic::kSurfaceState, loop);
    rogue_->add(topic::kFaultCommand, profile::kSurfaceKeyedWriter);
    rogue_->add(topic::kServiceStatus, profile::kStatusWriter);
  }

  // Every writer matched every reader of its topic.
  bool wait_matched(Clock::duration timeout) const {
    std::map<std::string, int> readers;
    for (const char* t : {topic::kAircraftState, topic::kReference, topic::kVirtualCommand, topic::kSurfaceCommand,
                          topic::kSurfaceState, topic::kFaultCommand, topic::kServiceStatus}) {
      readers[t] = static_cast<int>(readers_of(t).size());
    }
    bool ok = rogue_->wait_matched(readers, timeout);
    for (const auto& [n, p] : impostors_) ok = p->wait_matched(readers, timeout) && ok;
    return ok;
  }
  bool wait_matched(RawParticipant& p, const char* topic_name, Clock::duration timeout) const {
    return p.wait_matched({{topic_name, static_cast<int>(readers_of(topic_name).size())}}, timeout);
  }

  // One round of the table while the loop waits for r_k: every loop stage has accepted step k-1
  // and the readers of aircraft_state step k.
  void burst(std::int64_t k) {
    loop_rows<msg::AircraftState>(topic::kAircraftState, k);
    loop_rows<msg::Reference>(topic::kReference, k - 1);
    command_rows(k - 1);
    loop_rows<msg::SurfaceCommand>(topic::kSurfaceCommand, k - 1);
    loop_rows<msg::SurfaceState>(topic::kSurfaceState, k - 1);
    fault_rows();
    status_rows();
    bool acked = rogue_->wait_acknowledged();
    for (const auto& [n, p] : impostors_) acked = p->wait_acknowledged() && acked;
    if (!acked) throw std::runtime_error("hostile samples not acknowledged by every reader within 2 s");
    ++bursts_;
  }

  int bursts() const { return bursts_; }
  std::uint64_t sent() const { return sent_; }
  const Expectations& expectations() const { return expect_; }

 private:
  static constexpr const char* kLoopTopics[] = {topic::kAircraftState, topic::kReference, topic::kVirtualCommand,
                                                topic::kSurfaceCommand, topic::kSurfaceState};

  // fcs/virtual_command has EXCLUSIVE ownership (the hot-standby controller): a reader takes the
  // samples of the strongest live writer only, so a writer weaker than the controller is dropped by
  // DDS before any check. To reach the service's checks the hostile writers outrank it -- first the
  // impostor, then the rogue -- and are deleted after the burst, which gives the topic back to
  // fcs-controller before it publishes v_k.
  void command_rows(std::int64_t last) {
    const char* tv = topic::kVirtualCommand;
    RawParticipant& producer = *impostors_.at(std::string(name::kController));
    // The topic's own EXCLUSIVE profile: a writer must ask for the readers' ownership kind to match them.
    const char* profile = profile::loop_writer(tv, Mode::kLockstep);
    try {
      producer.add(tv, profile, 1000000);
      if (!wait_matched(producer, tv, 5s))
        throw std::runtime_error("impostor controller not matched on " + std::string(tv));
      loop_rows<msg::VirtualCommand>(tv, last, Part::kProducer);
      if (!producer.wait_acknowledged()) throw std::runtime_error("impostor controller samples not acknowledged");
      rogue_->add(tv, profile, 2000000);
      if (!wait_matched(*rogue_, tv, 5s)) throw std::runtime_error("rogue not matched on " + std::string(tv));
      loop_rows<msg::VirtualCommand>(tv, last, Part::kRogue);
      if (!rogue_->wait_acknowledged()) throw std::runtime_error("rogue samples not acknowledged");
    } catch (...) {
      producer.remove(tv);
      rogue_->remove(tv);
      throw;
    }
    producer.remove(tv);
    rogue_->remove(tv);
  }

  void expect(const char* topic_name, Rejection r, Rejection at_plant) {
    for (const auto& s : readers_of(topic_name)) expect_.add(s, topic_name, s == name::kPlant ? at_plant : r);
  }
  void expect(const char* topic_name, Rejection r) { expect(topic_name, r, r); }
  // A payload that does not deserialize on a keyed topic (fault_command, service_status) is counted
  // once per deserialization Fast DDS attempts: a reader in another process deserializes it twice
  // (to compute the instance key, which our writers do not send inline, and again at the take), a
  // reader in this process (the stand-in guidance) once. Measured, and stated here as it is.
  void expect_keyed_malformed(const char* topic_name) {
    for (const auto& s : readers_of(topic_name)) {
      expect_.add(s, topic_name, Rejection::kMalformed);
      if (s != name::kGuidance) expect_.add(s, topic_name, Rejection::kMalformed);
    }
  }
  template <class T>
  void send(RawParticipant& p, const char* topic_name, const T& sample) {
    if (!p.write(topic_name, sample)) throw std::runtime_error(p.name() + ": write on " + topic_name + " failed");
    ++sent_;
  }
  template <class T>
  void send_raw(RawParticipant& p, const char* topic_name, RawSample<T> sample) {
    if (!p.write(topic_name, std::move(sample)))
      throw std::runtime_error(p.name() + ": raw write on " + topic_name + " failed");
    ++sent_;
  }
  double t(std::int64_t step) const { return step_time(step, dt_); }

  // The loop-topic rows; `last` is the step every reader of the topic accepted last. The producer's
  // impostor sends its part first, then the rogue.
  enum class Part { kProducer, kRogue, kBoth };
  template <class T>
  void loop_rows(const char* topic_name, std::int64_t last, Part part = Part::kBoth) {
    RawParticipant& producer = *impostors_.at(std::string(loop_topic_producer(topic_name)));
    const std::int64_t next = last + 1;
    const double plausible = 0.01;  // would pass every value check: only the step, time or writer gives it away
    if (part == Part::kRogue) return rogue_rows<T>(topic_name, next, plausible);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    // kind: NaN, Inf, out of range
    send(producer, topic_name, loop_sample<T>(next, t(next), nan));
    expect(topic_name, Rejection::kNonFinite);
    send(producer, topic_name, loop_sample<T>(next, t(next), -inf));
    expect(topic_name, Rejection::kNonFinite);
    send(producer, topic_name, loop_sample<T>(next, t(next), 1e6));
    expect(topic_name, Rejection::kOutOfRange);
    // kind: wrong step (outside the run, negative), wrong time for the step
    send(producer, topic_name, loop_sample<T>(steps_, t(steps_), plausible));
    expect(topic_name, Rejection::kOutOfRange);
    send(producer, topic_name, loop_sample<T>(-1, t(0), plausible));
    expect(topic_name, Rejection::kOutOfRange);
    send(producer, topic_name, loop_sample<T>(next, t(next) + 0.5 * dt_, plausible));
    expect(topic_name, Rejection::kOutOfRange);
    // kind: duplicate, reordered (older than the last accepted), out of sequence (a step skipped;
    // at the plant that step's state does not exist yet: out of range)
    send(producer, topic_name, loop_sample<T>(last, t(last), plausible));
    expect(topic_name, Rejection::kDuplicate);
    send(producer, topic_name, loop_sample<T>(last - 1, t(last - 1), plausible));
    expect(topic_name, Rejection::kStale);
    send(producer, topic_name, loop_sample<T>(next + 1, t(next + 1), plausible));
    expect(topic_name, Rejection::kOutOfSequence, Rejection::kOutOfRange);
    // Not sent: a payload longer than the type's maximum serialized size (an oversized array). Fast
    // DDS's reader history, preallocated at that size, refuses it before any service code runs
    // ("Change payload size ... larger than the history payload size", RTPS_READER_HISTORY) and never
    // acknowledges it, so a reliable writer of one stalls on it. Nothing is applied, nothing counted.
    if (part == Part::kBoth) rogue_rows<T>(topic_name, next, plausible);
  }
  template <class T>
  void rogue_rows(const char* topic_name, std::int64_t next, double plausible) {
    // kind: a payload that is not CDR at all
    send_raw(*rogue_, topic_name, RawSample<T>{garbage_cdr(), T{}});
    expect(topic_name, Rejection::kMalformed);
    // kind: a second publisher -- the next step, right time, plausible values, another participant
    send(*rogue_, topic_name, loop_sample<T>(next, t(next), plausible));
    expect(topic_name, Rejection::kUnexpectedWriter);
  }

  // fcs/fault_command (anyone may write it, so only the content decides): each on its own surface
  // (keep-last 1 per surface), every one refused by actuator_bank.
  void fault_rows() {
    const char* tc = topic::kFaultCommand;
    FaultSpec f;
    f.type = FaultType::kLossOfEffectiveness;
    f.factor = std::numeric_limits<double>::quiet_NaN();
    send(*rogue_, tc, make_fault_command("left_elevon", 9001, false, f));
    expect(tc, Rejection::kNonFinite);
    f = FaultSpec{};
    f.type = FaultType::kBias;
    f.bias_rad = std::numeric_limits<double>::infinity();
    send(*rogue_, tc, make_fault_command("right_elevon", 9002, false, f));
    expect(tc, Rejection::kNonFinite);
    f = FaultSpec{};
    f.type = FaultType::kLossOfEffectiveness;
    f.factor = 1.5;
    send(*rogue_, tc, make_fault_command("pitch_flap", 9003, false, f));
    expect(tc, Rejection::kOutOfRange);
    f = FaultSpec{};
    f.type = FaultType::kStuck;
    f.angle_rad = 2.0;  // beyond left_amt's 60 deg
    send(*rogue_, tc, make_fault_command("left_amt", 9004, false, f));
    expect(tc, Rejection::kOutOfRange);
    f = FaultSpec{};
    f.type = FaultType::kFloat;
    msg::FaultCommand undefined = make_fault_command("right_amt", 9005, false, f);
    undefined.type(static_cast<msg::FaultType>(99));
    send(*rogue_, tc, undefined);
    expect(tc, Rejection::kOutOfRange);
    send(*rogue_, tc, make_fault_command("wing", 9006, false, f));
    expect(tc, Rejection::kOutOfRange);
    // Not sent: an oversized surface name. The payload then exceeds the type's maximum size (the
    // other fields are fixed), which Fast DDS refuses as above. Bounded strings that still fit are
    // checked by the services (CheckedPubSubType): see the service_status row below.
    msg::FaultCommand key = blank<msg::FaultCommand>();
    key.surface("garbage");
    send_raw(*rogue_, tc, RawSample<msg::FaultCommand>{garbage_cdr(), key});
    expect_keyed_malformed(tc);
  }

  // fcs/service_status: only a service speaks for itself.
  void status_rows() {
    const char* ts = topic::kServiceStatus;
    msg::ServiceStatus s = blank<msg::ServiceStatus>();
    s.mode("lockstep");
    // a second publisher announcing the end of the run for the plant
    s.service(std::string(name::kPlant));
    s.state(msg::SERVICE_FINISHED);
    s.detail("rogue: the run is over");
    send(*rogue_, ts, s);
    expect(ts, Rejection::kUnexpectedWriter);
    // a service nobody knows
    s.service("autopilot");
    s.state(msg::SERVICE_RUNNING);
    send(*rogue_, ts, s);
    expect(ts, Rejection::kOutOfRange);
    // the plant's own name, in a state the IDL does not define
    s.service(std::string(name::kPlant));
    s.state(static_cast<msg::ServiceState>(99));
    send(*impostors_.at(std::string(name::kPlant)), ts, s);
    expect(ts, Rejection::kOutOfRange);
    // an oversized service name (40 characters for a string<32>)
    msg::ServiceStatus key = blank<msg::ServiceStatus>();
    key.service("oversized");
    send_raw(*rogue_, ts,
             RawSample<msg::ServiceStatus>{manual_cdr([](eprosima::fastcdr::Cdr& c) {
                                             c << std::string("plant") + std::string(35, 'x');
                                             c << std::uint32_t{msg::SERVICE_FINISHED} << std::string("lockstep");
                                             for (int i = 0; i < 9; ++i) c << std::uint64_t{0};
                                             c << std::uint64_t{0} << std::int64_t{-1} << 0.0 << 0.0 << 0.0;
                                             c << std::string("oversized");
                                           }),
                                           key});
    expect_keyed_malformed(ts);
    key.service("garbage");
    send_raw(*rogue_, ts, RawSample<msg::ServiceStatus>{garbage_cdr(), key});
    expect_keyed_malformed(ts);
  }

  const Scenario& scenario_;
  std::int64_t steps_;
  double dt_;
  std::map<std::string, std::unique_ptr<RawParticipant>> impostors_;
  std::unique_ptr<RawParticipant> rogue_;
  Expectations expect_;
  int bursts_ = 0;
  std::uint64_t sent_ = 0;
};

// The guidance service's ports (the bus table's), answered by HostileGuidance below.
class DeferredGuidanceNode final : public node::LoopNode {
 public:
  DeferredGuidanceNode(const Scenario& s, Mode mode, const node::NodeSettings& settings, node::NodeIo& io,
                       std::function<void(const bus::AircraftState&, node::TimePoint)> on_state)
      : LoopNode(std::string(name::kGuidance), s, mode, settings, io) {
    ports_.input<bus::AircraftState>(topic::kAircraftState, std::move(on_state));
    ports_.output(topic::kReference, publish_reference);
    enable_parameters();
  }
  std::function<void(const bus::Reference&)> publish_reference;
};

// fcs-guidance's job, bit for bit (services/guidance/main.cpp), except that at the burst steps the
// reference waits until the hostile table has been sent and acknowledged: the loop holds at step k.
class HostileGuidance final : public service::Service {
 public:
  HostileGuidance(service::RunContext ctx, EventQueue& events, Hostile& hostile, std::set<std::int64_t> bursts,
                  double settle_ms)
      : Service(name::kGuidance, std::move(ctx), events),
        hostile_(hostile),
        bursts_(std::move(bursts)),
        settle_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(settle_ms))),
        guidance_(scenario_, mode_, settings_, *this),
        ports_(scenario_, mode_, settings_, *this,
               [this](const bus::AircraftState& x, node::TimePoint received) { on_state(x, received); }),
        state_gate_(scenario_.steps(), scenario_.step_s, mode_ == Mode::kLockstep) {
    attach(ports_);
    worker_ = std::thread([this] { work(); });
  }
  ~HostileGuidance() override {
    {
      std::lock_guard<std::mutex> lock(worker_mutex_);
      quit_ = true;
    }
    worker_cv_.notify_all();
    worker_.join();
  }
  std::string failure() const {
    std::lock_guard<std::mutex> lock(worker_mutex_);
    return failure_;
  }

 private:
  void on_state(const bus::AircraftState& x, node::TimePoint received) {
    // The step discipline of GuidanceNode, here because the answer may be deferred past a burst.
    if (auto v = state_gate_.check(x.step, x.sim_time_s)) return reject(topic::kAircraftState, *v);
    state_gate_.accept(x.step);
    if (bursts_.count(x.step) == 0) return answer(x.step, received);
    // Not on this (listener) thread: the readers of this process must keep taking samples, the
    // hostile ones included, while the burst waits for their acknowledgement.
    std::lock_guard<std::mutex> lock(worker_mutex_);
    pending_.emplace_back(x.step, received);
    worker_cv_.notify_all();
  }

  void answer(std::int64_t k, Clock::time_point received) {
    const bus::Reference r =
        guidance_.reference_for(node::state_sample(k, step_time(k, scenario_.step_s), StateVector::Zero()));
    ports_.publish_reference(r);
    output(k, r.sim_time_s, received);
  }

  void work() {
    for (;;) {
      std::pair<std::int64_t, Clock::time_point> job;
      {
        std::unique_lock<std::mutex> lock(worker_mutex_);
        worker_cv_.wait(lock, [this] { return quit_ || !pending_.empty(); });
        if (quit_) return;
        job = pending_.front();
        pending_.erase(pending_.begin());
      }
      const std::int64_t k = job.first;
      try {
        std::this_thread::sleep_for(settle_);  // x_k and gamma_{k-1} reach every reader
        if (!hostile_.wait_matched(5s)) throw std::runtime_error("hostile writers not matched to every reader");
        hostile_.burst(k);
        std::this_thread::sleep_for(settle_);  // and every listener has handled them
        spdlog::info("guidance: hostile burst {} at step {} sent", hostile_.bursts(), k);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(worker_mutex_);
        failure_ = e.what();
        spdlog::error("hostile burst at step {}: {}", k, e.what());
      }
      // The answer goes out on the service thread, under the service's lock.
      events_.post([this, job] { answer(job.first, job.second); });
    }
  }

  Hostile& hostile_;
  std::set<std::int64_t> bursts_;
  Clock::duration settle_;
  node::GuidanceNode guidance_;
  DeferredGuidanceNode ports_;
  node::StepGate state_gate_;
  mutable std::mutex worker_mutex_;
  std::condition_variable worker_cv_;
  std::vector<std::pair<std::int64_t, Clock::time_point>> pending_;
  bool quit_ = false;
  std::string failure_;
  std::thread worker_;
};

int hostile(const ProbeOptions& o, const Scenario& scenario, const config::ServicesConfig& services) {
  for (std::int64_t k : o.burst_steps) {
    if (k < 2 || k + 2 >= scenario.steps()) {
      throw config::ConfigError("--burst-steps: " + std::to_string(k) + " outside [2, " +
                                std::to_string(scenario.steps() - 3) + "]");
    }
  }
  auto logger = spdlog::stderr_logger_mt("guidance");
  logger->set_pattern("%Y-%m-%d %H:%M:%S.%e %n %l: %v");
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);

  SignalWatcher signals;
  Hostile table(o.domain, scenario);
  service::RunContext ctx;
  ctx.scenario = scenario;
  ctx.config = services;
  ctx.options.scenario_path = o.scenario;
  ctx.options.domain_id = o.domain;
  ctx.options.mode = Mode::kLockstep;
  EventQueue events;
  int code = node::exit_code::kFailed;
  std::string failure;
  {
    HostileGuidance g(std::move(ctx), events, table, std::set<std::int64_t>(o.burst_steps.begin(), o.burst_steps.end()),
                      o.settle_ms);
    signals.deliver_to(events, [&g](int) { g_stop = true; });
    code = g.run();
    signals.stop_delivering();
    failure = g.failure();
  }
  std::printf("hostile: %d bursts, %llu hostile samples sent\n", table.bursts(),
              static_cast<unsigned long long>(table.sent()));
  table.expectations().print();
  if (!failure.empty()) {
    std::fprintf(stderr, "fcs-test-bus-probe: %s\n", failure.c_str());
    return node::exit_code::kFailed;
  }
  if (table.bursts() != static_cast<int>(o.burst_steps.size())) {
    std::fprintf(stderr, "fcs-test-bus-probe: %d of %zu bursts sent\n", table.bursts(), o.burst_steps.size());
    return node::exit_code::kFailed;
  }
  return code;
}

// rogue-fault: one FaultCommand with a NaN loss-of-effectiveness factor on left_elevon, published
// straight on the bus (fcs-fault would refuse it); actuator_bank must refuse and count it.
int rogue_fault(const ProbeOptions& o) {
  EventQueue events;
  Bus bus(probe_participant("rogue-fault", o.domain), events);
  auto& writer = bus.writer<msg::FaultCommand>(topic::kFaultCommand, profile::kSurfaceKeyedWriter, {});
  FaultSpec f;
  f.type = FaultType::kLossOfEffectiveness;
  f.factor = std::numeric_limits<double>::quiet_NaN();
  const auto until =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.duration_s));
  while (writer.matches() == 0 && Clock::now() < until) pump(events, Clock::now() + 50ms);
  const bool ok = writer.write(make_fault_command("left_elevon", 4242, false, f)) && writer.matches() > 0;
  writer.wait_for_acknowledgments(2000ms);
  std::printf("rogue-fault: published %d NaN fault command\n", ok ? 1 : 0);
  std::fflush(stdout);
  bus.shutdown();
  events.close();
  return ok ? 0 : 1;
}

// A reception time on the wall clock (ns since the epoch), for scripts that time their signals with
// bash's EPOCHREALTIME.
long long wall_ns_of(Clock::time_point received) {
  const auto wall = std::chrono::system_clock::now() - (Clock::now() - received);
  return static_cast<long long>(std::chrono::duration_cast<std::chrono::nanoseconds>(wall.time_since_epoch()).count());
}

int watch(const ProbeOptions& o) {
  EventQueue events;
  Bus bus(probe_participant("watch", o.domain), events);
  // Each line carries its reception time (recv_ns on CLOCK_MONOTONIC, recv_wall_ns on the wall clock)
  // and, for surface_health, when the last surface command was received (last_command_ns, 0: none
  // yet): timing read off the bus.
  std::int64_t last_command_ns = 0;
  bus.reader<msg::SurfaceCommand>(topic::kSurfaceCommand, profile::recorder_reader(topic::kSurfaceCommand), {},
                                  Dispatch::kQueued, [&](const msg::SurfaceCommand&, const SampleMeta& meta) {
                                    last_command_ns = std::max(last_command_ns, to_ns(meta.received));
                                  });
  bus.reader<msg::SurfaceHealth>(
      topic::kSurfaceHealth, profile::kSurfaceKeyedReader, {}, Dispatch::kQueued,
      [&](const msg::SurfaceHealth& h, const SampleMeta& meta) {
        std::printf(
            "surface_health %s step=%lld failsafe=%d position_rad=%.17g failsafe_position_rad=%.17g recv_ns=%lld "
            "last_command_ns=%lld recv_wall_ns=%lld detail=%s\n",
            h.surface().c_str(), static_cast<long long>(h.step()), h.failsafe() ? 1 : 0, h.position_rad(),
            h.failsafe_position_rad(), static_cast<long long>(to_ns(meta.received)),
            static_cast<long long>(last_command_ns), wall_ns_of(meta.received), h.detail().c_str());
        std::fflush(stdout);
      });
  bus.reader<bus::ServiceStatus>(
      topic::kServiceStatus, profile::kStatusReader, {}, Dispatch::kQueued,
      [](const bus::ServiceStatus& s, const SampleMeta& meta) {
        std::printf("service_status %s %s rejected=%llu deadline_misses=%llu steps=%llu recv_wall_ns=%lld detail=%s\n",
                    s.service.c_str(), node::state_name(node::state_of(s.state)),
                    static_cast<unsigned long long>(node::rejected_total(s)),
                    static_cast<unsigned long long>(s.deadline_misses_requested + s.deadline_misses_offered),
                    static_cast<unsigned long long>(s.loop.steps_processed), wall_ns_of(meta.received),
                    s.detail.c_str());
        std::fflush(stdout);
      });
  bus.reader<msg::Event>(
      topic::kEvent, profile::kEventReader, {}, Dispatch::kQueued, [](const msg::Event& e, const SampleMeta& meta) {
        std::printf("event %s source=%s step=%lld condition=%s recv_ns=%lld recv_wall_ns=%lld text=%s\n",
                    fcs::event_name(static_cast<fcs::EventId>(e.id())), e.source().c_str(),
                    static_cast<long long>(e.step()), e.condition().c_str(),
                    static_cast<long long>(to_ns(meta.received)), wall_ns_of(meta.received), e.text().c_str());
        std::fflush(stdout);
      });
  pump(events, Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.duration_s)));
  bus.shutdown();
  events.close();
  return 0;
}

}  // namespace
}  // namespace fcs::dds

int main(int argc, char** argv) {
  using namespace fcs::dds;
  CLI::App app{"fcs-test-bus-probe: hostile participants or a watcher on an FCS domain (integration tests)"};
  app.require_subcommand(1);
  ProbeOptions o;
  auto* hostile_cmd = app.add_subcommand(
      "hostile", "stand in for fcs-guidance and, at --burst-steps, send every hostile sample kind on every topic");
  auto* watch_cmd = app.add_subcommand("watch", "print surface_health, service_status and event samples");
  auto* rogue_fault_cmd =
      app.add_subcommand("rogue-fault", "publish a NaN fault command (actuator_bank must refuse it)");
  for (auto* c : {hostile_cmd, watch_cmd, rogue_fault_cmd}) {
    c->add_option("--domain", o.domain, "DDS domain id")->required();
    c->add_option("--scenario", o.scenario, "scenario YAML (its services config names the QoS profiles)")->required();
    c->add_option("--services-config", o.services_config, "services YAML (default: next to the scenario's directory)");
  }
  for (auto* c : {watch_cmd, rogue_fault_cmd})
    c->add_option("--duration-s", o.duration_s, "how long to run (s)")->required();
  hostile_cmd->add_option("--burst-steps", o.burst_steps, "steps at which the loop is held and the table sent")
      ->required()
      ->delimiter(',');
  hostile_cmd->add_option("--settle-ms", o.settle_ms, "wait before and after each burst (ms)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    const fcs::Scenario scenario = fcs::config::load_scenario(o.scenario);
    if (o.services_config.empty()) o.services_config = fcs::config::default_services_config_path(o.scenario);
    const auto services = fcs::config::load_services_config(o.services_config);
    load_qos_profiles(services.qos_profiles_file);
    if (hostile_cmd->parsed()) return hostile(o, scenario, services);
    std::signal(SIGINT, on_stop_signal);
    std::signal(SIGTERM, on_stop_signal);
    if (rogue_fault_cmd->parsed()) return rogue_fault(o);
    return watch(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs-test-bus-probe: %s\n", e.what());
    return 2;
  }
}
