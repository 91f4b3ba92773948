// Loads config/services.yaml: the timing and validation choices of the distributed run (SPEC §8,
// §9) that are not DDS QoS (the QoS itself is the XML profile file it names). Every error names
// the file, the key and what was expected, like the scenario loader. The structs hold no defaults
// of their own (zero until loaded): every field is filled from the file or the schema's default,
// so load_services_config(path) is all a caller needs for the values the services run with.
#pragma once

#include "fcs/config/loader.hpp"

#include <string>

namespace fcs::config {

// Plausibility bounds a loop sample must respect to be applied; beyond them it is rejected.
struct SampleLimits {
  double angle_abs_max_rad = 0.0;                    // alpha, beta, their references, u, gamma
  double rate_abs_max_rad_s = 0.0;                   // p, q, r, p_ref
  double angular_acceleration_abs_max_rad_s2 = 0.0;  // v and its terms
};

// The launcher's own timing (deploy/launch.sh reads these keys; they are validated here).
struct LaunchTimings {
  double exit_timeout_s = 0.0;                    // after the plant exits, how long the others get to exit on their own
  double stop_timeout_s = 0.0;                    // after SIGTERM, how long before SIGKILL
  double discovery_server_start_timeout_s = 0.0;  // --hosts: how long the discovery server gets to start
  int restart_limit = 0;                          // realtime: restarts per service and run (0: none)
  double restart_backoff_ms = 0.0;                // realtime: wait before the first restart, doubled each time
  int waiting_report_period_s = 0;                // until all are READY: how often the launcher reports
};

// fcs-monitor's timing (optional section `monitor`; the schema's defaults when absent).
struct MonitorTimings {
  double discovery_s = 0.0;        // --once: how long to listen before printing the snapshot
  double refresh_period_ms = 0.0;  // live table: time between redraws
  int events_shown = 0;            // the latest fcs/event samples it shows
  double stale_after_ms = 0.0;     // a status older than this (writer not declared lost): stale
  double secure_wait_s = 0.0;      // --once secured: the longest further wait for authentications and statuses
};

// fcs-controller and its hot standby (deploy/launch.sh --standby-controller). fcs/virtual_command
// has EXCLUSIVE ownership (QoS XML): readers take the samples of the live writer of the highest
// strength. Both strengths are >= 1, so that a writer left at the DDS default 0 outranks neither,
// and the primary's is the higher.
struct ControllerRedundancy {
  int ownership_strength_primary = 0;
  int ownership_strength_standby = 0;
  int weight_log_period_steps = 0;  // both instances log ||W_hat|| (and v) at every step that is a multiple of this
};

// Run-long statistics kept in fixed memory (fcs/node/quantiles.hpp).
struct StatisticsSettings {
  double quantile_relative_error = 0.0;  // quantiles within this fraction of the exact value
  int latency_window_steps = 0;          // plant: publish times kept this many steps for the loop latency
};

// fcs-refly: where a re-flight of a realtime recording parts from the recorded flight (lockstep
// recordings are compared bit for bit). Optional section `refly`; the schema's defaults when absent.
struct ReflyTolerances {
  double part_angle_tolerance_deg = 0.0;   // alpha, beta, u, gamma
  double part_rate_tolerance_deg_s = 0.0;  // p, q, r
};

struct ServicesConfig {
  std::string source_file;
  std::string qos_profiles_file;  // resolved against the directory of source_file
  int default_domain_id = 0;
  double status_period_ms = 0.0;             // service_status publishing period (also asserts liveliness)
  double match_timeout_s = 0.0;              // startup: every endpoint matched and every service ready
  double lockstep_step_timeout_ms = 0.0;     // lockstep: a step that takes longer is a stall
  double finish_timeout_ms = 0.0;            // plant: wait this long for every service's FINISHED answer
  double final_status_ack_timeout_ms = 0.0;  // a service's last status: wait this long for acknowledgments
  double failsafe_hold_ms = 0.0;             // actuator_bank: hold the last command this long before slewing
  double fault_ack_timeout_s = 0.0;          // fcs-fault: how long to wait for actuator_bank's acknowledgement
  double fault_settle_ms = 0.0;              // fcs-fault: after the first answers, listen this long for more
  double fault_delivery_timeout_ms = 0.0;    // fcs-fault: wait this long for every fault_command reader's ack
  int rejection_log_limit = 0;               // per topic and reason: rejections logged one by one, the rest counted
  double surface_state_hold_after_ms = 0.0;  // allocator, realtime: surface_state missing this long -> hold the command
  double silence_confirm_ms = 0.0;           // a peer's status lease lapsed: declared silent if not back within this
  int input_gap_log_limit = 0;  // realtime, per input topic: gaps (deadline missed) logged one by one, the rest counted
  int input_gap_event_limit = 0;  // realtime, per input topic: the first gaps raised as events too
  int realtime_fifo_priority =
      0;  // realtime mode: every thread of a service runs SCHED_FIFO at this priority (0: normal)
  SampleLimits limits;
  ControllerRedundancy controller;
  LaunchTimings launch;
  StatisticsSettings statistics;
  MonitorTimings monitor;
  ReflyTolerances refly;
};

// Throws ConfigError.
ServicesConfig load_services_config(const std::string& path);

// Where a scenario's services config lives by default: <dir of scenario>/../services.yaml
// (next to the preset directories the scenario resolves).
std::string default_services_config_path(const std::string& scenario_path);

}  // namespace fcs::config
