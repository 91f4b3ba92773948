#include "fcs/service/service.hpp"

#include "fcs/config/node_settings.hpp"
#include "fcs/node/samples.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <optional>
#include <type_traits>

namespace fcs::service {

namespace {

std::chrono::milliseconds ms(double v) { return std::chrono::milliseconds(static_cast<std::int64_t>(v)); }

ParticipantOptions participant_options(std::string_view name, const ServiceOptions& o) {
  ParticipantOptions p = o.participant;
  p.name = std::string(name);
  p.domain_id = o.domain_id;
  p.role = dds::Role::kService;
  return p;
}

}  // namespace

const char* state_name(bus::ServiceState s) { return node::state_name(node::state_of(s)); }

namespace {

bus::SampleLimits sample_limits(const config::ServicesConfig& c) {
  return {c.limits.angle_abs_max_rad, c.limits.rate_abs_max_rad_s, c.limits.angular_acceleration_abs_max_rad_s2};
}

// The step a sample carries, for the log of a failed write (-1: a type without one).
template <class T>
auto step_of(const T& s, int) -> decltype(std::int64_t{s.step}) {
  return s.step;
}
template <class T>
std::int64_t step_of(const T&, long) {
  return -1;
}

bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

// An event speaks for the service it names as its source: only that service's participant may
// write it (under security, the participant with that service's certificate). A writer not
// discovered yet ("") is not judged: under security a matched writer always is.
std::optional<Verdict> check_event_source(const bus::Event& e, const std::string& writer) {
  if (writer.empty() || writer == e.source) return std::nullopt;
  return Verdict{Rejection::kUnexpectedWriter, "event of " + e.source + " written by participant '" + writer + "'"};
}

// The topics every service writes and reads itself (the skeleton, not the node).
bool skeleton_topic(std::string_view topic_name) {
  return topic_name == topic::kServiceStatus || topic_name == topic::kEvent;
}

}  // namespace

Service::Service(std::string_view name, RunContext ctx, EventQueue& events)
    : name_(name),
      ctx_(std::move(ctx)),
      scenario_(ctx_.scenario),
      config_(ctx_.config),
      settings_(config::node_settings(ctx_.config, ctx_.options.standby_controller)),
      mode_(ctx_.options.mode),
      events_(events),
      bus_(participant_options(name, ctx_.options), events),
      peer_watch_(
          std::string(name), [this](const InstanceHandle& h) { return bus_.participant_of(h); },
          ctx_.config.silence_confirm_ms, [this](const Verdict& v) { reject(topic::kServiceStatus, v); }),
      isolation_(ctx_.options.domain_id, dds::process_started_ms()) {
  limits_ = sample_limits(config_);
  // service_status is transient-local: a late reader still gets the latest status, so nobody waits for it.
  const bus::TopicInfo& status = bus::topic_info(topic::kServiceStatus);
  status_writer_ = &bus_.writer<bus::ServiceStatus>(status.name, status.writer_profile(mode_), {});
  // Events are transient-local too (kept for late readers): nobody is waited for.
  const bus::TopicInfo& events_topic = bus::topic_info(topic::kEvent);
  event_writer_ = &bus_.writer<bus::Event>(events_topic.name, events_topic.writer_profile(mode_), {});
  auto& status_reader =
      bus_.reader<bus::ServiceStatus>(status.name, status.reader_profile(mode_), {}, Dispatch::kQueued,
                                      [this](const bus::ServiceStatus& s, const SampleMeta& meta) {
                                        if (auto v = bus::check_values(s, limits_))
                                          return reject(topic::kServiceStatus, *v);
                                        on_status_sample(s, meta);
                                      });
  status_reader.on_liveliness_changed([this](const InstanceHandle& handle, bool alive) {
    if (!done_) peer_watch_.on_liveliness(handle, alive, Clock::now());
  });
  bus_.on_match_changed([this] {
    // A participant's discovery also comes this way: statuses held for it can be believed now.
    for (const bus::ServiceStatus& s : peer_watch_.retry_undiscovered()) handle_peer_status(s);
    check_other_runs();
    if (!done_) check_ready();
  });
  bus_.set_inline_runner([this](dds::FunctionRef handler) {
    std::lock_guard<std::mutex> lock(mutex_);
    // Before run() the service may still be under construction: the reader queues the sample.
    if (!running_) return false;
    if (done_) return true;  // finished: samples are dropped
    try {
      handler();
    } catch (const std::exception& e) {
      // Not into Fast DDS's listener thread: the service fails cleanly instead.
      finish(exit_code::kFailed, std::string("handling a sample failed: ") + e.what());
    }
    if (done_) events_.post([] {});  // wake the service thread so that it ends
    return true;
  });
  started_ = Clock::now();
  spdlog::info("{} on domain {} in {} mode, run {}; scenario {} ({} steps of {} s)", name_, ctx_.options.domain_id,
               mode_name(mode_), bus_.options().run, scenario_.name, scenario_.steps(), scenario_.step_s);
  publish_status();
}

Service::~Service() {
  bus_.shutdown();
  events_.close();
}

void Service::check_other_runs() {
  if (done_) return;
  const std::vector<RemoteIdentity> others = bus_.foreign_services();
  const bool running = state_ != node::ServiceState::kStarting && state_ != node::ServiceState::kReady;
  const RunIsolation::Decision d = isolation_.on_discovery(others, running);
  if (d.refuse) return finish(exit_code::kConfig, *d.refuse);
  for (const auto& o : d.newly_seen) {
    spdlog::warn("ignoring {} of run {}: another loop on domain {} (its samples are in another partition)",
                 dds::located_name(o), o.run, ctx_.options.domain_id);
  }
}

Clock::time_point Service::next_wake(Clock::time_point match_deadline) const {
  Clock::time_point wake = next_status_;
  if (!ready_) wake = std::min(wake, match_deadline);
  if (auto w = next_wakeup()) wake = std::min(wake, *w);
  if (auto s = peer_watch_.next_confirmation()) wake = std::min(wake, *s);
  return wake;
}

int Service::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  running_ = true;
  const auto status_period = ms(config_.status_period_ms);
  const auto match_deadline = node::after_ms(started_, config_.match_timeout_s * 1e3);
  next_status_ = Clock::now() + status_period;
  check_ready();
  while (!done_) {
    const Clock::time_point wake = next_wake(match_deadline);
    EventQueue::Event event;
    lock.unlock();
    const bool got = events_.pop_until(wake, event);
    lock.lock();
    if (got) event();
    if (done_) break;
    const Clock::time_point now = Clock::now();
    confirm_silences(now);
    if (done_) break;
    if (auto w = next_wakeup(); w && now >= *w) on_wakeup(now);
    if (done_) break;
    if (!ready_ && now >= match_deadline) {
      finish(exit_code::kStalled,
             "endpoints not matched after " + fmt::format("{:g}", config_.match_timeout_s) + " s: " + bus_.unmatched());
      break;
    }
    if (now >= next_status_) {
      publish_status();
      next_status_ = now + status_period;
    }
  }
  spdlog::info(
      "{} exits {}: state {}, deadline misses {} (requested {}, offered {}), rejected {} ({}), {} outputs, "
      "{} samples superseded by newer ones; participants of other runs ignored: {}; input gaps: {}",
      name_, exit_code_, node::state_name(state_), deadline_misses(), bus_.requested_deadline_misses(),
      bus_.offered_deadline_misses(), rejections_.total(), rejections_.summary(), loop_.steps_processed,
      bus_.superseded_samples(), isolation_.ignored(),
      mode_ == Mode::kRealtime && node_ != nullptr ? node_->input_gap_summary() : std::string("n/a (lockstep)"));
  // Listener threads may be waiting for the lock; they must get it (and see done_) before their
  // readers can be deleted.
  lock.unlock();
  bus_.shutdown();
  events_.close();
  return exit_code_;
}

void Service::stop_on_signal(int signal_number) {
  if (done_) return;
  spdlog::warn("{}: signal {} received, stopping", name_, signal_number);
  set_state(node::ServiceState::kStopped, "stopped by signal " + std::to_string(signal_number));
  status_writer_->wait_for_acknowledgments(ms(config_.final_status_ack_timeout_ms));
  exit_code_ = exit_code::interrupted(signal_number);
  done_ = true;
}

void Service::check_ready() {
  if (ready_ || done_ || !bus_.all_matched()) return;
  ready_ = true;
  const double after_s = std::chrono::duration<double>(Clock::now() - started_).count();
  spdlog::info("{}: every endpoint matched after {:.3f} s; READY", name_, after_s);
  set_state(node::ServiceState::kReady, "every endpoint matched");
  on_ready();
  // Started (or restarted) while the run is on: join it now, at the current step, instead of
  // waiting for the plant's next status (docs/RESILIENCE.md, own restart).
  if (name_ != name::kPlant && state_ == node::ServiceState::kReady) {
    const auto plant = peers().find(std::string(name::kPlant));
    if (plant != peers().end() && plant->second.state == bus::ServiceState::SERVICE_RUNNING) join_loop(plant->second);
  }
}

void Service::join_loop(const bus::ServiceStatus& plant) {
  spdlog::info("{}: the plant is RUNNING at step {}: joining the loop", name_, plant.loop.last_step);
  set_state(node::ServiceState::kRunning, "in the loop");
}

void Service::log(node::LogLevel level, const std::string& text) {
  switch (level) {
    case node::LogLevel::kInfo:
      return spdlog::info("{}", text);
    case node::LogLevel::kWarn:
      return spdlog::warn("{}", text);
    case node::LogLevel::kError:
      return spdlog::error("{}", text);
  }
}

void Service::spdlog_write_failed(const char* topic_name, std::int64_t step) const {
  spdlog::warn("{}: writing {} of step {} failed", name_, topic_name, step);
}

void Service::set_state(node::ServiceState state, const std::string& detail) {
  state_ = state;
  detail_ = detail;
  publish_status();
}

void Service::publish_status() {
  // Malformed payloads are dropped inside the DDS take (CheckedPubSubType): count them here.
  const std::uint64_t malformed = dds::malformed_payloads();
  if (malformed > malformed_seen_) {
    spdlog::warn("{}: rejected {} malformed sample(s) (payload does not deserialize)", name_,
                 malformed - malformed_seen_);
    rejections_.by_kind[static_cast<std::size_t>(Rejection::kMalformed)] += malformed - malformed_seen_;
    malformed_seen_ = malformed;
  }
  StatusInputs in;
  in.service = name_;
  in.state = state_;
  in.mode = mode_;
  in.deadline_misses_requested = bus_.requested_deadline_misses();
  in.deadline_misses_offered = bus_.offered_deadline_misses();
  in.rejections = rejections_;
  in.loop = loop_;
  in.detail = detail_;
  const bus::ServiceStatus s = status_sample(in);
  if (!status_writer_->write(s)) spdlog::warn("{}: service_status write failed", name_);
}

void Service::finish(int code, const std::string& detail) {
  if (done_) return;
  exit_code_ = code;
  if (code == exit_code::kOk) {
    spdlog::info("{}: {}", name_, detail);
    set_state(node::ServiceState::kFinished, detail);
  } else {
    spdlog::error("{}: {}", name_, detail);
    set_state(node::ServiceState::kFailed, detail);
  }
  // The last status must reach the others (the plant collects the FINISHED answers).
  if (!status_writer_->wait_for_acknowledgments(ms(config_.final_status_ack_timeout_ms))) {
    spdlog::warn("{}: final status not acknowledged by every reader within {} ms", name_,
                 config_.final_status_ack_timeout_ms);
  }
  done_ = true;
}

void Service::reject(const char* topic_name, const Verdict& verdict) {
  rejections_.add(verdict.reason);
  const auto n = ++rejections_by_topic_[{topic_name, static_cast<int>(verdict.reason)}];
  const auto limit = static_cast<std::uint64_t>(config_.rejection_log_limit);
  if (n <= limit) {
    spdlog::warn("{}: rejected {} sample ({}): {}", name_, topic_name, rejection_name(verdict.reason), verdict.why);
  } else if (n == limit + 1) {
    spdlog::warn("{}: further {} rejections on {} are counted, not logged", name_, rejection_name(verdict.reason),
                 topic_name);
  }
}

void Service::event(const node::EventRecord& e) {
  const std::string line =
      fmt::format("event {} ({}) step {}: {}", fcs::event_name(e.id), fcs::severity_name(e.severity), e.step, e.text);
  if (e.severity == fcs::Severity::kInfo) {
    spdlog::info("{}", line);
  } else {
    spdlog::warn("{}", line);
  }
  if (!event_writer_->write(node::event_sample(e, ++events_sent_))) spdlog_write_failed(topic::kEvent, e.step);
}

void Service::output(std::int64_t step, double sim_time_s, node::TimePoint input_received) {
  loop_.output(step, sim_time_s, std::chrono::duration<double, std::micro>(Clock::now() - input_received).count());
}

void Service::on_status_sample(const bus::ServiceStatus& s, const SampleMeta& meta) {
  if (auto vetted = peer_watch_.on_sample(s, meta)) handle_peer_status(*vetted);
}

void Service::handle_peer_status(const bus::ServiceStatus& s) {
  if (done_) return;
  const std::string& who = s.service;
  if (silent_peers_.erase(who) > 0) {
    event(node::EventRecord{fcs::EventId::kPeerReturned, fcs::Severity::kInfo, name_, loop_.last_step,
                            loop_.last_sim_time_s, -1, who,
                            who + " publishes its status again (" + state_name(s.state) + ")"});
  }
  on_peer_status(s);
}

void Service::confirm_silences(Clock::time_point now) {
  for (const std::string& who : peer_watch_.confirm_silences(now)) {
    if (done_) return;
    silent_peers_.insert(who);
    event(node::EventRecord{fcs::EventId::kPeerLost, fcs::Severity::kWarning, name_, loop_.last_step,
                            loop_.last_sim_time_s, -1, who,
                            who + " went silent: its service_status liveliness lapsed and stayed lapsed for " +
                                fmt::format("{:g}", ctx_.config.silence_confirm_ms) + " ms"});
    on_peer_silent(who);
  }
}

void Service::on_peer_status(const bus::ServiceStatus& s) {
  if (s.service != name::kPlant) return;
  switch (s.state) {
    case bus::ServiceState::SERVICE_RUNNING:
      if (state_ == node::ServiceState::kReady) join_loop(s);
      break;
    case bus::ServiceState::SERVICE_FINISHED:
      finish(exit_code::kOk, "the plant finished the run");
      break;
    case bus::ServiceState::SERVICE_FAILED:
    case bus::ServiceState::SERVICE_STOPPED:
      finish(exit_code::kPeerFailed, std::string("the plant is ") + state_name(s.state) + ": " + s.detail);
      break;
    default:
      break;
  }
}

void Service::on_peer_silent(const std::string& service) {
  if (service == name::kPlant) finish(exit_code::kPeerFailed, "the plant went silent before finishing the run");
}

template <class T>
void Service::subscribe(const bus::TopicInfo& t, const node::Ports::Input& in) {
  if (in.type != typeid(T))
    throw std::logic_error(name_ + ": the input port of " + t.name + " does not take " + T::kIdlName);
  const char* topic_name = t.name;
  // A topic with one producing service: a second publisher's samples are not the loop's (SPEC §9).
  const bool one_producer =
      std::find(bus::kAllServiceNames.begin(), bus::kAllServiceNames.end(), t.producer) != bus::kAllServiceNames.end();
  std::vector<std::string> expected;
  if (t.loop) expected.emplace_back(t.producer);
  // Lockstep handles every loop sample; realtime only the newest of those that arrived together.
  const Dispatch dispatch = !t.loop                    ? Dispatch::kQueued
                            : mode_ == Mode::kLockstep ? Dispatch::kInline
                                                       : Dispatch::kInlineNewest;
  Reader<T>& reader =
      bus_.reader<T>(topic_name, t.reader_profile(mode_), std::move(expected), dispatch,
                     [this, topic_name, one_producer, &in](const T& s, const SampleMeta& meta) {
                       if (one_producer) {
                         if (auto v = bus::check_writer(topic_name, bus_.participant_of(meta.publication_handle)))
                           return reject(topic_name, *v);
                       }
                       if constexpr (std::is_same_v<T, bus::Event>) {
                         if (auto v = check_event_source(s, bus_.participant_of(meta.publication_handle)))
                           return reject(topic_name, *v);
                       }
                       if (auto v = bus::check_values(s, limits_)) {
                         if (in.on_invalid) return in.on_invalid(&s, *v);
                         return reject(topic_name, *v);
                       }
                       in.on_sample(&s, meta.received);
                     });
  if (!t.loop) return;
  // Realtime loop profiles carry a deadline (lockstep ones none: the plant's step timeout covers stalls).
  node_->set_input_deadline_ms(topic_name, reader.deadline_s() * 1e3);
  if (mode_ == Mode::kRealtime) {
    reader.on_deadline_missed([this, topic_name] {
      if (!done_) node_->input_deadline_missed(topic_name);
    });
  }
}

template <class T>
void Service::publish(const bus::TopicInfo& t, std::vector<std::string> readers) {
  std::function<void(const T&)>* port = node_->ports().output_of<T>(t.name);
  // A loop topic's writer waits for its readers (and fcs-record's, with --await-recorder) before READY.
  if (!t.loop) readers.clear();
  if (t.loop && ctx_.options.await_recorder) readers.emplace_back(name::kRecorder);
  // EXCLUSIVE ownership (fcs/virtual_command): the hot standby publishes at the lower strength. Its
  // answers to parameter requests are its own (not a loop topic), and need none.
  const int strength = ctx_.options.standby ? config_.controller.ownership_strength_standby
                                            : config_.controller.ownership_strength_primary;
  Writer<T>& writer =
      bus_.writer<T>(t.name, t.writer_profile(mode_), std::move(readers), static_cast<std::uint32_t>(strength));
  if (ctx_.options.standby && t.loop && !writer.exclusive_ownership()) {
    throw config::ConfigError(std::string("--standby: the QoS profile ") + t.writer_profile(mode_) + " of " + t.name +
                              " must have EXCLUSIVE ownership, or readers would take both controllers' commands");
  }
  const char* topic_name = t.name;
  *port = [this, &writer, topic_name](const T& s) {
    if (!writer.write(s)) spdlog_write_failed(topic_name, step_of(s, 0));
  };
}

void Service::attach(node::LoopNode& n) {
  node_ = &n;
  const node::Ports& ports = n.ports();
  const bus::RunShape shape = node::run_shape(scenario_, ctx_.options.standby_controller);
  for (const node::Ports::Input& in : ports.inputs()) bus::topic_info(in.topic);  // throws for an unknown topic
  for (const node::Ports::Output& out : ports.outputs()) bus::topic_info(out.topic);
  for (const bus::TopicInfo& t : bus::bus_table()) {
    if (skeleton_topic(t.name)) {
      const bool plant_reads_events = std::string_view(t.name) == topic::kEvent;
      if (!plant_reads_events || !ports.find_input(t.name)) continue;
    }
    std::vector<std::string> readers = bus::topic_readers(t.name, mode_, shape);
    const node::Ports::Input* in = ports.find_input(t.name);
    const bool reads = contains(readers, name_);
    if (reads != (in != nullptr)) {
      throw std::logic_error(name_ + ": the bus table says it " + (reads ? "reads " : "does not read ") + t.name +
                             " in this run, its node " + (in ? "has" : "has no") + " input port for it");
    }
    if (in != nullptr) bus::with_topic_type(t.name, [&](auto tag) { subscribe<typename decltype(tag)::type>(t, *in); });
    const bool writes = !skeleton_topic(t.name) && bus::produced_by(t, name_);
    bool has_output = false;
    for (const node::Ports::Output& out : ports.outputs()) has_output = has_output || t.name == std::string(out.topic);
    if (writes != has_output) {
      throw std::logic_error(name_ + ": the bus table says it " + (writes ? "produces " : "does not produce ") +
                             t.name + ", its node " + (has_output ? "has" : "has no") + " output port for it");
    }
    if (writes) bus::with_topic_type(t.name, [&](auto tag) { publish<typename decltype(tag)::type>(t, readers); });
  }
  // The values in force of the service's run-time parameters, for late readers (transient-local).
  if (node::Tunables* p = n.parameters()) p->start();
}

}  // namespace fcs::service
