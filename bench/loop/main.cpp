// fcs-bench-loop: the distributed loop against raw Fast DDS, in one run (issue 7).
//   1. the ping-pong floor (fcs::bench::run_pingpong: AircraftState -> SurfaceState, the loop's QoS
//      and transport, paced at 1 kHz and flat out), and the same over shared memory and data sharing
//      (the transports the loop leaves out; --skip-transports), with the CPU time per round trip;
//   2. the five-service realtime loop at 1 kHz for --seconds (deploy/launch.sh, paper-deadzone with
//      a shorter duration, its own domain): loop latency from the plant's metrics.json, tick
//      overruns, CPU and peak resident memory per service sampled from /proc/<pid> while it runs;
//      then the paced ping-pong again: latency_ratio = loop p50 / (2 x the mean of the two paced p50s);
//   3. the lockstep paper scenario (20 s sim) over DDS: steps per second against the bound of a
//      ping-pong with the lockstep loop profiles (flat out);
//   4. the in-process fcs-sim on the same scenario (real-time factor);
//   5. (2b) the realtime loop again, recorded by fcs-record: recorder_latency_ratio = its p50 / 2.'s.
// --json prints one JSON object with every figure, latency_ratio, lockstep_ratio and the targets.
// Not a test: a benchmark; missed targets are reported, the exit status is 0 whenever it measured.
#include "../pingpong/pingpong.hpp"
#include "fcs/config/services.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <fcntl.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <spawn.h>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

const std::vector<std::string> kServices = {"plant", "guidance", "controller", "allocator", "actuator_bank"};

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

int wait_exit(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// A number after "key": in a JSON text, searched from `from` (first match).
double json_number(const std::string& text, const std::string& key, std::size_t from = 0) {
  const auto k = text.find("\"" + key + "\"", from);
  if (k == std::string::npos) return NAN;
  const auto colon = text.find(':', k);
  return std::strtod(text.c_str() + colon + 1, nullptr);
}

// A scenario directory laid out as config/ is (presets resolve from the scenario's parent).
fs::path make_config_copy(const fs::path& tmp, const fs::path& src, double duration_s, const std::string& name) {
  fs::create_directories(tmp / "scenarios");
  // Copies, not links: the run uses one snapshot of the configuration even if the tree changes meanwhile.
  for (const char* d : {"aircraft", "actuators", "allocators", "controllers", "qos"}) {
    if (!fs::exists(tmp / d)) fs::copy(src / "config" / d, tmp / d, fs::copy_options::recursive);
  }
  if (!fs::exists(tmp / "services.yaml")) fs::copy_file(src / "config" / "services.yaml", tmp / "services.yaml");
  std::istringstream in(read_file(src / "config" / "scenarios" / "paper-deadzone.yaml"));
  std::ofstream out(tmp / "scenarios" / (name + ".yaml"));
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("duration_s:", 0) == 0) line = "duration_s: " + std::to_string(duration_s);
    out << line << '\n';
  }
  return tmp / "scenarios" / (name + ".yaml");
}

struct ProcSample {
  double t = 0;          // s since the run started
  long ticks = 0;        // utime + stime (clock ticks)
  long hwm_kb = 0, rss_kb = 0;
};

bool sample_proc(pid_t pid, double t, ProcSample& s) {
  std::ifstream st("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(st, line)) return false;
  const auto rp = line.rfind(')');
  if (rp == std::string::npos) return false;
  std::istringstream f(line.substr(rp + 2));
  std::string field;
  long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && (f >> field); ++i) {
    if (i == 14) utime = std::atol(field.c_str());
    if (i == 15) stime = std::atol(field.c_str());
  }
  s.t = t;
  s.ticks = utime + stime;
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) s.hwm_kb = std::atol(line.c_str() + 6);
    if (line.rfind("VmRSS:", 0) == 0) s.rss_kb = std::atol(line.c_str() + 6);
  }
  return true;
}

struct ServiceFigures {
  double cpu_s = 0;           // CPU seconds over the whole process life we saw
  double cpu_pct_steady = NAN;  // % of one core over the steady part of the run
  double hwm_mb = 0;
  double rss_mb = 0;
  bool seen = false;
};

struct RunResult {
  int attempts = 1;
  int exit_status = -1;
  double wall_s = 0;  // launch.sh start to exit
  std::string metrics;  // metrics.json text
  std::string launch_log;
  std::map<std::string, ServiceFigures> services;
};

RunResult run_launch(const fs::path& src, const fs::path& scenario, const char* mode, int domain, const fs::path& out,
                     double steady_skip_s, const std::vector<std::string>& extra_args) {
  RunResult r;
  const fs::path log = out.parent_path() / ("launch-" + out.filename().string() + ".log");
  const auto t0 = Clock::now();
  std::vector<std::string> args{(src / "deploy" / "launch.sh").string(), "--scenario", scenario.string(), "--mode", mode,
                                "--domain", std::to_string(domain), "--out", out.string()};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  const pid_t pid = spawn(args, log);
  if (pid < 0) return r;
  const long hz = sysconf(_SC_CLK_TCK);
  std::map<std::string, pid_t> pids;
  std::map<std::string, std::vector<ProcSample>> samples;
  int status = 0;
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    const double t = std::chrono::duration<double>(Clock::now() - t0).count();
    for (const auto& s : kServices) {
      if (!pids.count(s)) {
        const std::string p = read_file(out / (s + ".pid"));
        if (!p.empty()) pids[s] = static_cast<pid_t>(std::atol(p.c_str()));
      }
      if (pids.count(s)) {
        ProcSample ps;
        if (sample_proc(pids[s], t, ps)) samples[s].push_back(ps);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.metrics = read_file(out / "metrics.json");
  r.launch_log = read_file(log);
  for (const auto& s : kServices) {
    ServiceFigures f;
    const auto& v = samples[s];
    if (!v.empty()) {
      f.seen = true;
      f.cpu_s = static_cast<double>(v.back().ticks) / static_cast<double>(hz);
      for (const auto& x : v) {
        f.hwm_mb = std::max(f.hwm_mb, static_cast<double>(x.hwm_kb) / 1024.0);
        f.rss_mb = std::max(f.rss_mb, static_cast<double>(x.rss_kb) / 1024.0);
      }
      // Steady part: from steady_skip_s after the first sample (startup, discovery) to the last.
      const ProcSample* a = nullptr;
      for (const auto& x : v)
        if (x.t >= v.front().t + steady_skip_s) {
          a = &x;
          break;
        }
      if (a && v.back().t - a->t > 0.5) {
        f.cpu_pct_steady = 100.0 * static_cast<double>(v.back().ticks - a->ticks) / static_cast<double>(hz) / (v.back().t - a->t);
      }
    }
    r.services[s] = f;
  }
  return r;
}

// A run that fails (on a loaded machine a service can miss its liveliness lease) is tried once more.
RunResult run_launch_retry(const fs::path& src, const fs::path& scenario, const char* mode, int domain, const fs::path& out,
                           const std::vector<std::string>& extra_args = {}) {
  RunResult r = run_launch(src, scenario, mode, domain, out, 1.5, extra_args);
  if (r.exit_status != 0) {
    fs::rename(out, out.string() + "-failed-attempt");
    r = run_launch(src, scenario, mode, domain, out, 1.5, extra_args);
    r.attempts = 2;
  }
  return r;
}

// "N steps (S s sim) in W s wall" from the launch log.
bool parse_summary(const std::string& log, double& steps, double& wall) {
  std::smatch m;
  const std::regex re(R"(([0-9]+) steps \([0-9.]+ s sim\) in ([0-9.]+) s wall)");
  if (!std::regex_search(log, m, re)) return false;
  steps = std::stod(m[1]);
  wall = std::stod(m[2]);
  return true;
}

std::string self_dir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  return n > 0 ? fs::path(std::string(buf, static_cast<std::size_t>(n))).parent_path().string() : std::string(".");
}

std::string num(double x) {
  if (!std::isfinite(x)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

struct Target {
  std::string name, rule;
  double value, limit;
  bool met;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fcs-bench-loop: the five-service loop against the raw Fast DDS ping-pong floor, in one run"};
  bool json = false, skip_lockstep = false, skip_recorder = false, skip_transports = false;
  double seconds = 10.0;
  int domain = 60;
  std::size_t count = 5000;
  std::string keep;
  app.add_flag("--json", json, "print one JSON object");
  app.add_option("--seconds", seconds, "realtime loop duration (sim = wall seconds)")->capture_default_str();
  app.add_option("--domain", domain, "first of the four DDS domain ids used (ping-pong, realtime, lockstep, realtime recorded)")->capture_default_str();
  app.add_option("--count", count, "ping-pong round trips per phase")->capture_default_str();
  app.add_option("--keep", keep, "keep the run directories (logs, traces, RTT dump) in this directory");
  app.add_flag("--skip-lockstep", skip_lockstep, "leave out the lockstep and fcs-sim runs");
  app.add_flag("--skip-recorder", skip_recorder, "leave out the realtime run recorded by fcs-record");
  app.add_flag("--skip-transports", skip_transports,
               "leave out the ping-pong over shared memory and data sharing (the transports the loop does not use)");
  CLI11_PARSE(app, argc, argv);

  const fs::path src = FCS_SOURCE_DIR;
  const fs::path bin = self_dir();
  fs::path tmp;
  if (keep.empty()) {
    char templ[] = "/tmp/fcs-bench-loop.XXXXXX";
    tmp = mkdtemp(templ);
  } else {
    tmp = keep;
    // A directory of an earlier run would hand this one its config copy and its <service>.pid files.
    std::error_code ec;
    if (fs::exists(tmp) && !fs::is_empty(tmp, ec)) {
      std::fprintf(stderr, "fcs-bench-loop: --keep %s: the directory is not empty (an earlier run's?); give a new or empty one\n",
                   tmp.c_str());
      return 2;
    }
    fs::create_directories(tmp);
  }
  auto note = [&](const char* what) {
    if (!json) std::fprintf(stderr, "fcs-bench-loop: %s\n", what);
  };
  setenv("FCS_BIN_DIR", bin.c_str(), 0);

  // 1. The floor.
  note("ping-pong floor");
  fcs::bench::PingPongOptions po;
  po.domain = domain;
  po.qos_file = fcs::bench::default_qos_file();
  po.count = count;
  po.self_exe = (bin / "fcs-bench-pingpong").string();
  po.dump_file = (tmp / "pingpong-rtt.csv").string();
  // The realtime floor runs under the realtime services' scheduling (SCHED_FIFO at
  // realtime_fifo_priority), the lockstep floor below under the normal one, as lockstep services do.
  int fifo_priority = 0;
  try {
    fifo_priority = fcs::config::load_services_config((src / "config" / "services.yaml").string()).realtime_fifo_priority;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs-bench-loop: %s\n", e.what());
    return 2;
  }
  po.fifo_priority = fifo_priority;
  const auto pp = fcs::bench::run_pingpong(po);
  if (!pp.error.empty()) {
    std::fprintf(stderr, "fcs-bench-loop: ping-pong: %s\n", pp.error.c_str());
    return 1;
  }

  // 1b. The same floor over the transports the loop leaves out (config/qos/fcs_profiles.xml says why):
  // what they would buy on this machine, measured rather than assumed.
  std::vector<std::pair<std::string, fcs::bench::PingPongResult>> floors = {{"udp", pp}};
  if (!skip_transports) {
    for (const std::string t : {"shm", "datasharing"}) {
      note(("ping-pong floor over " + t).c_str());
      fcs::bench::PingPongOptions o = po;
      o.transport = t;
      o.dump_file.clear();
      floors.emplace_back(t, fcs::bench::run_pingpong(o));
      if (!floors.back().second.error.empty()) {
        std::fprintf(stderr, "fcs-bench-loop: ping-pong over %s: %s\n", t.c_str(), floors.back().second.error.c_str());
        return 1;
      }
    }
  }

  // 2. The realtime loop.
  note("realtime loop");
  const fs::path cfg = tmp / "config";
  const auto rt_scn = make_config_copy(cfg, src, seconds, "paper-deadzone-short");
  const auto rt = run_launch_retry(src, rt_scn, "realtime", domain + 1, tmp / "realtime");
  const double lat_p50 = json_number(rt.metrics, "p50"), lat_p99 = json_number(rt.metrics, "p99"),
               lat_max = json_number(rt.metrics, "max", rt.metrics.find("loop_latency_us"));
  const double lat_n = json_number(rt.metrics, "loop_latency_samples");
  const double overruns = json_number(rt.metrics, "realtime_tick_overruns");
  const std::size_t jit_at = rt.metrics.find("tick_jitter_us");
  const double jit_p50 = json_number(rt.metrics, "p50", jit_at), jit_p99 = json_number(rt.metrics, "p99", jit_at),
               jit_max = json_number(rt.metrics, "max", jit_at);
  const double unanswered = json_number(rt.metrics, "realtime_steps_without_surface_state");
  const double rt_steps = json_number(rt.metrics, "steps");
  const double rt_deadline_misses = json_number(rt.metrics, "deadline_misses");
  // The paced floor again right after the loop: on this VM the paced p50 drifts by tens of percent
  // from one minute to the next (the host's load, idle wake-ups), so the loop is compared with the
  // mean of the floor measured just before and just after it.
  note("ping-pong floor again, after the realtime loop");
  fcs::bench::PingPongOptions po_after = po;
  po_after.dump_file.clear();
  const auto pp_after = fcs::bench::run_pingpong(po_after);
  if (!pp_after.error.empty()) {
    std::fprintf(stderr, "fcs-bench-loop: ping-pong after the loop: %s\n", pp_after.error.c_str());
    return 1;
  }
  const double floor_paced_p50_us = 0.5 * (pp.paced.p50_us + pp_after.paced.p50_us);
  const double latency_ratio = lat_p50 / (2.0 * floor_paced_p50_us);
  // What one step costs the machine: every service's CPU time over the run per step.
  double loop_cpu_s = 0;
  for (const auto& sname : kServices) loop_cpu_s += rt.services.at(sname).cpu_s;
  const double loop_cpu_us_per_step = rt_steps > 0 ? loop_cpu_s / rt_steps * 1e6 : 0.0;

  // 2b. The same realtime loop recorded by fcs-record (deploy/launch.sh --record): what recording
  // costs the loop (issue 5: < 5 % at p50).
  double rec_p50 = NAN, rec_p99 = NAN, recorder_latency_ratio = NAN;
  int rec_status = -1, rec_attempts = 0;
  if (!skip_recorder) {
    note("realtime loop with fcs-record");
    const auto rec = run_launch_retry(src, rt_scn, "realtime", domain + 3, tmp / "realtime-recorded",
                                      {"--record", (tmp / "realtime-recorded.mcap").string()});
    rec_status = rec.exit_status;
    rec_attempts = rec.attempts;
    rec_p50 = json_number(rec.metrics, "p50");
    rec_p99 = json_number(rec.metrics, "p99");
    recorder_latency_ratio = rec_p50 / lat_p50;
  }

  // 3. Lockstep paper scenario, 20 s sim.
  double ls_steps = NAN, ls_run_wall = NAN, ls_total_wall = NAN, ls_sps = NAN, sim_wall = NAN;
  int ls_status = -1, sim_status = -1, ls_attempts = 0;
  // The lockstep loop's floor is the ping-pong with the lockstep loop profiles (no deadline: each
  // sample then costs Fast DDS no deadline-timer restarts, so it is faster than the realtime one),
  // flat out, since lockstep runs as fast as the chain answers.
  fcs::bench::PingPongResult pp_ls;
  if (!skip_lockstep) {
    note("ping-pong floor with the lockstep profiles");
    fcs::bench::PingPongOptions o = po;
    o.writer_profile = "fcs_loop_writer_lockstep";
    o.reader_profile = "fcs_loop_reader_lockstep";
    o.fifo_priority = 0;
    o.dump_file.clear();
    pp_ls = fcs::bench::run_pingpong(o);
    if (!pp_ls.error.empty()) {
      std::fprintf(stderr, "fcs-bench-loop: ping-pong with the lockstep profiles: %s\n", pp_ls.error.c_str());
      return 1;
    }
  }
  const double rtt_for_bound_us = pp_ls.flat_out.p50_us;
  const double ls_bound_sps = 1e6 / (2.5 * rtt_for_bound_us);
  if (!skip_lockstep) {
    note("lockstep paper scenario (20 s sim)");
    const auto ls_scn = make_config_copy(cfg, src, 20.0, "paper-deadzone-20s");
    const auto ls = run_launch_retry(src, ls_scn, "lockstep", domain + 2, tmp / "lockstep");
    ls_status = ls.exit_status;
    ls_attempts = ls.attempts;
    ls_total_wall = ls.wall_s;
    if (parse_summary(ls.launch_log, ls_steps, ls_run_wall)) ls_sps = ls_steps / ls_run_wall;
    // 4. In-process fcs-sim.
    note("in-process fcs-sim (20 s sim)");
    const auto t0 = Clock::now();
    const pid_t p = spawn({(bin / "fcs-sim").string(), "--scenario", ls_scn.string(), "--out", (tmp / "sim").string(), "--quiet"},
                          tmp / "sim.log");
    sim_status = p > 0 ? wait_exit(p) : -1;
    sim_wall = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  const double lockstep_ratio = ls_sps / ls_bound_sps;
  const double sim_rt_factor = 20.0 / sim_wall;

  // Targets (issue 7).
  std::vector<Target> targets;
  targets.push_back({"loop_p50_vs_floor", "latency_ratio <= 1.25", latency_ratio, 1.25, latency_ratio <= 1.25});
  targets.push_back({"loop_p99_us", "loop p99 < 1000 us at 1 kHz", lat_p99, 1000, lat_p99 < 1000});
  if (!skip_recorder) {
    targets.push_back({"recorder_latency_ratio", "recorded / unrecorded loop p50 < 1.05", recorder_latency_ratio, 1.05,
                       recorder_latency_ratio < 1.05});
  }
  if (!skip_lockstep) {
    targets.push_back({"lockstep_vs_floor", "lockstep_ratio >= 0.8", lockstep_ratio, 0.8, lockstep_ratio >= 0.8});
    targets.push_back({"lockstep_20s_wall_s", "20 s paper scenario, five processes, < 10 s wall", ls_run_wall, 10, ls_run_wall < 10});
    targets.push_back({"fcs_sim_realtime_factor", "fcs-sim >= 1000x real time", sim_rt_factor, 1000, sim_rt_factor >= 1000});
  }
  for (const auto& s : kServices) {
    const auto& f = rt.services.at(s);
    targets.push_back({s + "_hwm_mb", "resident memory (VmHWM) < 40 MB", f.hwm_mb, 40, f.seen && f.hwm_mb < 40});
    targets.push_back({s + "_cpu_pct", "CPU < 15 % of a core at 1 kHz", f.cpu_pct_steady, 15, f.cpu_pct_steady < 15});
  }
  std::size_t met = 0;
  for (const auto& t : targets) met += t.met ? 1 : 0;
  double load1 = NAN;
  {
    std::ifstream la("/proc/loadavg");
    la >> load1;
  }

  if (json) {
    auto stats = [](const fcs::bench::RttStats& s) {
      return "{\"samples\": " + std::to_string(s.samples) + ", \"p50_us\": " + num(s.p50_us) + ", \"p99_us\": " + num(s.p99_us) +
             ", \"max_us\": " + num(s.max_us) + ", \"mean_us\": " + num(s.mean_us) + ", \"lost\": " + std::to_string(s.lost) + "}";
    };
    std::printf("{\n");
    std::printf("  \"machine\": {\"cpus\": %ld, \"load_avg_1min_at_end\": %s},\n", sysconf(_SC_NPROCESSORS_ONLN), num(load1).c_str());
    std::printf("  \"pingpong\": {\"transport\": \"UDPv4 loopback\", \"profiles\": \"fcs_loop_writer_realtime/fcs_loop_reader_realtime\", "
                "\"sched_fifo_priority\": %d, \"paced_1khz\": %s, \"flat_out\": %s, \"cpu_us_per_round_trip\": %s},\n",
                fifo_priority, stats(pp.paced).c_str(), stats(pp.flat_out).c_str(), num(pp.cpu_us_per_round_trip).c_str());
    std::printf("  \"pingpong_after_realtime\": {\"paced_1khz\": %s, \"flat_out\": %s}, \"floor_paced_p50_us\": %s,\n",
                stats(pp_after.paced).c_str(), stats(pp_after.flat_out).c_str(), num(floor_paced_p50_us).c_str());
    std::printf("  \"transports\": {");
    for (std::size_t i = 0; i < floors.size(); ++i) {
      const auto& [t, r] = floors[i];
      std::printf("%s\"%s\": {\"paced_1khz_p50_us\": %s, \"flat_out_p50_us\": %s, \"flat_out_p99_us\": %s, \"cpu_us_per_round_trip\": %s}",
                  i ? ", " : "", t.c_str(), num(r.paced.p50_us).c_str(), num(r.flat_out.p50_us).c_str(), num(r.flat_out.p99_us).c_str(),
                  num(r.cpu_us_per_round_trip).c_str());
    }
    std::printf("},\n");
    std::printf("  \"realtime\": {\"seconds\": %s, \"attempts\": %d, \"exit_status\": %d, \"steps\": %s, \"loop_latency_us\": {\"p50\": %s, \"p99\": %s, "
                "\"max\": %s, \"samples\": %s}, \"tick_jitter_us\": {\"p50\": %s, \"p99\": %s, \"max\": %s}, "
                "\"tick_overruns\": %s, \"steps_without_surface_state\": %s, \"deadline_misses\": %s,\n    \"services\": {",
                num(seconds).c_str(), rt.attempts, rt.exit_status, num(rt_steps).c_str(), num(lat_p50).c_str(), num(lat_p99).c_str(),
                num(lat_max).c_str(), num(lat_n).c_str(), num(jit_p50).c_str(), num(jit_p99).c_str(), num(jit_max).c_str(),
                num(overruns).c_str(), num(unanswered).c_str(),
                num(rt_deadline_misses).c_str());
    bool first = true;
    for (const auto& s : kServices) {
      const auto& f = rt.services.at(s);
      std::printf("%s\"%s\": {\"cpu_s\": %s, \"cpu_pct_of_core\": %s, \"vm_hwm_mb\": %s, \"vm_rss_max_mb\": %s}", first ? "" : ", ",
                  s.c_str(), num(f.cpu_s).c_str(), num(f.cpu_pct_steady).c_str(), num(f.hwm_mb).c_str(), num(f.rss_mb).c_str());
      first = false;
    }
    std::printf("}, \"cpu_us_per_step_all_services\": %s},\n", num(loop_cpu_us_per_step).c_str());
    std::printf("  \"lockstep\": {\"attempts\": %d, \"exit_status\": %d, \"steps\": %s, \"run_wall_s\": %s, \"launch_wall_s\": %s, \"steps_per_s\": %s, "
                "\"bound_steps_per_s\": %s, \"bound_rule\": \"1 / (2.5 x flat-out ping-pong RTT p50, lockstep profiles)\", "
                "\"pingpong_lockstep_profiles\": {\"paced_1khz\": %s, \"flat_out\": %s, \"cpu_us_per_round_trip\": %s}},\n",
                ls_attempts, ls_status, num(ls_steps).c_str(), num(ls_run_wall).c_str(), num(ls_total_wall).c_str(), num(ls_sps).c_str(),
                num(ls_bound_sps).c_str(), stats(pp_ls.paced).c_str(), stats(pp_ls.flat_out).c_str(),
                num(pp_ls.cpu_us_per_round_trip).c_str());
    std::printf("  \"fcs_sim\": {\"exit_status\": %d, \"wall_s\": %s, \"realtime_factor\": %s},\n", sim_status, num(sim_wall).c_str(),
                num(sim_rt_factor).c_str());
    std::printf("  \"latency_ratio\": %s,\n  \"latency_ratio_rule\": \"loop p50 / (2 x mean paced 1 kHz ping-pong p50, before and after the loop)\",\n",
                num(latency_ratio).c_str());
    std::printf("  \"lockstep_ratio\": %s,\n", num(lockstep_ratio).c_str());
    std::printf("  \"realtime_recorded\": {\"attempts\": %d, \"exit_status\": %d, \"loop_latency_us\": {\"p50\": %s, \"p99\": %s}},\n",
                rec_attempts, rec_status, num(rec_p50).c_str(), num(rec_p99).c_str());
    std::printf("  \"recorder_latency_ratio\": %s,\n  \"recorder_latency_ratio_rule\": \"loop p50 with fcs-record / without\",\n",
                num(recorder_latency_ratio).c_str());
    std::printf("  \"targets\": {");
    first = true;
    for (const auto& t : targets) {
      std::printf("%s\n    \"%s\": {\"rule\": \"%s\", \"value\": %s, \"met\": %s}", first ? "" : ",", t.name.c_str(), t.rule.c_str(),
                  num(t.value).c_str(), t.met ? "true" : "false");
      first = false;
    }
    std::printf("\n  },\n  \"targets_met\": %zu, \"targets_total\": %zu, \"run_dir\": \"%s\"\n}\n", met, targets.size(), tmp.c_str());
  } else {
    std::printf("machine: %ld CPUs, 1-min load average at the end %.2f\n\n", sysconf(_SC_NPROCESSORS_ONLN), load1);
    std::printf("ping-pong floor (AircraftState -> SurfaceState, UDPv4 loopback, loop realtime QoS, SCHED_FIFO %d)\n",
                fifo_priority);
    std::printf("  %-12s %8s %10s %10s %10s\n", "phase", "n", "p50_us", "p99_us", "max_us");
    std::printf("  %-12s %8zu %10.1f %10.1f %10.1f\n", "paced 1 kHz", pp.paced.samples, pp.paced.p50_us, pp.paced.p99_us, pp.paced.max_us);
    std::printf("  %-12s %8zu %10.1f %10.1f %10.1f\n", "flat out", pp.flat_out.samples, pp.flat_out.p50_us, pp.flat_out.p99_us,
                pp.flat_out.max_us);
    std::printf("  %-12s %8zu %10.1f %10.1f %10.1f  (after the realtime loop)\n", "paced 1 kHz", pp_after.paced.samples,
                pp_after.paced.p50_us, pp_after.paced.p99_us, pp_after.paced.max_us);
    std::printf("  CPU of both processes: %.1f us per round trip\n\n", pp.cpu_us_per_round_trip);
    if (floors.size() > 1) {
      std::printf("the same ping-pong per transport (the loop uses udp)\n");
      std::printf("  %-12s %14s %14s %14s %14s\n", "transport", "paced_p50_us", "flat_p50_us", "flat_p99_us", "cpu_us_per_rt");
      for (const auto& [t, r] : floors) {
        std::printf("  %-12s %14.1f %14.1f %14.1f %14.1f\n", t.c_str(), r.paced.p50_us, r.flat_out.p50_us, r.flat_out.p99_us,
                    r.cpu_us_per_round_trip);
      }
      std::printf("\n");
    }
    std::printf("realtime loop, 1 kHz, %.0f s (exit %d, attempts %d): latency p50 %.1f us, p99 %.1f us, max %.1f us over %.0f steps\n", seconds,
                rt.exit_status, rt.attempts, lat_p50, lat_p99, lat_max, lat_n);
    std::printf("  plant tick jitter (wake-up lateness) p50 %.1f us, p99 %.1f us, max %.1f us; tick overruns %.0f, steps without "
                "surface state %.0f, deadline misses %.0f\n",
                jit_p50, jit_p99, jit_max, overruns, unanswered, rt_deadline_misses);
    std::printf("  %-14s %8s %10s %10s\n", "service", "cpu_s", "cpu_%core", "VmHWM_MB");
    for (const auto& s : kServices) {
      const auto& f = rt.services.at(s);
      std::printf("  %-14s %8.2f %10.1f %10.1f\n", s.c_str(), f.cpu_s, f.cpu_pct_steady, f.hwm_mb);
    }
    std::printf("  CPU of the five services: %.1f us per step\n", loop_cpu_us_per_step);
    std::printf("  latency_ratio = p50 / (2 x mean paced RTT p50 before/after, %.1f us) = %.2f\n\n", floor_paced_p50_us, latency_ratio);
    if (!skip_recorder) {
      std::printf("realtime loop recorded by fcs-record (exit %d, attempts %d): latency p50 %.1f us, p99 %.1f us; "
                  "recorder_latency_ratio = %.3f\n\n", rec_status, rec_attempts, rec_p50, rec_p99, recorder_latency_ratio);
    }
    if (!skip_lockstep) {
      std::printf("lockstep paper scenario, 20 s sim (exit %d, attempts %d): %.0f steps in %.2f s (launch total %.2f s) = %.0f steps/s\n", ls_status,
                  ls_attempts, ls_steps, ls_run_wall, ls_total_wall, ls_sps);
      std::printf("  bound 1 / (2.5 x flat-out RTT p50 %.1f us, lockstep profiles) = %.0f steps/s; lockstep_ratio = %.2f\n",
                  rtt_for_bound_us, ls_bound_sps,
                  lockstep_ratio);
      std::printf("in-process fcs-sim, 20 s sim: %.3f s wall = %.0fx real time (exit %d)\n\n", sim_wall, sim_rt_factor, sim_status);
    }
    std::printf("targets (issue 7): %zu of %zu met\n", met, targets.size());
    for (const auto& t : targets)
      std::printf("  %-4s %-26s %10.2f  (%s)\n", t.met ? "met" : "MISS", t.name.c_str(), t.value, t.rule.c_str());
    std::printf("run directory: %s\n", tmp.c_str());
  }
  return 0;
}
