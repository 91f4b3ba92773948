// fcs-monitor: what the FCS bus says about the services and the surfaces, live or as one snapshot.
//
//   fcs-monitor [--domain N] [--once] [--json] [--services-config FILE] [--run ID] [network options]
//
// Joins the domain as participant "fcs-monitor" with the skeleton's Bus and QoS profiles and
// publishes nothing. It reads fcs/service_status (transient-local, liveliness lease), fcs/surface_health
// (transient-local), and the latest sample of fcs/surface_command, fcs/surface_state and
// fcs/aircraft_state.
//
// Each service's presence: "not_heard" (no status in this monitor's window: killed before it
// started, not discovered yet, or absent), "alive" (a recent status, its writer alive, a
// working state), "ended" (FINISHED, FAILED or STOPPED), "stale" (no status for
// monitor.stale_after_ms, its writer not declared lost yet) or "gone" (its writer's liveliness
// lapsed: the lease). Only "alive" is alive.
// Every sample is handled on the DDS listener thread under one lock and only the newest loop sample
// is kept, so that a 1 kHz loop queues no work ahead of a status on a busy machine.
// Loop latency: aircraft_state publish time (CLOCK_MONOTONIC, in the sample) to the monitor's
// reception of the surface_command of the same step (latest pair); per service, the processing time
// from its status.
//
// --once: print one snapshot monitor.discovery_s after the process started (joining the bus
// included), exit 0, or 3 when nothing of FCS was heard on the domain (the output says so). With
// --keystore it then waits, at most monitor.secure_wait_s more, until every participant it discovered
// (of the run, with --run) has authenticated and each authenticated service's status has arrived, and
// names those that never authenticated ("unauthenticated", and on stderr).
// Statuses and events count only from the service they name (under security: its certificate).
// Otherwise: redraw a table in place every monitor.refresh_period_ms until SIGINT/SIGTERM.
// --json: the snapshot (or each redraw) as JSON instead of a table. Values from the bus are printed
// exactly (the shortest text that reads back as the same double), times measured here to the
// microsecond (status_age_s) or nanosecond (latency_us).
// Exit status: 0; 1 cannot join the bus; 2 usage or config error; 3 (--once) nothing heard.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <deque>
#include <fmt/format.h>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>

#include "fcs/cli.hpp"
#include "fcs/config/services.hpp"
#include "fcs/dds/bus.hpp"
#include "fcs/dds/event_queue.hpp"
#include "fcs/dds/topics.hpp"
#include "fcs/io/json.hpp"
#include "fcs/node/samples.hpp"

namespace {

using namespace fcs::dds;
namespace msg = fcs::msg;
namespace node = fcs::node;
namespace bus = fcs::bus;
using fcs::condition_name;
using fcs::SurfaceCondition;

// --once on a domain where nothing of FCS was heard (no service status, no service participant).
constexpr int kNothingHeard = 3;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

// Surface names in SPEC §2 order; state names as every service logs them.
const auto& kSurfaces = fcs::kSurfaceNames;

const char* state_name(msg::ServiceState s) {
  return node::state_name(node::state_of(static_cast<bus::ServiceState>(s)));
}

const char* fault_name(msg::FaultType f) {
  switch (f) {
    case msg::FAULT_NONE:
      return "none";
    case msg::FAULT_STUCK:
      return "stuck";
    case msg::FAULT_HARDOVER:
      return "hardover";
    case msg::FAULT_FLOAT:
      return "float";
    case msg::FAULT_LOSS_OF_EFFECTIVENESS:
      return "loss_of_effectiveness";
    case msg::FAULT_BIAS:
      return "bias";
    case msg::FAULT_RATE_DEGRADATION:
      return "rate_degradation";
    case msg::FAULT_DEADZONE_GROWTH:
      return "deadzone_growth";
    case msg::FAULT_BACKLASH_GROWTH:
      return "backlash_growth";
    case msg::FAULT_OSCILLATION:
      return "oscillation";
  }
  return "invalid";
}

using fcs::io::json_string;

// How a service stands in this monitor's window, from its latest status and its status writer's
// liveliness: not heard from at all in the window (it may exist but not be discovered yet), alive,
// ended (its state is FINISHED, FAILED or STOPPED), stale (no status for stale_after, though its
// writer was not declared lost yet) or gone (its writer's liveliness lapsed: killed, frozen, cut off).
enum class Presence { kNotHeard, kAlive, kEnded, kStale, kGone };
const char* presence_name(Presence p) {
  switch (p) {
    case Presence::kNotHeard:
      return "not_heard";
    case Presence::kAlive:
      return "alive";
    case Presence::kEnded:
      return "ended";
    case Presence::kStale:
      return "stale";
    case Presence::kGone:
      return "gone";
  }
  return "?";
}

struct ServiceView {
  std::optional<msg::ServiceStatus> status;
  InstanceHandle writer;
  bool liveliness_lost = false;
  Clock::time_point last_received{};
};

// Numbers as precise as they are: a value from the bus in its shortest exact form (it reads back as
// the same double), a time measured here to the microsecond (s) or the nanosecond (us).
std::string exact(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }
std::string exact(std::optional<double> v) { return v ? exact(*v) : "null"; }
std::string fixed(double v, int decimals) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : "null"; }

class Monitor {
 public:
  Monitor(const ParticipantOptions& p, double stale_after_s, int events_shown, EventQueue& events)
      : stale_after_s_(stale_after_s), events_shown_(static_cast<std::size_t>(events_shown)), bus_(p, events) {
    // Every sample is handled on the listener thread that took it, under mutex_, and keeps only what
    // the snapshot shows: a 1 kHz loop cannot queue work ahead of a status, however busy the machine.
    bus_.set_inline_runner([this](FunctionRef handler) {
      std::lock_guard<std::mutex> lock(mutex_);
      handler();
      return true;
    });
    auto& status = bus_.reader<msg::ServiceStatus>(topic::kServiceStatus, profile::kStatusReader, {}, Dispatch::kInline,
                                                   [this](const msg::ServiceStatus& s, const SampleMeta& m) {
                                                     if (!speaks_for(s.service().to_string(), m)) return;
                                                     ServiceView& v = services_[s.service().to_string()];
                                                     v.status = s;
                                                     v.writer = m.publication_handle;
                                                     v.liveliness_lost = false;
                                                     v.last_received = m.received;
                                                   });
    status.on_liveliness_changed([this](const InstanceHandle& h, bool alive) {
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto& [name, v] : services_)
        if (v.writer == h) v.liveliness_lost = !alive;
    });
    bus_.reader<msg::SurfaceHealth>(
        topic::kSurfaceHealth, profile::kSurfaceKeyedReader, {}, Dispatch::kInline,
        [this](const msg::SurfaceHealth& h, const SampleMeta&) { health_[h.surface().to_string()] = h; });
    const char* loop = profile::loop_reader(Mode::kLockstep);  // no deadline: the monitor never complains
    bus_.reader<msg::SurfaceCommand>(topic::kSurfaceCommand, loop, {}, Dispatch::kInlineNewest,
                                     [this](const msg::SurfaceCommand& c, const SampleMeta& m) {
                                       command_ = c;
                                       const auto it = state_publish_ns_.find(c.step());
                                       if (it != state_publish_ns_.end())
                                         loop_latency_us_ = static_cast<double>(to_ns(m.received) - it->second) / 1e3;
                                     });
    bus_.reader<msg::SurfaceState>(topic::kSurfaceState, loop, {}, Dispatch::kInlineNewest,
                                   [this](const msg::SurfaceState& s, const SampleMeta&) { surface_state_ = s; });
    bus_.reader<msg::SurfaceDiagnosis>(topic::kSurfaceDiagnosis, loop, {}, Dispatch::kInlineNewest,
                                       [this](const msg::SurfaceDiagnosis& d, const SampleMeta&) { diagnosis_ = d; });
    bus_.reader<bus::Event>(topic::kEvent, profile::kEventReader, {}, Dispatch::kInline,
                            [this](const bus::Event& e, const SampleMeta& m) {
                              if (auto v = node::check_event(e)) return;  // counted by the services, not shown here
                              if (!speaks_for(e.source, m)) return;
                              events_.push_back(node::event_of(e));
                              while (events_.size() > events_shown_) events_.pop_front();
                            });
    bus_.reader<msg::AircraftState>(topic::kAircraftState, loop, {}, Dispatch::kInlineNewest,
                                    [this](const msg::AircraftState& a, const SampleMeta&) {
                                      aircraft_step_ = a.step();
                                      state_publish_ns_[a.step()] = a.publish_time_ns();
                                      while (state_publish_ns_.size() > 64)
                                        state_publish_ns_.erase(state_publish_ns_.begin());
                                    });
  }
  ~Monitor() { bus_.shutdown(); }

  // Secure --once: every participant discovered (of the run, with --run) has authenticated or failed
  // to, and each authenticated service's status has arrived; nothing left to wait for.
  bool settled() {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const RemoteIdentity& who : of_run(bus_.discovered())) {
      if (who.authentication_failed) continue;
      if (!who.authenticated) return false;
      if (who.role == role_name(Role::kService) && services_.count(believed_name(who, true)) == 0) return false;
    }
    return true;
  }

  // Participants discovered (of the run, with --run) that have not authenticated with this monitor:
  // "plant (run flight-1)". Under plain DDS: none.
  std::vector<std::string> unauthenticated() {
    std::vector<std::string> out;
    if (!bus_.options().secure()) return out;
    for (const RemoteIdentity& who : of_run(bus_.discovered()))
      if (!who.authenticated) out.push_back(who.name + " (run " + who.run + ")");
    return out;
  }

  // Nothing of FCS heard in the window: no status, no service participant.
  bool empty() {
    std::lock_guard<std::mutex> lock(mutex_);
    return services_.empty() && runs().empty();
  }

  std::string json(Clock::time_point now, int domain, double window_s) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::ostringstream o;
    o << "{\n  \"domain\": " << domain << ",\n  \"window_s\": " << fixed(window_s, 3)
      << ",\n  \"empty\": " << (services_.empty() && runs().empty() ? "true" : "false") << ",\n  \"runs\": {";
    bool first_run = true;
    for (const auto& [run, services] : runs()) {
      o << (first_run ? "" : ", ") << json_string(run) << ": " << json_string(services);
      first_run = false;
    }
    o << "},\n  \"unauthenticated\": [";
    const std::vector<std::string> never = unauthenticated_;
    for (std::size_t i = 0; i < never.size(); ++i) o << (i ? ", " : "") << json_string(never[i]);
    o << "],\n  \"rejected_statuses_and_events\": {";
    bool first_rejected = true;
    for (const auto& [name, n] : rejected_speakers_) {
      o << (first_rejected ? "" : ", ") << json_string(name) << ": " << n;
      first_rejected = false;
    }
    o << "},\n  \"services\": {";
    bool first = true;
    for (const std::string& name : service_names()) {
      const ServiceView& v = services_[name];
      const Presence p = presence(v, now);
      o << (first ? "\n" : ",\n") << "    " << json_string(name)
        << ": {\"alive\": " << (p == Presence::kAlive ? "true" : "false")
        << ", \"presence\": " << json_string(presence_name(p));
      first = false;
      if (!v.status) {
        o << ", \"state\": null}";
        continue;
      }
      const msg::ServiceStatus& s = *v.status;
      o << ", \"state\": " << json_string(state_name(s.state())) << ", \"mode\": " << json_string(s.mode().to_string())
        << ", \"liveliness_lost\": " << (v.liveliness_lost ? "true" : "false")
        << ", \"status_age_s\": " << fixed(std::chrono::duration<double>(now - v.last_received).count(), 6)
        << ", \"deadline_misses\": " << s.deadline_misses_requested() + s.deadline_misses_offered()
        << ", \"rejected_samples\": " << rejected(s) << ", \"steps_processed\": " << s.loop().steps_processed()
        << ", \"last_step\": " << s.loop().last_step()
        << ", \"processing_time_mean_us\": " << exact(s.loop().processing_time_mean_us())
        << ", \"processing_time_max_us\": " << exact(s.loop().processing_time_max_us())
        << ", \"detail\": " << json_string(s.detail().to_string()) << "}";
    }
    o << (first ? "},\n  \"surfaces\": {" : "\n  },\n  \"surfaces\": {");
    for (std::size_t i = 0; i < kSurfaces.size(); ++i) {
      const auto h = health_.find(std::string(kSurfaces[i]));
      const bool has = h != health_.end();
      o << (i == 0 ? "\n" : ",\n") << "    \"" << kSurfaces[i] << "\": {"
        << "\"command_rad\": " << exact(command_ ? std::optional<double>(command_->u()[i]) : std::nullopt)
        << ", \"position_rad\": "
        << exact(surface_state_ ? std::optional<double>(surface_state_->gamma()[i]) : std::nullopt)
        << ", \"fault\": " << (has ? json_string(fault_name(h->second.active_fault())) : "null")
        << ", \"fault_command_id\": " << (has ? std::to_string(h->second.fault_command_id()) : "null")
        << ", \"effectiveness\": " << exact(has ? std::optional<double>(h->second.effectiveness()) : std::nullopt)
        << ", \"failsafe\": " << (has ? (h->second.failsafe() ? "true" : "false") : "null")
        << ", \"health_detail\": " << (has ? json_string(h->second.detail().to_string()) : "null")
        << ", \"diagnosis\": " << (diagnosis_ ? json_string(condition_name(diagnosed(i))) : "null") << "}";
    }
    o << "\n  },\n  \"loop\": {\"aircraft_step\": " << (aircraft_step_ ? std::to_string(*aircraft_step_) : "null")
      << ", \"surface_command_step\": " << (command_ ? std::to_string(command_->step()) : "null")
      << ", \"surface_state_step\": " << (surface_state_ ? std::to_string(surface_state_->step()) : "null")
      << ", \"latency_us\": " << (loop_latency_us_ ? fixed(*loop_latency_us_, 3) : "null") << "},\n  \"events\": [";
    for (std::size_t i = 0; i < events_.size(); ++i) {
      const node::EventRecord& e = events_[i];
      o << (i ? ",\n    " : "\n    ") << "{\"id\": " << json_string(fcs::event_name(e.id))
        << ", \"severity\": " << json_string(fcs::severity_name(e.severity))
        << ", \"source\": " << json_string(e.source) << ", \"step\": " << e.step << ", \"surface\": "
        << (e.surface >= 0 ? json_string(std::string(kSurfaces[static_cast<std::size_t>(e.surface)])) : "null")
        << ", \"condition\": " << (e.condition.empty() ? "null" : json_string(e.condition))
        << ", \"text\": " << json_string(e.text) << "}";
    }
    o << (events_.empty() ? "]\n}\n" : "\n  ]\n}\n");
    return o.str();
  }

  std::string table(Clock::time_point now, int domain, double listened_s) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::ostringstream o;
    if (services_.empty() && runs().empty()) {
      o << "domain " << domain << ": no FCS service heard from in "
        << fmt::format("{:g}", std::round(listened_s * 10) / 10) << " s\n";
      return o.str();
    }
    for (const auto& [run, services] : runs()) o << "run " << run << ": " << services << "\n";
    if (!unauthenticated_.empty()) {
      std::string list;
      for (const auto& n : unauthenticated_) list += (list.empty() ? "" : ", ") + n;
      o << "never authenticated: " << list << "\n";
    }
    char line[256];
    std::snprintf(line, sizeof line, "%-18s %-5s %-18s %-9s %-9s %9s %9s %10s %12s %12s\n", "SERVICE", "ALIVE",
                  "PRESENCE", "STATE", "MODE", "DL_MISS", "REJECTED", "LAST_STEP", "PROC_MEAN_US", "PROC_MAX_US");
    o << line;
    for (const std::string& name : service_names()) {
      const ServiceView& v = services_[name];
      const Presence p = presence(v, now);
      std::string presence_text = presence_name(p);
      if (p == Presence::kNotHeard) presence_text = "not heard";
      if (p == Presence::kStale)
        presence_text = "stale " + fixed(std::chrono::duration<double>(now - v.last_received).count(), 1) + " s";
      if (!v.status) {
        std::snprintf(line, sizeof line, "%-18s %-5s %-18s\n", name.c_str(), "no", presence_text.c_str());
      } else {
        const msg::ServiceStatus& s = *v.status;
        std::snprintf(line, sizeof line, "%-18s %-5s %-18s %-9s %-9s %9llu %9llu %10lld %12.1f %12.1f\n", name.c_str(),
                      p == Presence::kAlive ? "yes" : "NO", presence_text.c_str(), state_name(s.state()),
                      s.mode().c_str(),
                      static_cast<unsigned long long>(s.deadline_misses_requested() + s.deadline_misses_offered()),
                      static_cast<unsigned long long>(rejected(s)), static_cast<long long>(s.loop().last_step()),
                      s.loop().processing_time_mean_us(), s.loop().processing_time_max_us());
      }
      o << line;
    }
    o << "\n";
    std::snprintf(line, sizeof line, "%-14s %12s %12s %-22s %6s %-8s %-22s\n", "SURFACE", "COMMAND_RAD", "POSITION_RAD",
                  "FAULT", "EFF", "FAILSAFE", "DIAGNOSIS");
    o << line;
    const auto cell = [](bool has, double v, int decimals) { return has ? fixed(v, decimals) : std::string("-"); };
    for (std::size_t i = 0; i < kSurfaces.size(); ++i) {
      const auto h = health_.find(std::string(kSurfaces[i]));
      const bool has = h != health_.end();
      std::snprintf(line, sizeof line, "%-14s %12s %12s %-22s %6s %-8s %-22s\n", std::string(kSurfaces[i]).c_str(),
                    cell(command_.has_value(), command_ ? command_->u()[i] : 0.0, 5).c_str(),
                    cell(surface_state_.has_value(), surface_state_ ? surface_state_->gamma()[i] : 0.0, 5).c_str(),
                    has ? fault_name(h->second.active_fault()) : "-",
                    cell(has, has ? h->second.effectiveness() : 0.0, 2).c_str(),
                    has ? (h->second.failsafe() ? "YES" : "no") : "-", diagnosis_ ? condition_name(diagnosed(i)) : "-");
      o << line;
    }
    o << "\nloop: aircraft_state step " << (aircraft_step_ ? std::to_string(*aircraft_step_) : "-")
      << ", surface_command step " << (command_ ? std::to_string(command_->step()) : "-") << ", latency "
      << (loop_latency_us_ ? fixed(*loop_latency_us_, 1) + " us" : "-") << "\n";
    if (!events_.empty()) o << "\nEVENTS (latest " << events_.size() << ")\n";
    for (const node::EventRecord& e : events_) {
      std::snprintf(line, sizeof line, "%-8s %-18s %-14s step %-7lld %s\n", fcs::severity_name(e.severity),
                    fcs::event_name(e.id), e.source.c_str(), static_cast<long long>(e.step), e.text.c_str());
      o << line;
    }
    return o.str();
  }

 private:
  // A status or event in the name of `service` counts only from that service's participant (under
  // security, the one holding its certificate); others are counted by the name they forged, and
  // the first of each is logged. A writer not discovered yet is not judged (see believed_name).
  bool speaks_for(const std::string& service, const SampleMeta& m) {
    const std::string writer = bus_.participant_of(m.publication_handle);
    if (writer.empty() || fcs::bus::is_instance_of(writer, service)) return true;
    if (rejected_speakers_[service]++ == 0)
      std::cerr << "fcs-monitor: rejected a status or event of " << service << " written by participant '" << writer
                << "'\n";
    return false;
  }

  Presence presence(const ServiceView& v, Clock::time_point now) const {
    if (!v.status) return Presence::kNotHeard;
    const auto s = v.status->state();
    if (s == msg::SERVICE_FAILED || s == msg::SERVICE_STOPPED || s == msg::SERVICE_FINISHED) return Presence::kEnded;
    if (v.liveliness_lost) return Presence::kGone;
    if (std::chrono::duration<double>(now - v.last_received).count() > stale_after_s_) return Presence::kStale;
    return Presence::kAlive;
  }

  std::vector<RemoteIdentity> of_run(std::vector<RemoteIdentity> all) const {
    const std::string& run = bus_.options().run;
    if (run == kAnyRun) return all;
    all.erase(std::remove_if(all.begin(), all.end(), [&](const RemoteIdentity& w) { return w.run != run; }), all.end());
    return all;
  }

  // The runs whose services are on the domain: run -> "plant@host, guidance@host, ...".
  std::map<std::string, std::string> runs() const {
    std::map<std::string, std::string> out;
    for (const RemoteIdentity& who : bus_.discovered()) {
      if (who.role != role_name(Role::kService)) continue;
      std::string& list = out[who.run];
      list += (list.empty() ? "" : ", ") + located_name(who);
    }
    return out;
  }

  static std::uint64_t rejected(const msg::ServiceStatus& s) {
    return s.rejected_non_finite() + s.rejected_out_of_range() + s.rejected_stale() + s.rejected_duplicate() +
           s.rejected_out_of_sequence() + s.rejected_malformed() + s.rejected_unexpected_writer();
  }
  SurfaceCondition diagnosed(std::size_t i) const { return static_cast<SurfaceCondition>(diagnosis_->condition()[i]); }
  // Nothing heard: none. Else the five services first, in bus order, then anything else that
  // published a status (fcs-fdir, the hot standby).
  std::vector<std::string> service_names() const {
    std::vector<std::string> names;
    if (services_.empty()) return names;
    for (const auto n : kServiceNames) names.emplace_back(n);
    for (const auto& [n, v] : services_)
      if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
    return names;
  }

  double stale_after_s_;
  std::size_t events_shown_;
  std::mutex mutex_;  // the listener threads write, the snapshot reads
  Bus bus_;
  std::map<std::string, ServiceView> services_;
  std::map<std::string, std::uint64_t> rejected_speakers_;  // service named -> samples not from it

 public:
  // The snapshot's list of participants that never authenticated (unauthenticated(), when it was taken).
  std::vector<std::string> unauthenticated_;
  std::map<std::string, msg::SurfaceHealth> health_;
  std::optional<msg::SurfaceCommand> command_;
  std::optional<msg::SurfaceState> surface_state_;
  std::optional<msg::SurfaceDiagnosis> diagnosis_;
  std::deque<node::EventRecord> events_;
  std::optional<long long> aircraft_step_;
  std::map<long long, std::int64_t> state_publish_ns_;
  std::optional<double> loop_latency_us_;
};

// Runs the queued handlers until `until` (or a signal).
void pump(EventQueue& events, Clock::time_point until) {
  EventQueue::Event e;
  while (!g_stop.load()) {
    const auto now = Clock::now();
    if (now >= until) break;
    const auto slice = std::min(until, now + std::chrono::milliseconds(50));
    if (events.pop_until(slice, e)) e();
  }
}

}  // namespace

int main(int argc, char** argv) {
  // --once answers discovery_s after the process started: joining the bus is part of the window.
  const auto started = Clock::now();
  CLI::App app{"fcs-monitor: services and surfaces of an FCS run, live or as one snapshot"};
  int domain = -1;
  bool once = false;
  bool as_json = false;
  std::string services_config = FCS_DEFAULT_SERVICES_CONFIG;
  // Every run on the domain, unless --run picks one.
  ParticipantOptions participant = participant_options("fcs-monitor", 0, Role::kObserver, kAnyRun);
  participant.identity = "monitor";  // its enclave in a keystore, unless --identity
  add_network_options(app, participant, true);
  app.add_option("--domain", domain, "DDS domain id (default: default_domain_id of the services config)")
      ->check(CLI::Range(0, 232));
  app.add_flag("--once", once,
               "print one snapshot monitor.discovery_s after starting, and exit (3: nothing of FCS heard)");
  app.add_flag("--json", as_json, "JSON instead of a table");
  app.add_option("--services-config", services_config, "services config (QoS profile file, monitor timing)");
  if (const auto code = fcs::tools::parse_command_line(app, argc, argv, "fcs-monitor")) return *code;

  fcs::config::ServicesConfig config;
  try {
    config = fcs::config::load_services_config(services_config);
    load_qos_profiles(config.qos_profiles_file);
    check_participant_options(participant);
  } catch (const std::exception& e) {
    std::cerr << "fcs-monitor: " << e.what() << "\n";
    return 2;
  }
  if (domain < 0) domain = config.default_domain_id;

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  EventQueue events;
  try {
    participant.domain_id = domain;
    Monitor monitor(participant, config.monitor.stale_after_ms / 1e3, config.monitor.events_shown, events);
    const double window_s = config.monitor.discovery_s;
    if (once) {
      const auto seconds = [](double s) {
        return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
      };
      pump(events, started + seconds(window_s));
      if (participant.secure()) {
        // Authentication handshakes may outlast the window: wait for them (and the statuses they
        // unlock), bounded, and name whoever never authenticated.
        const auto bound = Clock::now() + seconds(config.monitor.secure_wait_s);
        while (!g_stop.load() && Clock::now() < bound && !monitor.settled())
          pump(events, std::min(bound, Clock::now() + std::chrono::milliseconds(50)));
        monitor.unauthenticated_ = monitor.unauthenticated();
        if (!monitor.unauthenticated_.empty()) {
          std::string list;
          for (const auto& n : monitor.unauthenticated_) list += (list.empty() ? "" : ", ") + n;
          std::cerr << "fcs-monitor: never authenticated within "
                    << fmt::format("{:g}", window_s + config.monitor.secure_wait_s) << " s: " << list << "\n";
        }
      }
      const auto now = Clock::now();
      // Secured, the window is as long as the wait took.
      const double listened_s = participant.secure() ? std::chrono::duration<double>(now - started).count() : window_s;
      std::cout << (as_json ? monitor.json(now, domain, listened_s) : monitor.table(now, domain, listened_s))
                << std::flush;
      const bool empty = monitor.empty();
      if (empty)
        std::cerr << "fcs-monitor: domain " << domain << ": no FCS service heard from in " << window_s << " s\n";
      events.close();
      return empty ? kNothingHeard : 0;
    }
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(config.monitor.refresh_period_ms / 1e3));
    const bool tty = ::isatty(STDOUT_FILENO) == 1;
    auto next = Clock::now();
    while (!g_stop.load()) {
      pump(events, next);
      if (g_stop.load()) break;
      const auto now = Clock::now();
      // Secured, the window is as long as the wait took.
      const double listened_s = participant.secure() ? std::chrono::duration<double>(now - started).count() : window_s;
      std::string frame = as_json ? monitor.json(now, domain, listened_s) : monitor.table(now, domain, listened_s);
      if (tty) std::cout << "\x1b[H\x1b[2J";  // home, clear
      std::cout << "fcs-monitor: domain " << domain << "\n" << frame << std::flush;
      next += period;
      if (next < now) next = now + period;
    }
    events.close();
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "fcs-monitor: " << e.what() << "\n";
    events.close();
    return 1;
  }
}
