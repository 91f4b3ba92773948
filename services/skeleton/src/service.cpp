#include "fcs/service/service.hpp"

#include "fcs/service/translate.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>

namespace fcs::service {

namespace {

std::chrono::milliseconds ms(double v) { return std::chrono::milliseconds(static_cast<std::int64_t>(v)); }

ParticipantOptions participant_options(std::string_view name, const ServiceOptions& o) {
  ParticipantOptions p = o.participant;
  p.name = std::string(name);
  p.domain_id = o.domain_id;
  p.role = Role::kService;
  return p;
}

}  // namespace

const char* state_name(msg::ServiceState s) { return node::state_name(node_state(s)); }

node::NodeSettings node_settings(const RunContext& ctx) {
  node::NodeSettings s;
  const config::ServicesConfig& c = ctx.config;
  s.match_timeout_s = c.match_timeout_s;
  s.lockstep_step_timeout_ms = c.lockstep_step_timeout_ms;
  s.finish_timeout_ms = c.finish_timeout_ms;
  s.failsafe_hold_ms = c.failsafe_hold_ms;
  s.surface_state_hold_after_ms = c.surface_state_hold_after_ms;
  s.input_gap_log_limit = c.input_gap_log_limit;
  s.input_gap_event_limit = c.input_gap_event_limit;
  s.weight_log_period_steps = c.controller.weight_log_period_steps;
  s.standby_controller = ctx.options.standby_controller;
  return s;
}

node::PeerStatus peer_status_of(const msg::ServiceStatus& st) {
  node::PeerStatus p;
  p.state = node_state(st.state());
  p.detail = st.detail().to_string();
  p.last_step = st.loop().last_step();
  p.deadline_misses = st.deadline_misses_requested() + st.deadline_misses_offered();
  p.final_report = fmt::format(
      "{} final: {}, deadline misses {}, rejected non_finite={} out_of_range={} stale={} duplicate={} "
      "out_of_sequence={} malformed={} unexpected_writer={}, {} outputs, processing mean {:.1f} us max {:.1f} us",
      st.service().to_string(), state_name(st.state()), p.deadline_misses, st.rejected_non_finite(),
      st.rejected_out_of_range(), st.rejected_stale(), st.rejected_duplicate(), st.rejected_out_of_sequence(),
      st.rejected_malformed(), st.rejected_unexpected_writer(), st.loop().steps_processed(),
      st.loop().processing_time_mean_us(), st.loop().processing_time_max_us());
  return p;
}

Service::Service(std::string_view name, RunContext ctx, EventQueue& events)
    : name_(name),
      ctx_(std::move(ctx)),
      scenario_(ctx_.scenario),
      config_(ctx_.config),
      mode_(ctx_.options.mode),
      events_(events),
      bus_(participant_options(name, ctx_.options), events),
      peer_watch_(std::string(name), bus_, ctx_.config.silence_confirm_ms,
                  [this](const Verdict& v) { reject(topic::kServiceStatus, v); }) {
  // service_status is transient-local: a late reader still gets the latest status, so nobody waits for it.
  status_writer_ = &bus_.writer<msg::ServiceStatus>(topic::kServiceStatus, profile::kStatusWriter, {});
  // Events are transient-local too (kept for late readers): nobody is waited for.
  event_writer_ = &bus_.writer<msg::Event>(topic::kEvent, profile::kEventWriter, {});
  auto& status_reader = bus_.reader<msg::ServiceStatus>(
      topic::kServiceStatus, profile::kStatusReader, {}, Dispatch::kQueued,
      [this](const msg::ServiceStatus& s, const SampleMeta& meta) { on_status_sample(s, meta); });
  status_reader.on_liveliness_changed([this](const InstanceHandle& handle, bool alive) {
    if (!done_) peer_watch_.on_liveliness(handle, alive, Clock::now());
  });
  bus_.on_match_changed([this] {
    // A participant's discovery also comes this way: statuses held for it can be believed now.
    for (const msg::ServiceStatus& s : peer_watch_.retry_undiscovered()) handle_peer_status(s);
    check_other_runs();
    if (!done_) check_ready();
  });
  bus_.set_inline_runner([this](FunctionRef handler) {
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
  // The other loop was on the domain first (its oldest service started before this one): refuse, so
  // that it flies on untouched. A loop that was here first only notes the newcomers.
  const std::int64_t mine = process_started_ms();
  std::string first_run;
  for (const auto& o : others) {
    if (o.started_ms > 0 && o.started_ms < mine) first_run = o.run;
  }
  const bool running = state_ != node::ServiceState::kStarting && state_ != node::ServiceState::kReady;
  if (!running && !first_run.empty()) {
    std::string hosts;
    for (const auto& o : others) {
      if (o.run == first_run) hosts += (hosts.empty() ? "" : ", ") + o.name + " on " + o.host;
    }
    finish(exit_code::kConfig, fmt::format("domain {} already carries run {} ({}): one loop per domain; stop it or "
                                           "choose another --domain",
                                           ctx_.options.domain_id, first_run, hosts));
    return;
  }
  for (const auto& o : others) {
    const std::string key = o.run + "/" + o.name + "/" + o.host;
    if (!foreign_seen_.emplace(key, o).second) continue;
    spdlog::warn("ignoring {} of run {} on {}: another loop on domain {} (its samples are in another partition)",
                 o.name, o.run, o.host, ctx_.options.domain_id);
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
      bus_.offered_deadline_misses(), rejections_.total(), rejections_.summary(), steps_processed_,
      bus_.superseded_samples(), foreign_seen_.size(),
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
    if (plant != peers().end() && plant->second.state() == msg::SERVICE_RUNNING) join_loop(plant->second);
  }
}

void Service::join_loop(const msg::ServiceStatus& plant) {
  spdlog::info("{}: the plant is RUNNING at step {}: joining the loop", name_, plant.loop().last_step());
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
  const std::uint64_t malformed = malformed_payloads();
  if (malformed > malformed_seen_) {
    spdlog::warn("{}: rejected {} malformed sample(s) (payload does not deserialize)", name_,
                 malformed - malformed_seen_);
    rejections_.by_kind[static_cast<std::size_t>(Rejection::kMalformed)] += malformed - malformed_seen_;
    malformed_seen_ = malformed;
  }
  msg::ServiceStatus s = blank<msg::ServiceStatus>();
  s.service(name_);
  s.state(to_msg(state_));
  s.mode(std::string(mode_name(mode_)));
  s.deadline_misses_requested(bus_.requested_deadline_misses());
  s.deadline_misses_offered(bus_.offered_deadline_misses());
  s.rejected_non_finite(rejections_[Rejection::kNonFinite]);
  s.rejected_out_of_range(rejections_[Rejection::kOutOfRange]);
  s.rejected_stale(rejections_[Rejection::kStale]);
  s.rejected_duplicate(rejections_[Rejection::kDuplicate]);
  s.rejected_out_of_sequence(rejections_[Rejection::kOutOfSequence]);
  s.rejected_malformed(rejections_[Rejection::kMalformed]);
  s.rejected_unexpected_writer(rejections_[Rejection::kUnexpectedWriter]);
  msg::LoopStats loop = blank<msg::LoopStats>();
  loop.steps_processed(steps_processed_);
  loop.last_step(last_step_);
  loop.last_sim_time_s(last_sim_time_s_);
  loop.processing_time_mean_us(steps_processed_ ? processing_sum_us_ / static_cast<double>(steps_processed_) : 0.0);
  loop.processing_time_max_us(processing_max_us_);
  s.loop(loop);
  // fixed_string<256> truncates; the log has the whole text.
  s.detail(detail_.substr(0, 255));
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
      fmt::format("event {} ({}) step {}: {}", node::event_name(e.id), node::severity_name(e.severity), e.step, e.text);
  if (e.severity == node::Severity::kInfo) {
    spdlog::info("{}", line);
  } else {
    spdlog::warn("{}", line);
  }
  if (!event_writer_->write(to_msg(e, ++events_sent_))) spdlog_write_failed(topic::kEvent, e.step);
}

void Service::output(std::int64_t step, double sim_time_s, node::TimePoint input_received) {
  ++steps_processed_;
  last_step_ = step;
  last_sim_time_s_ = sim_time_s;
  const double us = std::chrono::duration<double, std::micro>(Clock::now() - input_received).count();
  processing_sum_us_ += us;
  processing_max_us_ = std::max(processing_max_us_, us);
}

void Service::on_status_sample(const msg::ServiceStatus& s, const SampleMeta& meta) {
  if (auto vetted = peer_watch_.on_sample(s, meta)) handle_peer_status(*vetted);
}

void Service::handle_peer_status(const msg::ServiceStatus& s) {
  if (done_) return;
  const std::string who = s.service().to_string();
  if (silent_peers_.erase(who) > 0) {
    event(node::EventRecord{node::EventId::kPeerReturned, node::Severity::kInfo, name_, last_step_, last_sim_time_s_,
                            -1, who, who + " publishes its status again (" + state_name(s.state()) + ")"});
  }
  on_peer_status(s);
}

void Service::confirm_silences(Clock::time_point now) {
  for (const std::string& who : peer_watch_.confirm_silences(now)) {
    if (done_) return;
    silent_peers_.insert(who);
    event(node::EventRecord{node::EventId::kPeerLost, node::Severity::kWarning, name_, last_step_, last_sim_time_s_, -1,
                            who,
                            who + " went silent: its service_status liveliness lapsed and stayed lapsed for " +
                                fmt::format("{:g}", ctx_.config.silence_confirm_ms) + " ms"});
    on_peer_silent(who);
  }
}

void Service::on_peer_status(const msg::ServiceStatus& s) {
  if (s.service().to_string() != name::kPlant) return;
  switch (s.state()) {
    case msg::SERVICE_RUNNING:
      if (state_ == node::ServiceState::kReady) join_loop(s);
      break;
    case msg::SERVICE_FINISHED:
      finish(exit_code::kOk, "the plant finished the run");
      break;
    case msg::SERVICE_FAILED:
    case msg::SERVICE_STOPPED:
      finish(exit_code::kPeerFailed,
             std::string("the plant is ") + state_name(s.state()) + ": " + s.detail().to_string());
      break;
    default:
      break;
  }
}

void Service::on_peer_silent(const std::string& service) {
  if (service == name::kPlant) finish(exit_code::kPeerFailed, "the plant went silent before finishing the run");
}

}  // namespace fcs::service
