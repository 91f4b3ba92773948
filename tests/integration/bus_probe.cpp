// fcs-test-bus-probe: a third participant on an FCS domain, for the integration tests.
//   rogue: fcs/aircraft_state (to follow the run) -> NaN and out-of-range samples for the current
//          step on every loop topic (the services must reject them all and run on unchanged)
//   watch: fcs/surface_health, fcs/service_status -> one line per sample on stdout
#include "fcs/config/loader.hpp"
#include "fcs/config/services.hpp"
#include "fcs/service/bus.hpp"
#include "fcs/service/service.hpp"
#include "fcs/service/topics.hpp"
#include "fcs/service/translate.hpp"
#include "fcs/trace.hpp"

#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <limits>
#include <thread>

namespace fcs::service {
namespace {

using namespace std::chrono_literals;

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }

struct ProbeOptions {
  int domain = 0;
  std::string scenario;
  double duration_s = 0.0;
  double period_ms = 0.0;
};

// Runs queued listener events until `until` or a stop signal.
void pump(EventQueue& events, Clock::time_point until) {
  while (!g_stop && Clock::now() < until) {
    EventQueue::Event e;
    if (events.pop_until(std::min(until, Clock::now() + 50ms), e)) e();
  }
}

// Payloads that no CDR reader can decode (an encapsulation kind that does not exist), under the
// loop types' own names: what reaches the readers' deserialize is garbage.
template <class Generated>
class GarbagePubSubType final : public Generated {
 public:
  bool serialize(void*, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    static const unsigned char garbage[] = {0x7f, 0x7f, 0x00, 0x00, 0xde, 0xad, 0xbe, 0xef};
    std::memcpy(payload->data, garbage, sizeof garbage);
    payload->length = sizeof garbage;
    payload->encapsulation = 0x7f7f;
    return true;
  }
};

// A raw participant (the services' transport profile) writing garbage payloads on two loop topics.
class GarbagePublisher {
 public:
  explicit GarbagePublisher(int domain) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    dds::DomainParticipantQos qos;
    factory->get_participant_qos_from_profile(profile::kParticipant, qos);
    qos.name("rogue-malformed");
    participant_ = factory->create_participant(static_cast<dds::DomainId_t>(domain), qos);
    if (participant_ == nullptr) throw std::runtime_error("rogue-malformed: cannot create a participant");
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    add<GarbagePubSubType<msg::AircraftStatePubSubType>>(topic::kAircraftState);
    add<GarbagePubSubType<msg::SurfaceCommandPubSubType>>(topic::kSurfaceCommand);
  }
  ~GarbagePublisher() {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  GarbagePublisher(const GarbagePublisher&) = delete;
  GarbagePublisher& operator=(const GarbagePublisher&) = delete;
  // One garbage sample on each topic; returns how many were written.
  int publish() {
    int n = 0;
    for (dds::DataWriter* w : writers_) {
      char unused = 0;
      if (w->write(&unused)) ++n;
    }
    return n;
  }

 private:
  template <class Type>
  void add(const char* topic_name) {
    dds::TypeSupport type(new Type());
    type.register_type(participant_);
    dds::Topic* t = participant_->create_topic(topic_name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    dds::DataWriterQos wq;
    publisher_->get_datawriter_qos_from_profile(profile::loop_writer(Mode::kLockstep), wq);
    dds::DataWriter* w = t ? publisher_->create_datawriter(t, wq) : nullptr;
    if (w == nullptr) throw std::runtime_error(std::string("rogue-malformed: cannot write ") + topic_name);
    writers_.push_back(w);
  }
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  std::vector<dds::DataWriter*> writers_;
};

int rogue(const ProbeOptions& o, const Scenario& scenario) {
  EventQueue events;
  Bus bus("rogue", o.domain, events);
  const char* profile = profile::loop_writer(Mode::kLockstep);
  auto& states = bus.writer<msg::AircraftState>(topic::kAircraftState, profile, {});
  auto& references = bus.writer<msg::Reference>(topic::kReference, profile, {});
  auto& commands = bus.writer<msg::VirtualCommand>(topic::kVirtualCommand, profile, {});
  auto& surface_commands = bus.writer<msg::SurfaceCommand>(topic::kSurfaceCommand, profile, {});
  auto& surface_states = bus.writer<msg::SurfaceState>(topic::kSurfaceState, profile, {});
  std::atomic<std::int64_t> current_step{-1};
  bus.reader<msg::AircraftState>(topic::kAircraftState, profile::loop_reader(Mode::kLockstep), {}, Dispatch::kInline,
                                 [&](const msg::AircraftState& x, const SampleMeta&) { current_step = x.step(); });
  bus.set_inline_runner([](const std::function<void()>& f) {
    f();
    return true;
  });
  GarbagePublisher garbage(o.domain);

  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.duration_s));
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(o.period_ms));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::uint64_t published = 0, malformed = 0;
  for (std::uint64_t round = 0; !g_stop && Clock::now() < deadline; ++round) {
    std::this_thread::sleep_for(period);
    const std::int64_t k = current_step.load();
    if (k < 0) continue;  // the run has not started
    // Odd rounds: non-finite; even rounds: finite but beyond every plausibility bound. Both carry
    // the step the run is on now (and its exact sim time), so only the value checks stop them.
    const bool non_finite = round % 2 == 1;
    const double t = step_time(k, scenario.step_s);
    const double bad = non_finite ? (round % 4 == 1 ? nan : inf) : 1e6;
    StateVector x = StateVector::Zero();
    x[1] = bad;
    AxisVector r = AxisVector::Zero();
    r[2] = bad;
    AxisVector v = AxisVector::Constant(bad);
    SurfaceVector u = SurfaceVector::Constant(bad);
    AllocationResult a;
    a.u = u;
    ControllerDiagnostics diag;
    bool ok = states.write(make_aircraft_state(k, t, x, to_ns(Clock::now())));
    ok = references.write(make_reference(k, t, r)) && ok;
    ok = commands.write(make_virtual_command(k, t, v, diag)) && ok;
    ok = surface_commands.write(make_surface_command(k, t, a)) && ok;
    ok = surface_states.write(make_surface_state(k, t, u, false)) && ok;
    if (ok) published += 5;
    malformed += static_cast<std::uint64_t>(garbage.publish());
    EventQueue::Event e;
    while (events.pop_until(Clock::now(), e)) e();
  }
  std::printf("rogue: published %llu bad samples and %llu malformed payloads\n",
              static_cast<unsigned long long>(published), static_cast<unsigned long long>(malformed));
  std::fflush(stdout);
  return published > 0 ? 0 : 1;
}

// rogue-fault: one FaultCommand with a NaN loss-of-effectiveness factor on left_elevon, published
// straight on the bus (fcs-fault would refuse it); actuator_bank must refuse and count it.
int rogue_fault(const ProbeOptions& o) {
  EventQueue events;
  Bus bus("rogue-fault", o.domain, events);
  auto& writer = bus.writer<msg::FaultCommand>(topic::kFaultCommand, profile::kSurfaceKeyedWriter, {});
  FaultSpec f;
  f.type = FaultType::kLossOfEffectiveness;
  f.factor = std::numeric_limits<double>::quiet_NaN();
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.duration_s));
  while (writer.matches() == 0 && Clock::now() < until) pump(events, Clock::now() + 50ms);
  const bool ok = writer.write(make_fault_command("left_elevon", 4242, false, f)) && writer.matches() > 0;
  writer.wait_for_acknowledgments(2000ms);
  std::printf("rogue-fault: published %d NaN fault command\n", ok ? 1 : 0);
  std::fflush(stdout);
  bus.shutdown();
  events.close();
  return ok ? 0 : 1;
}

int watch(const ProbeOptions& o) {
  EventQueue events;
  Bus bus("watch", o.domain, events);
  bus.reader<msg::SurfaceHealth>(
      topic::kSurfaceHealth, profile::kSurfaceKeyedReader, {}, Dispatch::kQueued,
      [](const msg::SurfaceHealth& h, const SampleMeta&) {
        std::printf("surface_health %s step=%lld failsafe=%d position_rad=%.17g failsafe_position_rad=%.17g detail=%s\n",
                    h.surface().c_str(), static_cast<long long>(h.step()), h.failsafe() ? 1 : 0, h.position_rad(),
                    h.failsafe_position_rad(), h.detail().c_str());
        std::fflush(stdout);
      });
  bus.reader<msg::ServiceStatus>(
      topic::kServiceStatus, profile::kStatusReader, {}, Dispatch::kQueued,
      [](const msg::ServiceStatus& s, const SampleMeta&) {
        std::printf("service_status %s %s rejected=%llu deadline_misses=%llu detail=%s\n", s.service().c_str(),
                    state_name(s.state()),
                    static_cast<unsigned long long>(rejected_total(s)),
                    static_cast<unsigned long long>(s.deadline_misses_requested() + s.deadline_misses_offered()),
                    s.detail().c_str());
        std::fflush(stdout);
      });
  pump(events, Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.duration_s)));
  bus.shutdown();
  events.close();
  return 0;
}

}  // namespace
}  // namespace fcs::service

int main(int argc, char** argv) {
  using namespace fcs::service;
  CLI::App app{"fcs-test-bus-probe: a rogue publisher or a watcher on an FCS domain (integration tests)"};
  app.require_subcommand(1);
  ProbeOptions o;
  auto* rogue_cmd = app.add_subcommand("rogue", "publish NaN/Inf and out-of-range samples on every loop topic");
  auto* watch_cmd = app.add_subcommand("watch", "print surface_health and service_status samples");
  auto* rogue_fault_cmd = app.add_subcommand("rogue-fault", "publish a NaN fault command (actuator_bank must refuse it)");
  for (auto* c : {rogue_cmd, watch_cmd, rogue_fault_cmd}) {
    c->add_option("--domain", o.domain, "DDS domain id")->required();
    c->add_option("--scenario", o.scenario, "scenario YAML (its services config names the QoS profiles)")->required();
    c->add_option("--duration-s", o.duration_s, "how long to run (s)")->required();
  }
  rogue_cmd->add_option("--period-ms", o.period_ms, "time between bursts (ms)")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  try {
    const fcs::Scenario scenario = fcs::config::load_scenario(o.scenario);
    const auto services = fcs::config::load_services_config(fcs::config::default_services_config_path(o.scenario));
    load_qos_profiles(services.qos_profiles_file);
    if (rogue_fault_cmd->parsed()) return rogue_fault(o);
    return rogue_cmd->parsed() ? rogue(o, scenario) : watch(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs-test-bus-probe: %s\n", e.what());
    return 2;
  }
}
