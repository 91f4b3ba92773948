// fcs-bench-pingpong: raw Fast DDS round trip (AircraftState out, SurfaceState back) between this
// process and an echo process it starts (itself with --role echo), with the loop's QoS profiles and
// transport (config/qos/fcs_profiles.xml: UDPv4 loopback; --transport shm|datasharing to compare). Reports p50/p99/max
// round trip (us) of a phase paced at --rate Hz and of a flat-out phase. Not a test: a benchmark.
#include "pingpong.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <unistd.h>

namespace {
std::string self_exe() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
}
void print_stats(const char* name, const fcs::bench::RttStats& s) {
  std::printf("%-10s %7zu %9.1f %9.1f %9.1f %9.1f %7.2f %5zu\n", name, s.samples, s.p50_us, s.p99_us, s.max_us,
              s.mean_us, s.wall_s, s.lost);
}
void json_stats(const char* name, const fcs::bench::RttStats& s, bool last) {
  std::printf(
      "  \"%s\": {\"samples\": %zu, \"p50_us\": %.2f, \"p99_us\": %.2f, \"max_us\": %.2f, \"min_us\": %.2f, "
      "\"mean_us\": %.2f, \"wall_s\": %.3f, \"lost\": %zu}%s\n",
      name, s.samples, s.p50_us, s.p99_us, s.max_us, s.min_us, s.mean_us, s.wall_s, s.lost, last ? "" : ",");
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "fcs-bench-pingpong: raw Fast DDS AircraftState -> SurfaceState round trip with the loop's QoS and transport"};
  fcs::bench::PingPongOptions o;
  o.qos_file = fcs::bench::default_qos_file();
  std::string role = "ping";
  bool json = false;
  app.add_option("--role", role, "ping (default: starts the echo side itself) or echo")
      ->check(CLI::IsMember({"ping", "echo"}));
  app.add_option("--domain", o.domain, "DDS domain id")->capture_default_str();
  app.add_option("--count", o.count, "round trips per phase")->capture_default_str();
  app.add_option("--warmup", o.warmup, "unmeasured round trips before each phase")->capture_default_str();
  app.add_option("--rate", o.paced_hz, "rate of the paced phase (Hz)")->capture_default_str();
  app.add_option("--qos", o.qos_file, "QoS profile file")->capture_default_str();
  app.add_option("--writer-profile", o.writer_profile, "data_writer profile")->capture_default_str();
  app.add_option("--reader-profile", o.reader_profile, "data_reader profile")->capture_default_str();
  app.add_option("--dump", o.dump_file, "write every round trip (us) to this CSV");
  app.add_option("--fifo-priority", o.fifo_priority,
                 "SCHED_FIFO priority of both sides' threads, as realtime services run (0: normal scheduler)")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  app.add_option("--ping-interface", o.ping_interface, "across hosts: the ping side's IPv4 address");
  app.add_option("--echo-interface", o.echo_interface, "across hosts: the echo side's IPv4 address");
  app.add_option("--echo-prefix", o.echo_prefix, "start the echo side through this, e.g. 'ip netns exec fcs2'");
  app.add_option("--transport", o.transport, "udp (the loop's), shm or datasharing")
      ->check(CLI::IsMember(fcs::bench::transports()))
      ->capture_default_str();
  app.add_flag("--json", json, "print one JSON object");
  CLI11_PARSE(app, argc, argv);
  if (role == "echo") return fcs::bench::run_echo(o);
  o.self_exe = self_exe();
  const auto r = fcs::bench::run_pingpong(o);
  if (!r.error.empty()) {
    std::fprintf(stderr, "fcs-bench-pingpong: %s\n", r.error.c_str());
    return 1;
  }
  if (json) {
    std::printf(
        "{\n  \"transport\": \"%s\", \"transport_description\": \"%s\", \"writer_profile\": \"%s\", "
        "\"reader_profile\": \"%s\",\n",
        o.transport.c_str(), fcs::bench::transport_description(o.transport).c_str(), o.writer_profile.c_str(),
        o.reader_profile.c_str());
    std::printf("  \"paced_hz\": %.1f, \"cpu_us_per_round_trip\": %.1f,\n", o.paced_hz, r.cpu_us_per_round_trip);
    json_stats("paced", r.paced, false);
    json_stats("flat_out", r.flat_out, true);
    std::printf("}\n");
  } else {
    std::printf("AircraftState -> SurfaceState round trip, %s, %s / %s\n",
                fcs::bench::transport_description(o.transport).c_str(), o.writer_profile.c_str(),
                o.reader_profile.c_str());
    std::printf("%-10s %7s %9s %9s %9s %9s %7s %5s\n", "phase", "n", "p50_us", "p99_us", "max_us", "mean_us", "wall_s",
                "lost");
    print_stats(o.paced_hz > 0 ? "paced" : "paced(0)", r.paced);
    print_stats("flat_out", r.flat_out);
    std::printf("CPU time of both processes: %.1f us per round trip\n", r.cpu_us_per_round_trip);
  }
  return 0;
}
