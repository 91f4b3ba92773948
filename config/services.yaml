# The distributed run's timing and validation choices (SPEC §8, §9), read by every service
# (common/config/src/services.cpp) and by deploy/launch.sh (launch.*). DDS QoS itself -- reliability,
# history, the realtime loop deadlines, the service_status liveliness lease -- is in the XML below.
qos_profiles_file: qos/fcs_profiles.xml   # relative to this file; FASTRTPS_DEFAULT_PROFILES_FILE overrides
default_domain_id: 0                      # when --domain is not given
status_period_ms: 200                     # service_status period; also asserts liveliness (lease 2 s in the XML)
match_timeout_s: 30                       # startup: every endpoint matched and every service READY
lockstep_step_timeout_ms: 5000            # lockstep: a step not complete by then is a stall (plant exits 3)
finish_timeout_ms: 5000                   # plant: how long to wait for every service to answer FINISHED
final_status_ack_timeout_ms: 1000         # a service's last status: how long to wait for the others to acknowledge it
failsafe_hold_ms: 50                      # actuator_bank: hold the last command this long after a missed
                                          # surface_command deadline, then slew to the fail-safe positions
fault_ack_timeout_s: 5                    # fcs-fault: wait this long for actuator_bank's acknowledgement
fault_settle_ms: 300                     # fcs-fault: after the first answers, listen this long for more
fault_delivery_timeout_ms: 1000          # fcs-fault: wait this long for every fault_command reader to acknowledge
surface_state_hold_after_ms: 100          # allocator, realtime: surface_state missing this long (the actuator_bank
                                          # lost, not late) -> repeat the command the surfaces last answered
silence_confirm_ms: 300                   # a peer's service_status lease lapsed: it is silent only if not back
                                          # within this (a service resumed from SIGSTOP sees every lease lapse)
rejection_log_limit: 20                   # per topic and reason: log rejections one by one, then only count
input_gap_log_limit: 200                  # realtime, per input topic: log each gap (its deadline missed, then
                                          # its return) naming the producer, then only count (docs/RESILIENCE.md)
input_gap_event_limit: 5                  # realtime, per input topic: the first gaps also go out on fcs/event
                                          # (input_lost, input_returned; a loaded machine must not flood it)
realtime_fifo_priority: 10                # realtime mode: every thread of a service (Fast DDS's included) runs
                                          # SCHED_FIFO at this priority, 1-99 (0: the normal scheduler). Loop p99
                                          # 6.2 -> 1.4 ms on the 2-core VM (docs/PERFORMANCE.md). Needs root or
                                          # CAP_SYS_NICE; refused, the service says so and runs normally. Not in
                                          # lockstep: it runs flat out and would take both cores from everything else.
sample_limits:                            # a loop sample beyond these is rejected as out of range
  angle_abs_max_rad: 3.141592653589793    # alpha, beta, alpha_ref, beta_ref, u, gamma
  rate_abs_max_rad_s: 100.0               # p, q, r, p_ref
  angular_acceleration_abs_max_rad_s2: 10000.0  # v, v_L, v_N, v_Delta
controller:                               # fcs-controller and its hot standby (deploy/launch.sh --standby-controller)
  ownership_strength_primary: 20          # fcs/virtual_command is EXCLUSIVE (QoS XML): readers take the live writer
  ownership_strength_standby: 10          #   of the highest strength; both >= 1 (0 is any other writer's), primary > standby
  weight_log_period_steps: 500            # both instances log ||W_hat|| and v every this many steps (the shadow check)
launch:
  exit_timeout_s: 15                      # after the plant exits, how long the others get to exit on their own
  stop_timeout_s: 5                       # after SIGTERM, how long before SIGKILL (> final_status_ack_timeout_ms)
  discovery_server_start_timeout_s: 5     # --hosts with a discovery server: how long it gets to start
  restart_limit: 3                        # realtime: a service other than the plant that dies is restarted at most
                                          # this often per run (0: never; launch.sh --no-restart)
  restart_backoff_ms: 200                 # realtime: its first restart this long after its death, each further one
                                          # twice as long after (the loop flies without it meanwhile)
  waiting_report_period_s: 5              # until every service is READY: how often the launcher says what it waits for
statistics:                               # run-long loop statistics (latency, tick lateness) in fixed memory
  quantile_relative_error: 0.005          # p50/p99 in metrics.json within this fraction of the exact value
                                          # (a log histogram: about 55 KB per statistic, whatever the run's length)
  latency_window_steps: 10000             # plant: publish times kept for this many steps; a surface state of an
                                          # older step is flown but its latency is not measured (counted in
                                          # metrics.json loop_latency_unmeasured)
monitor:                                  # fcs-monitor (optional section)
  discovery_s: 3                          # --once: listen this long before printing the snapshot
  refresh_period_ms: 500                  # live table: time between redraws
  events_shown: 10                        # how many of the latest fcs/event samples it shows
  stale_after_ms: 600                     # a status older than this, its writer not declared lost yet: "stale"
  secure_wait_s: 20                       # --once with --keystore: after discovery_s, wait at most this much longer
                                          # for every participant discovered to authenticate and each service's status
refly:                                    # fcs-refly (optional section): a re-flight of a realtime recording
  part_angle_tolerance_deg: 0.05          # parts from it where alpha, beta, u or gamma differ by more than this,
  part_rate_tolerance_deg_s: 0.1          # or p, q, r by more than this (lockstep recordings: bit for bit);
                                          # a realtime sample a step late moves a command u by ~0.01 deg, a
                                          # changed input (a gain, a fault) by tenths to degrees
