#include "fcs/service/service.hpp"

#include "fcs/config/loader.hpp"
#include "fcs/dds/fastdds_log.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sched.h>

namespace fcs::service {

namespace {

// Realtime mode, before any DDS entity exists: this thread -- the service thread -- goes SCHED_FIFO,
// and every thread created after it (Fast DDS's receive and event threads) inherits the policy, so a
// sample's hop is not queued behind the machine's ordinary work (config/services.yaml
// realtime_fifo_priority). Refused (no CAP_SYS_NICE, or an RT budget of 0 in a container): said in
// the log, and the service runs under the normal scheduler.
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

// What the command line says, before the files are loaded.
struct CommandLine {
  ServiceOptions options;
  std::string mode = "lockstep";
  int domain = -1;
  bool check_only = false;
};

void add_options(CLI::App& app, const ServiceInfo& info, CommandLine& cl) {
  ServiceOptions& o = cl.options;
  app.add_option("--scenario", o.scenario_path, "scenario YAML, e.g. config/scenarios/paper-deadzone.yaml")->required();
  app.add_option("--domain", cl.domain, "DDS domain id (default: default_domain_id of the services config)")
      ->check(CLI::Range(0, 232));
  app.add_option("--mode", cl.mode, "lockstep (deterministic, default) or realtime (wall-clock ticks)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--services-config", o.services_config_path,
                 "services YAML (default: services.yaml next to the scenario's directory)");
  if (info.with_out_dir) app.add_option("--out", o.out_dir, "output directory for trace.csv and metrics.json");
  app.add_flag("--await-recorder", o.await_recorder,
               "report READY only once fcs-record also reads every loop topic this service writes, so that a "
               "recording starts at step 0 (deploy/launch.sh --record passes it)");
  app.add_flag("--standby-controller", o.standby_controller,
               "the run has a hot-standby controller (realtime only; deploy/launch.sh --standby-controller passes it)");
  if (info.with_standby) {
    app.add_flag("--standby", o.standby,
                 "run as the hot standby (controller_standby): in shadow on the same inputs, its virtual commands "
                 "outranked (EXCLUSIVE ownership) until the primary's deadline or liveliness lapses; realtime only");
  }
  add_network_options(app, o.participant);
  app.add_flag("--check", cl.check_only, "load and validate scenario, services config and QoS profiles, then exit");
}

void use_stderr_logger(std::string_view name) {
  auto logger = spdlog::stderr_logger_mt(std::string(name));
  logger->set_pattern("%Y-%m-%d %H:%M:%S.%e %n %l: %v");
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);
}

// Loads and checks scenario, services config and QoS profiles (throws config::ConfigError).
// Returns the QoS profiles' source.
std::string load_run(const ServiceInfo& info, CommandLine& cl, RunContext& ctx) {
  ServiceOptions& o = cl.options;
  ctx.scenario = config::load_scenario(o.scenario_path);
  if (o.services_config_path.empty()) o.services_config_path = config::default_services_config_path(o.scenario_path);
  ctx.config = config::load_services_config(o.services_config_path);
  o.domain_id = cl.domain >= 0 ? cl.domain : ctx.config.default_domain_id;
  o.mode = cl.mode == "realtime" ? Mode::kRealtime : Mode::kLockstep;
  o.participant.role = dds::Role::kService;
  // The enclave a secure service uses: its own name (the standby's is controller_standby).
  o.participant.name = o.standby ? std::string(bus::name::kControllerStandby) : std::string(info.name);
  check_participant_options(o.participant);
  // Lockstep waits for each step's command: a takeover would need the standby to re-send the step
  // the primary died in, and ownership moves only on a missed deadline or lapsed liveliness, which
  // lockstep's profiles do not carry. Refused rather than half supported (docs/RESILIENCE.md).
  if ((o.standby || o.standby_controller) && o.mode == Mode::kLockstep) {
    throw config::ConfigError(std::string(o.standby ? "--standby" : "--standby-controller") +
                              ": a hot-standby controller runs only with --mode realtime (lockstep stays one "
                              "controller, identical to fcs-sim)");
  }
  if (info.with_out_dir && !cl.check_only && o.out_dir.empty()) {
    throw config::ConfigError("--out DIR is required (where trace.csv and metrics.json go)");
  }
  return dds::load_qos_profiles(ctx.config.qos_profiles_file);
}

// Builds the service and runs it until it ends; signals stop it.
int run_service(const ServiceInfo& info, RunContext ctx, const ServiceFactory& make_service,
                dds::SignalWatcher& signals) {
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
  }
  signals.stop_delivering();
  return code;
}

}  // namespace

int service_main(int argc, char** argv, const ServiceInfo& info, const ServiceFactory& make_service) {
  dds::SignalWatcher signals;  // before any thread exists, so that every thread inherits the signal mask
  const std::string binary(info.binary);
  CLI::App app{binary + ": " + std::string(info.description)};
  CommandLine cl;
  add_options(app, info, cl);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? exit_code::kOk : exit_code::kConfig;
  }
  use_stderr_logger(info.name);
  dds::route_fastdds_log_to_default_logger();
  RunContext ctx;
  try {
    const std::string qos_source = load_run(info, cl, ctx);
    if (cl.check_only) {
      std::printf("%s: ok: scenario %s (%lld steps), services config %s, QoS profiles %s\n", binary.c_str(),
                  ctx.scenario.name.c_str(), static_cast<long long>(ctx.scenario.steps()),
                  cl.options.services_config_path.c_str(), qos_source.c_str());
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
  ctx.options = cl.options;
  if (ctx.options.mode == Mode::kRealtime) use_realtime_scheduling(ctx.config.realtime_fifo_priority);
  return run_service(info, std::move(ctx), make_service, signals);
}

}  // namespace fcs::service
