#include "fcs/service/service.hpp"

#include "fcs/config/loader.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sched.h>

namespace fcs::service {

namespace {

std::chrono::milliseconds ms(double v) { return std::chrono::milliseconds(static_cast<std::int64_t>(v)); }

// Realtime mode, before any DDS entity exists: this thread -- the service thread -- goes SCHED_FIFO,
// and every thread created after it (Fast DDS's receive and event threads) inherits the policy, so a
// sample's hop is not queued behind the machine's ordinary work (config/services.yaml
// realtime_fifo_priority; docs/PERFORMANCE.md has what it bought). Refused (no CAP_SYS_NICE, or an
// RT budget of 0 in a container): said in the log, and the service runs under the normal scheduler.
void use_realtime_scheduling(int priority) {
  if (priority <= 0) return;
  sched_param p{};
  p.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
    spdlog::warn("realtime_fifo_priority {}: SCHED_FIFO refused ({}); running under the normal scheduler", priority,
                 std::strerror(errno));
    return;
  }
  spdlog::info("realtime: every thread runs SCHED_FIFO at priority {}", priority);
}

bool terminal(msg::ServiceState s) {
  return s == msg::SERVICE_FINISHED || s == msg::SERVICE_FAILED || s == msg::SERVICE_STOPPED;
}

}  // namespace

const char* state_name(msg::ServiceState s) {
  switch (s) {
    case msg::SERVICE_STARTING: return "STARTING";
    case msg::SERVICE_READY: return "READY";
    case msg::SERVICE_RUNNING: return "RUNNING";
    case msg::SERVICE_FAILSAFE: return "FAILSAFE";
    case msg::SERVICE_FINISHED: return "FINISHED";
    case msg::SERVICE_FAILED: return "FAILED";
    case msg::SERVICE_STOPPED: return "STOPPED";
  }
  return "UNKNOWN";
}

Service::Service(std::string_view name, RunContext ctx, EventQueue& events)
    : name_(name),
      ctx_(std::move(ctx)),
      scenario_(ctx_.scenario),
      config_(ctx_.config),
      mode_(ctx_.options.mode),
      events_(events),
      bus_(std::string(name), ctx_.options.domain_id, events) {
  // service_status is transient-local: a late reader still gets the latest status, so nobody waits for it.
  status_writer_ = &bus_.writer<msg::ServiceStatus>(topic::kServiceStatus, profile::kStatusWriter, {});
  auto& status_reader = bus_.reader<msg::ServiceStatus>(
      topic::kServiceStatus, profile::kStatusReader, {}, Dispatch::kQueued,
      [this](const msg::ServiceStatus& s, const SampleMeta& meta) { on_status_sample(s, meta); });
  status_reader.on_liveliness_changed(
      [this](const InstanceHandle& handle, bool alive) { on_status_liveliness(handle, alive); });
  bus_.on_match_changed([this] {
    retry_undiscovered_status();  // a participant's discovery also comes this way
    check_ready();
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
  spdlog::info("{} on domain {} in {} mode; scenario {} ({} steps of {} s)", name_, ctx_.options.domain_id,
               mode_name(mode_), scenario_.name, scenario_.steps(), scenario_.step_s);
  publish_status();
}

Service::~Service() {
  bus_.shutdown();
  events_.close();
}

int Service::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  running_ = true;
  const auto status_period = ms(config_.status_period_ms);
  const auto match_deadline = started_ + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(config_.match_timeout_s));
  next_status_ = Clock::now() + status_period;
  check_ready();
  while (!done_) {
    Clock::time_point wake = next_status_;
    if (!ready_) wake = std::min(wake, match_deadline);
    if (auto w = next_wakeup()) wake = std::min(wake, *w);
    for (const auto& [who, at] : silence_suspects_) wake = std::min(wake, at);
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
      finish(exit_code::kStalled, "endpoints not matched after " + fmt::format("{:g}", config_.match_timeout_s) +
                                      " s: " + bus_.unmatched());
      break;
    }
    if (now >= next_status_) {
      publish_status();
      next_status_ = now + status_period;
    }
  }
  spdlog::info("{} exits {}: state {}, deadline misses {} (requested {}, offered {}), rejected {} ({}), {} outputs, "
               "{} samples superseded by newer ones; input gaps: {}",
               name_, exit_code_, state_name(state_), deadline_misses(), bus_.requested_deadline_misses(),
               bus_.offered_deadline_misses(), rejections_.total(), rejections_.summary(), steps_processed_,
               bus_.superseded_samples(), mode_ == Mode::kRealtime ? input_gap_summary() : std::string("n/a (lockstep)"));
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
  set_state(msg::SERVICE_STOPPED, "stopped by signal " + std::to_string(signal_number));
  status_writer_->wait_for_acknowledgments(ms(config_.final_status_ack_timeout_ms));
  exit_code_ = exit_code::interrupted(signal_number);
  done_ = true;
}

void Service::check_ready() {
  if (ready_ || done_ || !bus_.all_matched()) return;
  ready_ = true;
  const double after_s = std::chrono::duration<double>(Clock::now() - started_).count();
  spdlog::info("{}: every endpoint matched after {:.3f} s; READY", name_, after_s);
  set_state(msg::SERVICE_READY, "every endpoint matched");
  on_ready();
  // Started (or restarted) while the run is on: join it now, at the current step, instead of
  // waiting for the plant's next status (docs/RESILIENCE.md, own restart).
  if (name_ != name::kPlant && state_ == msg::SERVICE_READY) {
    const auto plant = peers_.find(std::string(name::kPlant));
    if (plant != peers_.end() && plant->second.state() == msg::SERVICE_RUNNING) join_loop(plant->second);
  }
}

void Service::join_loop(const msg::ServiceStatus& plant) {
  spdlog::info("{}: the plant is RUNNING at step {}: joining the loop", name_, plant.loop().last_step());
  set_state(msg::SERVICE_RUNNING, "in the loop");
}

std::size_t Service::add_input_watch(const char* topic_name) {
  InputWatch w;
  w.topic = topic_name;
  w.producer = std::string(loop_topic_producer(topic_name));
  inputs_.push_back(w);
  return inputs_.size() - 1;
}

void Service::set_input_deadline(std::size_t watch, double deadline_s) { inputs_[watch].deadline_ms = deadline_s * 1e3; }

bool Service::input_lost(const char* topic_name) const {
  for (const InputWatch& w : inputs_) {
    if (std::string_view(w.topic) == topic_name) return w.lost;
  }
  return false;
}

void Service::input_accepted(std::size_t watch, Clock::time_point received) {
  InputWatch& w = inputs_[watch];
  const Clock::time_point previous = w.last;
  w.last = received;
  w.started = true;
  if (!w.lost) return;
  w.lost = false;
  const double gap_ms = std::chrono::duration<double, std::milli>(received - previous).count();
  w.longest_gap_ms = std::max(w.longest_gap_ms, gap_ms);
  if (w.gaps <= static_cast<std::uint64_t>(config_.input_gap_log_limit)) {
    spdlog::info("{}: {} from {} back after {:.1f} ms", name_, w.topic, w.producer, gap_ms);
  }
  on_input_back(w.topic, gap_ms);
}

void Service::input_deadline_missed(std::size_t watch) {
  InputWatch& w = inputs_[watch];
  // Before the stream's first sample there is nothing to miss; once lost, it stays lost until a sample.
  if (done_ || !w.started || w.lost) return;
  // The miss is queued behind samples: one may have arrived since it was signalled.
  const double silent_ms = std::chrono::duration<double, std::milli>(Clock::now() - w.last).count();
  if (silent_ms < w.deadline_ms) return;
  w.lost = true;
  ++w.gaps;
  const auto limit = static_cast<std::uint64_t>(config_.input_gap_log_limit);
  if (w.gaps <= limit) {
    spdlog::warn("{}: {} from {} missing: {:.1f} ms without a sample (deadline {:.1f} ms)", name_, w.topic, w.producer,
                 silent_ms, w.deadline_ms);
  } else if (w.gaps == limit + 1) {
    spdlog::warn("{}: further gaps on {} are counted, not logged", name_, w.topic);
  }
  on_input_lost(w.topic);
}

std::string Service::input_gap_summary() const {
  std::string s;
  for (const InputWatch& w : inputs_) {
    if (!s.empty()) s += ", ";
    s += fmt::format("{} {} (longest {:.1f} ms)", w.topic, w.gaps, w.longest_gap_ms);
  }
  return s.empty() ? "none" : s;
}


void Service::set_state(msg::ServiceState state, const std::string& detail) {
  state_ = state;
  detail_ = detail;
  publish_status();
}

void Service::publish_status() {
  // Malformed payloads are dropped inside the DDS take (CheckedPubSubType): count them here.
  const std::uint64_t malformed = malformed_payloads();
  if (malformed > malformed_seen_) {
    spdlog::warn("{}: rejected {} malformed sample(s) (payload does not deserialize)", name_, malformed - malformed_seen_);
    rejections_.by_kind[static_cast<std::size_t>(Rejection::kMalformed)] += malformed - malformed_seen_;
    malformed_seen_ = malformed;
  }
  msg::ServiceStatus s = blank<msg::ServiceStatus>();
  s.service(name_);
  s.state(state_);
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
    set_state(msg::SERVICE_FINISHED, detail);
  } else {
    spdlog::error("{}: {}", name_, detail);
    set_state(msg::SERVICE_FAILED, detail);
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

void Service::record_output(std::int64_t step, double sim_time_s, Clock::time_point input_received) {
  ++steps_processed_;
  last_step_ = step;
  last_sim_time_s_ = sim_time_s;
  const double us = std::chrono::duration<double, std::micro>(Clock::now() - input_received).count();
  processing_sum_us_ += us;
  processing_max_us_ = std::max(processing_max_us_, us);
}

void Service::on_status_sample(const msg::ServiceStatus& s, const SampleMeta& meta) {
  const std::string who = s.service().to_string();
  // Only a service speaks for itself (SPEC §9): a status keyed by a service name but written by a
  // participant of another name (a rogue announcing "plant FINISHED") is rejected, as is a status
  // for no known service or in a state the IDL does not define.
  // "<name>" or an instance of it, "<name>_<role>" (a hot-standby controller), both for the key and the writer.
  const auto instance_of = [](const std::string& text, std::string_view n) {
    return text.compare(0, n.size(), n) == 0 && (text.size() == n.size() || text[n.size()] == '_');
  };
  if (std::none_of(kServiceNames.begin(), kServiceNames.end(), [&](std::string_view n) { return instance_of(who, n); })) {
    return reject(topic::kServiceStatus, Verdict{Rejection::kOutOfRange, "status for unknown service '" + who + "'"});
  }
  const std::string writer = bus_.participant_of(meta.publication_handle);
  // A transient-local status can arrive before its writer's participant is announced to us.
  constexpr std::size_t kMaxUndiscovered = 64;
  if (writer.empty() && undiscovered_status_.size() < kMaxUndiscovered) {
    undiscovered_status_.emplace_back(s, meta);
    return;
  }
  if (!instance_of(writer, who)) {
    return reject(topic::kServiceStatus, Verdict{Rejection::kUnexpectedWriter, "status of " + who +
                                                                                   " written by participant '" + writer + "'"});
  }
  if (static_cast<int>(s.state()) < static_cast<int>(msg::SERVICE_STARTING) ||
      static_cast<int>(s.state()) > static_cast<int>(msg::SERVICE_STOPPED)) {
    return reject(topic::kServiceStatus, Verdict{Rejection::kOutOfRange, "status of " + who + " in undefined state " +
                                                                             std::to_string(static_cast<int>(s.state()))});
  }
  if (who == name_) return;  // our own status, back from our own writer
  silence_suspects_.erase(who);  // a sample: not silent
  const bool known = std::any_of(status_writers_.begin(), status_writers_.end(),
                                 [&](const auto& p) { return p.first == meta.publication_handle; });
  if (!known) status_writers_.emplace_back(meta.publication_handle, who);
  const auto it = peers_.find(who);
  if (it == peers_.end() || it->second.state() != s.state()) {
    spdlog::info("{}: {} is {}{}{}", name_, who, state_name(s.state()), s.detail().size() == 0 ? "" : ": ",
                 s.detail().to_string());
  }
  peers_[who] = s;
  on_peer_status(s);
}

void Service::retry_undiscovered_status() {
  std::vector<std::pair<msg::ServiceStatus, SampleMeta>> pending;
  pending.swap(undiscovered_status_);
  for (const auto& [s, meta] : pending) on_status_sample(s, meta);
}

void Service::on_status_liveliness(const InstanceHandle& handle, bool alive) {
  if (done_) return;
  for (const auto& [h, who] : status_writers_) {
    if (!(h == handle)) continue;
    if (alive) {
      if (silence_suspects_.erase(who) > 0) spdlog::info("{}: {} is alive again (service_status liveliness)", name_, who);
      return;
    }
    const auto it = peers_.find(who);
    if (it != peers_.end() && terminal(it->second.state())) return;  // it said goodbye
    // Confirmed only if it stays silent for silence_confirm_ms: a service that was itself frozen
    // (SIGSTOP) sees every peer's lease lapse at once when it resumes, before their samples come in.
    if (silence_suspects_.count(who) == 0) {
      spdlog::warn("{}: {} service_status liveliness lapsed; silent unless it is back within {:g} ms", name_, who,
                   config_.silence_confirm_ms);
    }
    silence_suspects_.emplace(who, Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                      std::chrono::duration<double, std::milli>(config_.silence_confirm_ms)));
    return;
  }
}

void Service::confirm_silences(Clock::time_point now) {
  for (auto it = silence_suspects_.begin(); it != silence_suspects_.end() && !done_;) {
    if (now < it->second) {
      ++it;
      continue;
    }
    const std::string who = it->first;
    it = silence_suspects_.erase(it);
    spdlog::error("{}: {} went silent (service_status liveliness lost)", name_, who);
    on_peer_silent(who);
  }
}

void Service::on_peer_status(const msg::ServiceStatus& s) {
  if (s.service().to_string() != name::kPlant) return;
  switch (s.state()) {
    case msg::SERVICE_RUNNING:
      if (state_ == msg::SERVICE_READY) join_loop(s);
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

int service_main(int argc, char** argv, const ServiceInfo& info, const ServiceFactory& make_service) {
  SignalWatcher signals;  // before any thread exists, so that every thread inherits the signal mask
  const std::string binary(info.binary);

  CLI::App app{binary + ": " + std::string(info.description)};
  ServiceOptions options;
  std::string mode = "lockstep";
  int domain = -1;
  bool check_only = false;
  app.add_option("--scenario", options.scenario_path, "scenario YAML, e.g. config/scenarios/paper-deadzone.yaml")
      ->required();
  app.add_option("--domain", domain, "DDS domain id (default: default_domain_id of the services config)")
      ->check(CLI::Range(0, 232));
  app.add_option("--mode", mode, "lockstep (deterministic, default) or realtime (wall-clock ticks)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--services-config", options.services_config_path,
                 "services YAML (default: services.yaml next to the scenario's directory)");
  if (info.with_out_dir) app.add_option("--out", options.out_dir, "output directory for trace.csv and metrics.json");
  app.add_flag("--await-recorder", options.await_recorder,
               "report READY only once fcs-record also reads every loop topic this service writes, so that a "
               "recording starts at step 0 (deploy/launch.sh --record passes it)");
  app.add_flag("--standby-controller", options.standby_controller,
               "the run has a hot-standby controller (realtime only; deploy/launch.sh --standby-controller passes it)");
  if (info.with_standby) {
    app.add_flag("--standby", options.standby,
                 "run as the hot standby (controller_standby): in shadow on the same inputs, its virtual commands "
                 "outranked (EXCLUSIVE ownership) until the primary's deadline or liveliness lapses; realtime only");
  }
  app.add_flag("--check", check_only, "load and validate scenario, services config and QoS profiles, then exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? exit_code::kOk : exit_code::kConfig;
  }

  auto logger = spdlog::stderr_logger_mt(std::string(info.name));
  logger->set_pattern("%Y-%m-%d %H:%M:%S.%e %n %l: %v");
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);

  RunContext ctx;
  try {
    ctx.scenario = config::load_scenario(options.scenario_path);
    if (options.services_config_path.empty()) {
      options.services_config_path = config::default_services_config_path(options.scenario_path);
    }
    ctx.config = config::load_services_config(options.services_config_path);
    options.domain_id = domain >= 0 ? domain : ctx.config.default_domain_id;
    options.mode = mode == "realtime" ? Mode::kRealtime : Mode::kLockstep;
    // Lockstep waits for each step's command: a takeover would need the standby to re-send the step
    // the primary died in, and ownership moves only on a missed deadline or lapsed liveliness, which
    // lockstep's profiles do not carry. Refused rather than half supported (docs/RESILIENCE.md).
    if ((options.standby || options.standby_controller) && options.mode == Mode::kLockstep) {
      throw config::ConfigError(std::string(options.standby ? "--standby" : "--standby-controller") +
                                ": a hot-standby controller runs only with --mode realtime (lockstep stays one "
                                "controller, identical to fcs-sim)");
    }
    if (info.with_out_dir && !check_only && options.out_dir.empty()) {
      throw config::ConfigError("--out DIR is required (where trace.csv and metrics.json go)");
    }
    const std::string qos_source = load_qos_profiles(ctx.config.qos_profiles_file);
    if (check_only) {
      std::printf("%s: ok: scenario %s (%lld steps), services config %s, QoS profiles %s\n", binary.c_str(),
                  ctx.scenario.name.c_str(), static_cast<long long>(ctx.scenario.steps()),
                  options.services_config_path.c_str(), qos_source.c_str());
      return exit_code::kOk;
    }
    spdlog::info("QoS profiles from {}", qos_source);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "%s: %s\n", binary.c_str(), e.what());
    return exit_code::kConfig;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", binary.c_str(), e.what());
    return exit_code::kFailed;
  }
  ctx.options = options;
  if (options.mode == Mode::kRealtime) use_realtime_scheduling(ctx.config.realtime_fifo_priority);

  EventQueue events;
  std::unique_ptr<Service> service;
  try {
    service = make_service(std::move(ctx), events);
  } catch (const config::ConfigError& e) {
    spdlog::error("{}", e.what());
    return exit_code::kConfig;
  } catch (const std::exception& e) {
    spdlog::error("cannot start: {}", e.what());
    return exit_code::kFailed;
  }
  Service* s = service.get();
  signals.deliver_to(events, [s](int sig) { s->stop_on_signal(sig); });
  int code = exit_code::kFailed;
  try {
    code = service->run();
  } catch (const std::exception& e) {
    spdlog::error("{} failed: {}", info.name, e.what());
    code = exit_code::kFailed;
  }
  signals.stop_delivering();
  service.reset();
  return code;
}

}  // namespace fcs::service
