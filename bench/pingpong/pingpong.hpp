// Raw Fast DDS ping-pong with the loop's own types, QoS profiles and transport: the floor
// that the five-service loop is measured against. The ping side writes fcs::msg::AircraftState and
// waits for the fcs::msg::SurfaceState of the same step from the echo side (another process).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace fcs::bench {

struct RttStats {
  std::size_t samples = 0;
  double p50_us = 0, p99_us = 0, max_us = 0, min_us = 0, mean_us = 0;
  double wall_s = 0;
  std::size_t lost = 0;  // round trips without an answer within the timeout
};

struct PingPongOptions {
  int domain = 91;
  std::string qos_file;  // config/qos/fcs_profiles.xml
  std::string writer_profile = "fcs_loop_writer_realtime";
  std::string reader_profile = "fcs_loop_reader_realtime";
  std::size_t count = 5000;  // round trips per phase
  std::size_t warmup = 200;
  double paced_hz = 1000.0;  // the paced phase's rate
  std::string self_exe;      // binary to exec as the echo side (--role echo)
  std::string dump_file;     // if set: every RTT (us) of both phases, "phase,rtt_us"
  // The transport: "udp" (the loop's: fcs_participant as the QoS file has it, UDPv4 on loopback),
  // "shm" (Fast DDS's shared-memory transport added in front of it) or "datasharing" (shm plus data
  // sharing on both endpoints): what the loop would gain by them (docs/PERFORMANCE.md).
  std::string transport = "udp";
  // SCHED_FIFO priority of both processes' threads (0: the normal scheduler), as the realtime
  // services run them (config/services.yaml realtime_fifo_priority): the floor under the same
  // scheduling as the loop it is compared with.
  int fifo_priority = 0;
  // Across hosts: each side bound to its own address (UDP, static unicast peers: both addresses), the
  // echo side started through echo_prefix (e.g. "ip netns exec fcs2"). Empty: loopback, one host.
  std::string ping_interface;
  std::string echo_interface;
  std::string echo_prefix;
  std::string interface;  // this side's, set by run_pingpong / run_echo from the two above
};

// The transports --transport accepts, and a description of each for the reports.
const std::vector<std::string>& transports();
std::string transport_description(const std::string& transport);

struct PingPongResult {
  RttStats paced;     // one round trip per 1/paced_hz
  RttStats flat_out;  // next round trip as soon as the answer is in
  // CPU time (user + system) of both processes over the whole run (discovery, warm-ups and both
  // phases) per round trip: what one sample out and one back cost the machine, not just the wait.
  double cpu_us_per_round_trip = 0;
  std::string error;  // empty on success
};

// Spawns the echo side (self_exe --role echo ...), measures both phases, stops the echo side.
PingPongResult run_pingpong(const PingPongOptions& o);
// The echo side: answers every AircraftState with a SurfaceState of the same step until SIGTERM or
// until the ping side writes step -1. Returns the process exit status.
int run_echo(const PingPongOptions& o);

RttStats summarize_us(std::vector<double> v);
std::string default_qos_file();

}  // namespace fcs::bench
