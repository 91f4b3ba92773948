// fcs-bench-loop: the distributed loop against raw Fast DDS, in one run.
//   1. the ping-pong floor (fcs::bench::run_pingpong: AircraftState -> SurfaceState, the loop's QoS
//      and transport, paced at 1 kHz and flat out), and the same over shared memory and data sharing
//      (the transports the loop leaves out; --skip-transports), with the CPU time per round trip;
//   2. the five-service realtime loop at --rate (1 kHz) for --seconds (deploy/launch.sh, paper-deadzone with
//      a shorter duration, its own domain): loop latency from the plant's metrics.json, tick
//      overruns, CPU, peak resident memory and VmRSS growth (from a tenth of the run to 95 % of it) per
//      service sampled from /proc/<pid> while it runs;
//      then the paced ping-pong again: latency_ratio = loop p50 / (2 x the mean of the two paced p50s);
//   3. the lockstep paper scenario (20 s sim) over DDS: steps per second against the bound of a
//      ping-pong with the lockstep loop profiles (flat out);
//   4. the in-process fcs-sim on the same scenario (real-time factor);
//   5. (2b) the realtime loop again, recorded by fcs-record: recorder_latency_ratio = its p50 / 2.'s;
//   6. --secure: 2. and 3. under DDS-Security with SIGN and with ENCRYPT governance;
//   7. --netns: 2. over three network namespaces, against a ping-pong across the same veth link.
// --json prints one JSON object with every figure, latency_ratio, lockstep_ratio and the targets.
// Not a test: a benchmark; missed targets are reported, the exit status is 0 whenever it measured.
#include "../pingpong/pingpong.hpp"
#include "fcs/config/services.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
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
// step_s > 0 replaces the scenario's step (the realtime loop's rate).
fs::path make_config_copy(const fs::path& tmp, const fs::path& src, double duration_s, const std::string& name,
                          double step_s = 0.0) {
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
    if (step_s > 0.0 && line.rfind("step_s:", 0) == 0) {
      std::ostringstream step;
      step.precision(17);
      step << "step_s: " << step_s;
      line = step.str();
    }
    out << line << '\n';
  }
  return tmp / "scenarios" / (name + ".yaml");
}

struct ProcSample {
  double t = 0;    // s since the run started
  long ticks = 0;  // utime + stime (clock ticks)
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
  double cpu_s = 0;             // CPU seconds over the whole process life we saw
  double cpu_pct_steady = NAN;  // % of one core over the steady part of the run
  double hwm_mb = 0;
  double rss_mb = 0;
  double rss_growth_mb = NAN;  // VmRSS at 95 % of the sampled time minus VmRSS at a tenth of it
  bool seen = false;
};

struct RunResult {
  int attempts = 1;
  int exit_status = -1;
  double wall_s = 0;    // launch.sh start to exit
  std::string metrics;  // metrics.json text
  std::string launch_log;
  std::map<std::string, ServiceFigures> services;
};

RunResult run_launch(const fs::path& src, const fs::path& scenario, const char* mode, int domain, const fs::path& out,
                     double steady_skip_s, const std::vector<std::string>& extra_args) {
  RunResult r;
  const fs::path log = out.parent_path() / ("launch-" + out.filename().string() + ".log");
  const auto t0 = Clock::now();
  std::vector<std::string> args{(src / "deploy" / "launch.sh").string(),
                                "--scenario",
                                scenario.string(),
                                "--mode",
                                mode,
                                "--domain",
                                std::to_string(domain),
                                "--out",
                                out.string()};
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
      // Memory that grows with the run's length: from a tenth of the sampled time (60 s of 600 s) to
      // 95 % of it (the last samples are the exit, which frees the DDS participant).
      const double span = v.back().t - v.front().t;
      const ProcSample* from = nullptr;
      const ProcSample* to = nullptr;
      for (const auto& x : v) {
        if (!from && x.t >= v.front().t + 0.1 * span) from = &x;
        if (x.t <= v.front().t + 0.95 * span) to = &x;
      }
      if (from && to && to->t > from->t) f.rss_growth_mb = static_cast<double>(to->rss_kb - from->rss_kb) / 1024.0;
      if (a && v.back().t - a->t > 0.5) {
        f.cpu_pct_steady =
            100.0 * static_cast<double>(v.back().ticks - a->ticks) / static_cast<double>(hz) / (v.back().t - a->t);
      }
    }
    r.services[s] = f;
  }
  return r;
}

// A run that fails (on a loaded machine a service can miss its liveliness lease) is tried once more.
RunResult run_launch_retry(const fs::path& src, const fs::path& scenario, const char* mode, int domain,
                           const fs::path& out, const std::vector<std::string>& extra_args = {}) {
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

struct Options {
  bool json = false, skip_lockstep = false, skip_recorder = false, skip_transports = false, secure = false;
  bool netns = false;
  double seconds = 10.0;
  int rate_hz = 1000;
  int domain = 60;
  std::size_t count = 5000;
  std::string keep;
};

void add_options(CLI::App& app, Options& o) {
  app.add_flag("--json", o.json, "print one JSON object");
  app.add_option("--seconds", o.seconds, "realtime loop duration (sim = wall seconds)")->capture_default_str();
  app.add_option("--rate", o.rate_hz,
                 "the realtime loops' rate in Hz (the scenario's step_s = 1 / rate; lockstep keeps the paper's)")
      ->check(CLI::Range(1, 20000))
      ->capture_default_str();
  app.add_option("--domain", o.domain,
                 "first of the four DDS domain ids used (ping-pong, realtime, lockstep, realtime recorded)")
      ->capture_default_str();
  app.add_option("--count", o.count, "ping-pong round trips per phase")->capture_default_str();
  app.add_option("--keep", o.keep, "keep the run directories (logs, traces, RTT dump) in this directory");
  app.add_flag("--skip-lockstep", o.skip_lockstep, "leave out the lockstep and fcs-sim runs");
  app.add_flag("--skip-recorder", o.skip_recorder, "leave out the realtime run recorded by fcs-record");
  app.add_flag("--secure", o.secure,
               "also the realtime and lockstep loops under DDS-Security, with SIGN and ENCRYPT governance "
               "(keystores made by deploy/security/make-keystore.sh), beside the plain runs");
  app.add_flag("--netns", o.netns,
               "also the realtime loop over three network namespaces (deploy/netns.sh; needs root), against a "
               "ping-pong across the same veth link");
  app.add_flag("--skip-transports", o.skip_transports,
               "leave out the ping-pong over shared memory and data sharing (the transports the loop does not use)");
}

// The run directory: a new temporary one, or --keep's, which must be new or empty (a directory with
// files from another run would hand this one its config copy and its <service>.pid files).
std::optional<fs::path> make_run_dir(const std::string& keep) {
  if (keep.empty()) {
    char templ[] = "/tmp/fcs-bench-loop.XXXXXX";
    return fs::path(mkdtemp(templ));
  }
  const fs::path tmp = keep;
  std::error_code ec;
  if (fs::exists(tmp) && !fs::is_empty(tmp, ec)) {
    std::fprintf(stderr,
                 "fcs-bench-loop: --keep %s: the directory is not empty (an earlier run's?); give a new or empty one\n",
                 tmp.c_str());
    return std::nullopt;
  }
  fs::create_directories(tmp);
  return tmp;
}

// The realtime loop's own figures, from the plant's metrics.json.
struct LoopMetrics {
  double lat_p50, lat_p99, lat_max, lat_n;
  double overruns;
  double jit_p50, jit_p99, jit_max;
  double unanswered;
  double steps;
  double deadline_misses;
};

LoopMetrics loop_metrics(const std::string& metrics) {
  LoopMetrics m{};
  m.lat_p50 = json_number(metrics, "p50");
  m.lat_p99 = json_number(metrics, "p99");
  m.lat_max = json_number(metrics, "max", metrics.find("loop_latency_us"));
  m.lat_n = json_number(metrics, "loop_latency_samples");
  m.overruns = json_number(metrics, "realtime_tick_overruns");
  const std::size_t jit_at = metrics.find("tick_jitter_us");
  m.jit_p50 = json_number(metrics, "p50", jit_at);
  m.jit_p99 = json_number(metrics, "p99", jit_at);
  m.jit_max = json_number(metrics, "max", jit_at);
  m.unanswered = json_number(metrics, "realtime_steps_without_surface_state");
  m.steps = json_number(metrics, "steps");
  m.deadline_misses = json_number(metrics, "deadline_misses");
  return m;
}

// The measurements, phase by phase (the numbers in the comment at the top of this file).
class Bench {
 public:
  Bench(const Options& o, fs::path src, fs::path bin, fs::path tmp)
      : o_(o), src_(std::move(src)), bin_(std::move(bin)), tmp_(std::move(tmp)), cfg_(tmp_ / "config") {}

  // Runs every phase; the exit status of the program when one cannot measure (2 config, 1 ping-pong),
  // else 0.
  int run() {
    if (const int rc = floor(); rc != 0) return rc;
    if (!transport_floors()) return 1;
    if (!realtime()) return 1;
    if (!o_.skip_recorder) realtime_recorded();
    if (!o_.skip_lockstep && !lockstep_floor()) return 1;
    rtt_for_bound_us_ = pp_ls_.flat_out.p50_us;
    ls_bound_sps_ = 1e6 / (2.5 * rtt_for_bound_us_);
    if (!o_.skip_lockstep) lockstep_and_sim();
    if (o_.secure && !secured()) return 1;
    if (o_.netns && !over_namespaces()) return 1;
    lockstep_ratio_ = ls_sps_ / ls_bound_sps_;
    sim_rt_factor_ = 20.0 / sim_wall_;
    collect_targets();
    {
      std::ifstream la("/proc/loadavg");
      la >> load1_;
    }
    return 0;
  }

  void print_json() const;
  void print_text() const;

 private:
  void note(const char* what) const {
    if (!o_.json) std::fprintf(stderr, "fcs-bench-loop: %s\n", what);
  }

  // 1. The floor. The realtime floor runs under the realtime services' scheduling (SCHED_FIFO at
  // realtime_fifo_priority), the lockstep floor (lockstep_floor) under the normal one, as lockstep
  // services do.
  int floor() {
    note("ping-pong floor");
    po_.domain = o_.domain;
    po_.qos_file = fcs::bench::default_qos_file();
    po_.count = o_.count;
    po_.self_exe = (bin_ / "fcs-bench-pingpong").string();
    po_.dump_file = (tmp_ / "pingpong-rtt.csv").string();
    try {
      fifo_priority_ =
          fcs::config::load_services_config((src_ / "config" / "services.yaml").string()).realtime_fifo_priority;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "fcs-bench-loop: %s\n", e.what());
      return 2;
    }
    po_.fifo_priority = fifo_priority_;
    pp_ = fcs::bench::run_pingpong(po_);
    if (!pp_.error.empty()) {
      std::fprintf(stderr, "fcs-bench-loop: ping-pong: %s\n", pp_.error.c_str());
      return 1;
    }
    return 0;
  }

  // 1b. The same floor over the transports the loop leaves out (config/qos/fcs_profiles.xml says why):
  // what they would buy on this machine, measured rather than assumed.
  bool transport_floors() {
    floors_ = {{"udp", pp_}};
    if (o_.skip_transports) return true;
    for (const std::string t : {"shm", "datasharing"}) {
      note(("ping-pong floor over " + t).c_str());
      fcs::bench::PingPongOptions o = po_;
      o.transport = t;
      o.dump_file.clear();
      floors_.emplace_back(t, fcs::bench::run_pingpong(o));
      if (!floors_.back().second.error.empty()) {
        std::fprintf(stderr, "fcs-bench-loop: ping-pong over %s: %s\n", t.c_str(), floors_.back().second.error.c_str());
        return false;
      }
    }
    return true;
  }

  // 2. The realtime loop, then the paced floor again: on this VM the paced p50 drifts by tens of
  // percent from one minute to the next (the host's load, idle wake-ups), so the loop is compared
  // with the mean of the floor measured just before and just after it.
  bool realtime() {
    note("realtime loop");
    rt_scn_ = make_config_copy(cfg_, src_, o_.seconds, "paper-deadzone-short", 1.0 / o_.rate_hz);
    rt_ = run_launch_retry(src_, rt_scn_, "realtime", o_.domain + 1, tmp_ / "realtime");
    m_ = loop_metrics(rt_.metrics);
    note("ping-pong floor again, after the realtime loop");
    fcs::bench::PingPongOptions po_after = po_;
    po_after.dump_file.clear();
    pp_after_ = fcs::bench::run_pingpong(po_after);
    if (!pp_after_.error.empty()) {
      std::fprintf(stderr, "fcs-bench-loop: ping-pong after the loop: %s\n", pp_after_.error.c_str());
      return false;
    }
    floor_paced_p50_us_ = 0.5 * (pp_.paced.p50_us + pp_after_.paced.p50_us);
    latency_ratio_ = m_.lat_p50 / (2.0 * floor_paced_p50_us_);
    // What one step costs the machine: every service's CPU time over the run per step.
    double loop_cpu_s = 0;
    for (const auto& sname : kServices) loop_cpu_s += rt_.services.at(sname).cpu_s;
    loop_cpu_us_per_step_ = m_.steps > 0 ? loop_cpu_s / m_.steps * 1e6 : 0.0;
    return true;
  }

  // 2b. The same realtime loop recorded by fcs-record (deploy/launch.sh --record): what recording
  // costs the loop (target: < 5 % at p50).
  void realtime_recorded() {
    note("realtime loop with fcs-record");
    const auto rec = run_launch_retry(src_, rt_scn_, "realtime", o_.domain + 3, tmp_ / "realtime-recorded",
                                      {"--record", (tmp_ / "realtime-recorded.mcap").string()});
    rec_status_ = rec.exit_status;
    rec_attempts_ = rec.attempts;
    rec_p50_ = json_number(rec.metrics, "p50");
    rec_p99_ = json_number(rec.metrics, "p99");
    recorder_latency_ratio_ = rec_p50_ / m_.lat_p50;
  }

  // The lockstep loop's floor is the ping-pong with the lockstep loop profiles (no deadline: each
  // sample then costs Fast DDS no deadline-timer restarts, so it is faster than the realtime one),
  // flat out, since lockstep runs as fast as the chain answers.
  bool lockstep_floor() {
    note("ping-pong floor with the lockstep profiles");
    fcs::bench::PingPongOptions o = po_;
    o.writer_profile = "fcs_loop_writer_lockstep";
    o.reader_profile = "fcs_loop_reader_lockstep";
    o.fifo_priority = 0;
    o.dump_file.clear();
    pp_ls_ = fcs::bench::run_pingpong(o);
    if (!pp_ls_.error.empty()) {
      std::fprintf(stderr, "fcs-bench-loop: ping-pong with the lockstep profiles: %s\n", pp_ls_.error.c_str());
      return false;
    }
    return true;
  }

  // 3. The lockstep paper scenario, 20 s sim, over DDS; 4. the same in the in-process fcs-sim.
  void lockstep_and_sim() {
    note("lockstep paper scenario (20 s sim)");
    const auto ls_scn = make_config_copy(cfg_, src_, 20.0, "paper-deadzone-20s");
    const auto ls = run_launch_retry(src_, ls_scn, "lockstep", o_.domain + 2, tmp_ / "lockstep");
    ls_status_ = ls.exit_status;
    ls_attempts_ = ls.attempts;
    ls_total_wall_ = ls.wall_s;
    if (parse_summary(ls.launch_log, ls_steps_, ls_run_wall_)) ls_sps_ = ls_steps_ / ls_run_wall_;
    note("in-process fcs-sim (20 s sim)");
    const auto t0 = Clock::now();
    const pid_t p =
        spawn({(bin_ / "fcs-sim").string(), "--scenario", ls_scn.string(), "--out", (tmp_ / "sim").string(), "--quiet"},
              tmp_ / "sim.log");
    sim_status_ = p > 0 ? wait_exit(p) : -1;
    sim_wall_ = std::chrono::duration<double>(Clock::now() - t0).count();
  }

  // 5. DDS-Security: the same realtime and lockstep loops with a keystore of each protection kind.
  // latency_ratio is against the plain floor (the ping-pong itself runs unsecured).
  struct SecureFigures {
    std::string protection;
    int rt_status = -1, ls_status = -1;
    double p50 = NAN, p99 = NAN, latency_ratio = NAN, ls_run_wall = NAN;
  };
  bool secured() {
    int domain = o_.domain + 4;
    for (const char* protection : {"SIGN", "ENCRYPT"}) {
      SecureFigures f;
      f.protection = protection;
      const fs::path keystore = tmp_ / (std::string("keystore-") + protection);
      note((std::string("keystore with ") + protection + " protection").c_str());
      const pid_t k = spawn({(src_ / "deploy" / "security" / "make-keystore.sh").string(), "--protection", protection,
                             "--fcs-config", (bin_ / "fcs-config").string(), keystore.string()},
                            tmp_ / (std::string("keystore-") + protection + ".log"));
      if (k <= 0 || wait_exit(k) != 0) {
        std::fprintf(stderr, "fcs-bench-loop: make-keystore.sh --protection %s failed (see %s)\n", protection,
                     (tmp_ / (std::string("keystore-") + protection + ".log")).c_str());
        return false;
      }
      note((std::string("realtime loop, ") + protection).c_str());
      const auto rt = run_launch_retry(src_, rt_scn_, "realtime", domain++,
                                       tmp_ / (std::string("realtime-") + protection), {"--secure", keystore.string()});
      f.rt_status = rt.exit_status;
      f.p50 = json_number(rt.metrics, "p50");
      f.p99 = json_number(rt.metrics, "p99");
      f.latency_ratio = f.p50 / (2.0 * floor_paced_p50_us_);
      if (!o_.skip_lockstep) {
        note((std::string("lockstep paper scenario, ") + protection).c_str());
        const auto ls_scn = make_config_copy(cfg_, src_, 20.0, "paper-deadzone-20s");
        const auto ls =
            run_launch_retry(src_, ls_scn, "lockstep", domain++, tmp_ / (std::string("lockstep-") + protection),
                             {"--secure", keystore.string()});
        f.ls_status = ls.exit_status;
        double steps = NAN;
        parse_summary(ls.launch_log, steps, f.ls_run_wall);
      }
      secure_.push_back(f);
    }
    return true;
  }

  // 7. The realtime loop over three namespaces on a bridge (deploy/launch.sh --hosts), against the
  // paced ping-pong from the bridge's address to host 2 over its veth, before and after the loop.
  bool over_namespaces() {
    const std::string prefix = "fbn" + std::to_string(getpid() % 100000);
    const std::string subnet = "10.233." + std::to_string(getpid() % 250);
    const fs::path netns = src_ / "deploy" / "netns.sh";
    note("three network namespaces");
    const pid_t up = spawn({netns.string(), "up", "3", "--prefix", prefix, "--subnet", subnet}, tmp_ / "netns-up.log");
    if (up <= 0 || wait_exit(up) != 0) {
      std::fprintf(stderr, "fcs-bench-loop: deploy/netns.sh up failed: %s\n", read_file(tmp_ / "netns-up.log").c_str());
      return false;
    }
    const fs::path inventory = tmp_ / "hosts.yaml";
    {
      std::ofstream f(inventory);
      const char* placement[] = {"[plant, guidance]", "[controller, allocator]", "[actuator_bank]"};
      f << "hosts:\n";
      for (int i = 1; i <= 3; ++i) {
        f << "  - {name: h" << i << ", address: " << subnet << "." << i << ", prefix: ip netns exec " << prefix << i
          << ", services: " << placement[i - 1] << "}\n";
      }
    }
    fcs::bench::PingPongOptions veth = po_;
    veth.dump_file.clear();
    veth.domain = o_.domain + 8;
    veth.ping_interface = subnet + ".254";
    veth.echo_interface = subnet + ".2";
    veth.echo_prefix = "ip netns exec " + prefix + "2";
    note("ping-pong across a veth link");
    const auto before = fcs::bench::run_pingpong(veth);
    note("realtime loop over three namespaces");
    const auto rt = run_launch_retry(src_, rt_scn_, "realtime", o_.domain + 9, tmp_ / "realtime-netns",
                                     {"--hosts", inventory.string()});
    note("ping-pong across the veth link again");
    const auto after = fcs::bench::run_pingpong(veth);
    const pid_t down = spawn({netns.string(), "down", "--prefix", prefix}, tmp_ / "netns-down.log");
    if (down > 0) wait_exit(down);
    if (!before.error.empty() || !after.error.empty()) {
      std::fprintf(stderr, "fcs-bench-loop: ping-pong across the veth link: %s\n",
                   (before.error.empty() ? after.error : before.error).c_str());
      return false;
    }
    netns_.rt_status = rt.exit_status;
    netns_.p50 = json_number(rt.metrics, "p50");
    netns_.p99 = json_number(rt.metrics, "p99");
    netns_.floor_p50 = 0.5 * (before.paced.p50_us + after.paced.p50_us);
    netns_.latency_ratio = netns_.p50 / (2.0 * netns_.floor_p50);
    return true;
  }

  void collect_targets() {
    targets_.push_back({"loop_p50_vs_floor", "latency_ratio <= 1.25", latency_ratio_, 1.25, latency_ratio_ <= 1.25});
    // Within one period: 1 ms at 1 kHz, 500 us at 2 kHz.
    const double period_us = 1e6 / o_.rate_hz;
    targets_.push_back({"loop_p99_us", "loop p99 < " + num(period_us) + " us (one period)", m_.lat_p99, period_us,
                        m_.lat_p99 < period_us});
    if (!o_.skip_recorder) {
      targets_.push_back({"recorder_latency_ratio", "recorded / unrecorded loop p50 < 1.05", recorder_latency_ratio_,
                          1.05, recorder_latency_ratio_ < 1.05});
    }
    if (!o_.skip_lockstep) {
      targets_.push_back({"lockstep_vs_floor", "lockstep_ratio >= 0.8", lockstep_ratio_, 0.8, lockstep_ratio_ >= 0.8});
      targets_.push_back({"lockstep_20s_wall_s", "20 s paper scenario, five processes, < 10 s wall", ls_run_wall_, 10,
                          ls_run_wall_ < 10});
      targets_.push_back(
          {"fcs_sim_realtime_factor", "fcs-sim >= 1000x real time", sim_rt_factor_, 1000, sim_rt_factor_ >= 1000});
    }
    for (const auto& s : kServices) {
      const auto& f = rt_.services.at(s);
      targets_.push_back({s + "_hwm_mb", "resident memory (VmHWM) < 40 MB", f.hwm_mb, 40, f.seen && f.hwm_mb < 40});
      targets_.push_back({s + "_rss_growth_mb", "VmRSS at 95 % of the run within 1 MB of its value at a tenth",
                          f.rss_growth_mb, 1, f.seen && std::abs(f.rss_growth_mb) <= 1});
      if (o_.rate_hz == 1000) {
        targets_.push_back(
            {s + "_cpu_pct", "CPU < 15 % of a core at 1 kHz", f.cpu_pct_steady, 15, f.cpu_pct_steady < 15});
      }
    }
    for (const auto& t : targets_) met_ += t.met ? 1 : 0;
  }

  void print_json_floors() const;
  void print_json_realtime() const;
  void print_json_rest() const;
  void print_text_floors() const;
  void print_text_runs() const;

  const Options& o_;
  const fs::path src_, bin_, tmp_, cfg_;
  fcs::bench::PingPongOptions po_;
  int fifo_priority_ = 0;
  fcs::bench::PingPongResult pp_;
  std::vector<std::pair<std::string, fcs::bench::PingPongResult>> floors_;
  fs::path rt_scn_;
  RunResult rt_;
  LoopMetrics m_{};
  fcs::bench::PingPongResult pp_after_;
  double floor_paced_p50_us_ = NAN, latency_ratio_ = NAN, loop_cpu_us_per_step_ = NAN;
  double rec_p50_ = NAN, rec_p99_ = NAN, recorder_latency_ratio_ = NAN;
  std::vector<SecureFigures> secure_;
  struct {
    int rt_status = -1;
    double p50 = NAN, p99 = NAN, floor_p50 = NAN, latency_ratio = NAN;
  } netns_;
  int rec_status_ = -1, rec_attempts_ = 0;
  fcs::bench::PingPongResult pp_ls_;
  double rtt_for_bound_us_ = NAN, ls_bound_sps_ = NAN;
  double ls_steps_ = NAN, ls_run_wall_ = NAN, ls_total_wall_ = NAN, ls_sps_ = NAN, sim_wall_ = NAN;
  int ls_status_ = -1, sim_status_ = -1, ls_attempts_ = 0;
  double lockstep_ratio_ = NAN, sim_rt_factor_ = NAN;
  std::vector<Target> targets_;
  std::size_t met_ = 0;
  double load1_ = NAN;
};

std::string stats_json(const fcs::bench::RttStats& s) {
  return "{\"samples\": " + std::to_string(s.samples) + ", \"p50_us\": " + num(s.p50_us) +
         ", \"p99_us\": " + num(s.p99_us) + ", \"max_us\": " + num(s.max_us) + ", \"mean_us\": " + num(s.mean_us) +
         ", \"lost\": " + std::to_string(s.lost) + "}";
}

void Bench::print_json() const {
  std::printf("{\n");
  std::printf("  \"machine\": {\"cpus\": %ld, \"load_avg_1min_at_end\": %s},\n", sysconf(_SC_NPROCESSORS_ONLN),
              num(load1_).c_str());
  print_json_floors();
  print_json_realtime();
  print_json_rest();
}

void Bench::print_json_floors() const {
  std::printf(
      "  \"pingpong\": {\"transport\": \"UDPv4 loopback\", \"profiles\": "
      "\"fcs_loop_writer_realtime/fcs_loop_reader_realtime\", "
      "\"sched_fifo_priority\": %d, \"paced_1khz\": %s, \"flat_out\": %s, \"cpu_us_per_round_trip\": %s},\n",
      fifo_priority_, stats_json(pp_.paced).c_str(), stats_json(pp_.flat_out).c_str(),
      num(pp_.cpu_us_per_round_trip).c_str());
  std::printf("  \"pingpong_after_realtime\": {\"paced_1khz\": %s, \"flat_out\": %s}, \"floor_paced_p50_us\": %s,\n",
              stats_json(pp_after_.paced).c_str(), stats_json(pp_after_.flat_out).c_str(),
              num(floor_paced_p50_us_).c_str());
  std::printf("  \"transports\": {");
  for (std::size_t i = 0; i < floors_.size(); ++i) {
    const auto& [t, r] = floors_[i];
    std::printf(
        "%s\"%s\": {\"paced_1khz_p50_us\": %s, \"flat_out_p50_us\": %s, \"flat_out_p99_us\": %s, "
        "\"cpu_us_per_round_trip\": %s}",
        i ? ", " : "", t.c_str(), num(r.paced.p50_us).c_str(), num(r.flat_out.p50_us).c_str(),
        num(r.flat_out.p99_us).c_str(), num(r.cpu_us_per_round_trip).c_str());
  }
  std::printf("},\n");
}

void Bench::print_json_realtime() const {
  std::printf(
      "  \"realtime\": {\"rate_hz\": %d, \"seconds\": %s, \"attempts\": %d, \"exit_status\": %d, \"steps\": %s, "
      "\"loop_latency_us\": "
      "{\"p50\": %s, \"p99\": %s, "
      "\"max\": %s, \"samples\": %s}, \"tick_jitter_us\": {\"p50\": %s, \"p99\": %s, \"max\": %s}, "
      "\"tick_overruns\": %s, \"steps_without_surface_state\": %s, \"deadline_misses\": %s,\n    \"services\": {",
      o_.rate_hz, num(o_.seconds).c_str(), rt_.attempts, rt_.exit_status, num(m_.steps).c_str(),
      num(m_.lat_p50).c_str(), num(m_.lat_p99).c_str(), num(m_.lat_max).c_str(), num(m_.lat_n).c_str(),
      num(m_.jit_p50).c_str(), num(m_.jit_p99).c_str(), num(m_.jit_max).c_str(), num(m_.overruns).c_str(),
      num(m_.unanswered).c_str(), num(m_.deadline_misses).c_str());
  bool first = true;
  for (const auto& s : kServices) {
    const auto& f = rt_.services.at(s);
    std::printf(
        "%s\"%s\": {\"cpu_s\": %s, \"cpu_pct_of_core\": %s, \"vm_hwm_mb\": %s, \"vm_rss_max_mb\": %s, "
        "\"vm_rss_growth_mb\": %s}",
        first ? "" : ", ", s.c_str(), num(f.cpu_s).c_str(), num(f.cpu_pct_steady).c_str(), num(f.hwm_mb).c_str(),
        num(f.rss_mb).c_str(), num(f.rss_growth_mb).c_str());
    first = false;
  }
  std::printf("}, \"cpu_us_per_step_all_services\": %s},\n", num(loop_cpu_us_per_step_).c_str());
}

void Bench::print_json_rest() const {
  std::printf(
      "  \"lockstep\": {\"attempts\": %d, \"exit_status\": %d, \"steps\": %s, \"run_wall_s\": %s, \"launch_wall_s\": "
      "%s, \"steps_per_s\": %s, "
      "\"bound_steps_per_s\": %s, \"bound_rule\": \"1 / (2.5 x flat-out ping-pong RTT p50, lockstep profiles)\", "
      "\"pingpong_lockstep_profiles\": {\"paced_1khz\": %s, \"flat_out\": %s, \"cpu_us_per_round_trip\": %s}},\n",
      ls_attempts_, ls_status_, num(ls_steps_).c_str(), num(ls_run_wall_).c_str(), num(ls_total_wall_).c_str(),
      num(ls_sps_).c_str(), num(ls_bound_sps_).c_str(), stats_json(pp_ls_.paced).c_str(),
      stats_json(pp_ls_.flat_out).c_str(), num(pp_ls_.cpu_us_per_round_trip).c_str());
  std::printf("  \"fcs_sim\": {\"exit_status\": %d, \"wall_s\": %s, \"realtime_factor\": %s},\n", sim_status_,
              num(sim_wall_).c_str(), num(sim_rt_factor_).c_str());
  std::printf(
      "  \"latency_ratio\": %s,\n  \"latency_ratio_rule\": \"loop p50 / (2 x mean paced 1 kHz ping-pong p50, before "
      "and after the loop)\",\n",
      num(latency_ratio_).c_str());
  std::printf("  \"lockstep_ratio\": %s,\n", num(lockstep_ratio_).c_str());
  std::printf(
      "  \"realtime_recorded\": {\"attempts\": %d, \"exit_status\": %d, \"loop_latency_us\": {\"p50\": %s, \"p99\": "
      "%s}},\n",
      rec_attempts_, rec_status_, num(rec_p50_).c_str(), num(rec_p99_).c_str());
  std::printf(
      "  \"recorder_latency_ratio\": %s,\n  \"recorder_latency_ratio_rule\": \"loop p50 with fcs-record / without\",\n",
      num(recorder_latency_ratio_).c_str());
  if (o_.secure) {
    std::printf(
        "  \"security\": {\"plain\": {\"realtime_p50_us\": %s, \"latency_ratio\": %s, \"lockstep_run_wall_s\": %s}",
        num(m_.lat_p50).c_str(), num(latency_ratio_).c_str(), num(ls_run_wall_).c_str());
    for (const auto& f : secure_) {
      std::printf(
          ", \"%s\": {\"realtime_exit_status\": %d, \"realtime_p50_us\": %s, \"realtime_p99_us\": %s, "
          "\"latency_ratio\": %s, \"lockstep_exit_status\": %d, \"lockstep_run_wall_s\": %s}",
          f.protection.c_str(), f.rt_status, num(f.p50).c_str(), num(f.p99).c_str(), num(f.latency_ratio).c_str(),
          f.ls_status, num(f.ls_run_wall).c_str());
    }
    std::printf("},\n");
  }
  if (o_.netns) {
    std::printf(
        "  \"netns\": {\"hosts\": 3, \"realtime_exit_status\": %d, \"realtime_p50_us\": %s, \"realtime_p99_us\": %s, "
        "\"veth_pingpong_paced_p50_us\": %s, \"latency_ratio\": %s, \"loopback_latency_ratio\": %s},\n",
        netns_.rt_status, num(netns_.p50).c_str(), num(netns_.p99).c_str(), num(netns_.floor_p50).c_str(),
        num(netns_.latency_ratio).c_str(), num(latency_ratio_).c_str());
  }
  std::printf("  \"targets\": {");
  bool first = true;
  for (const auto& t : targets_) {
    std::printf("%s\n    \"%s\": {\"rule\": \"%s\", \"value\": %s, \"met\": %s}", first ? "" : ",", t.name.c_str(),
                t.rule.c_str(), num(t.value).c_str(), t.met ? "true" : "false");
    first = false;
  }
  std::printf("\n  },\n  \"targets_met\": %zu, \"targets_total\": %zu, \"run_dir\": \"%s\"\n}\n", met_, targets_.size(),
              tmp_.c_str());
}

void Bench::print_text() const {
  std::printf("machine: %ld CPUs, 1-min load average at the end %.2f\n\n", sysconf(_SC_NPROCESSORS_ONLN), load1_);
  print_text_floors();
  print_text_runs();
  std::printf("targets (docs/PERFORMANCE.md): %zu of %zu met\n", met_, targets_.size());
  for (const auto& t : targets_)
    std::printf("  %-4s %-26s %10.2f  (%s)\n", t.met ? "met" : "MISS", t.name.c_str(), t.value, t.rule.c_str());
  std::printf("run directory: %s\n", tmp_.c_str());
}

void Bench::print_text_floors() const {
  std::printf("ping-pong floor (AircraftState -> SurfaceState, UDPv4 loopback, loop realtime QoS, SCHED_FIFO %d)\n",
              fifo_priority_);
  std::printf("  %-12s %8s %10s %10s %10s\n", "phase", "n", "p50_us", "p99_us", "max_us");
  std::printf("  %-12s %8zu %10.1f %10.1f %10.1f\n", "paced 1 kHz", pp_.paced.samples, pp_.paced.p50_us,
              pp_.paced.p99_us, pp_.paced.max_us);
  std::printf("  %-12s %8zu %10.1f %10.1f %10.1f\n", "flat out", pp_.flat_out.samples, pp_.flat_out.p50_us,
              pp_.flat_out.p99_us, pp_.flat_out.max_us);
  std::printf("  %-12s %8zu %10.1f %10.1f %10.1f  (after the realtime loop)\n", "paced 1 kHz", pp_after_.paced.samples,
              pp_after_.paced.p50_us, pp_after_.paced.p99_us, pp_after_.paced.max_us);
  std::printf("  CPU of both processes: %.1f us per round trip\n\n", pp_.cpu_us_per_round_trip);
  if (floors_.size() > 1) {
    std::printf("the same ping-pong per transport (the loop uses udp)\n");
    std::printf("  %-12s %14s %14s %14s %14s\n", "transport", "paced_p50_us", "flat_p50_us", "flat_p99_us",
                "cpu_us_per_rt");
    for (const auto& [t, r] : floors_) {
      std::printf("  %-12s %14.1f %14.1f %14.1f %14.1f\n", t.c_str(), r.paced.p50_us, r.flat_out.p50_us,
                  r.flat_out.p99_us, r.cpu_us_per_round_trip);
    }
    std::printf("\n");
  }
}

void Bench::print_text_runs() const {
  std::printf(
      "realtime loop, %d Hz, %.0f s (exit %d, attempts %d): latency p50 %.1f us, p99 %.1f us, max %.1f us over "
      "%.0f steps\n",
      o_.rate_hz, o_.seconds, rt_.exit_status, rt_.attempts, m_.lat_p50, m_.lat_p99, m_.lat_max, m_.lat_n);
  std::printf(
      "  plant tick jitter (wake-up lateness) p50 %.1f us, p99 %.1f us, max %.1f us; tick overruns %.0f, steps "
      "without surface state %.0f, deadline misses %.0f\n",
      m_.jit_p50, m_.jit_p99, m_.jit_max, m_.overruns, m_.unanswered, m_.deadline_misses);
  std::printf("  %-14s %8s %10s %10s %14s\n", "service", "cpu_s", "cpu_%core", "VmHWM_MB", "RSS_growth_MB");
  for (const auto& s : kServices) {
    const auto& f = rt_.services.at(s);
    std::printf("  %-14s %8.2f %10.1f %10.1f %14.3f\n", s.c_str(), f.cpu_s, f.cpu_pct_steady, f.hwm_mb,
                f.rss_growth_mb);
  }
  std::printf("  CPU of the five services: %.1f us per step\n", loop_cpu_us_per_step_);
  std::printf("  latency_ratio = p50 / (2 x mean paced RTT p50 before/after, %.1f us) = %.2f\n\n", floor_paced_p50_us_,
              latency_ratio_);
  if (!o_.skip_recorder) {
    std::printf(
        "realtime loop recorded by fcs-record (exit %d, attempts %d): latency p50 %.1f us, p99 %.1f us; "
        "recorder_latency_ratio = %.3f\n\n",
        rec_status_, rec_attempts_, rec_p50_, rec_p99_, recorder_latency_ratio_);
  }
  if (!o_.skip_lockstep) {
    std::printf(
        "lockstep paper scenario, 20 s sim (exit %d, attempts %d): %.0f steps in %.2f s (launch total %.2f s) = %.0f "
        "steps/s\n",
        ls_status_, ls_attempts_, ls_steps_, ls_run_wall_, ls_total_wall_, ls_sps_);
    std::printf(
        "  bound 1 / (2.5 x flat-out RTT p50 %.1f us, lockstep profiles) = %.0f steps/s; lockstep_ratio = %.2f\n",
        rtt_for_bound_us_, ls_bound_sps_, lockstep_ratio_);
    std::printf("in-process fcs-sim, 20 s sim: %.3f s wall = %.0fx real time (exit %d)\n\n", sim_wall_, sim_rt_factor_,
                sim_status_);
  }
  if (o_.secure) {
    std::printf("DDS-Security (latency_ratio against the plain floor):\n  %-8s %14s %14s %14s %20s\n", "", "rt p50 us",
                "rt p99 us", "latency_ratio", "lockstep run wall s");
    std::printf("  %-8s %14.1f %14.1f %14.2f %20.2f\n", "plain", m_.lat_p50, m_.lat_p99, latency_ratio_, ls_run_wall_);
    for (const auto& f : secure_) {
      std::printf("  %-8s %14.1f %14.1f %14.2f %20.2f   (exit %d / %d)\n", f.protection.c_str(), f.p50, f.p99,
                  f.latency_ratio, f.ls_run_wall, f.rt_status, f.ls_status);
    }
    std::printf("\n");
  }
  if (o_.netns) {
    std::printf(
        "realtime loop over three namespaces (exit %d): latency p50 %.1f us, p99 %.1f us; ping-pong across the veth "
        "link paced p50 %.1f us; latency_ratio %.2f (loopback %.2f)\n\n",
        netns_.rt_status, netns_.p50, netns_.p99, netns_.floor_p50, netns_.latency_ratio, latency_ratio_);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fcs-bench-loop: the five-service loop against the raw Fast DDS ping-pong floor, in one run"};
  Options o;
  add_options(app, o);
  CLI11_PARSE(app, argc, argv);

  const auto tmp = make_run_dir(o.keep);
  if (!tmp) return 2;
  const fs::path bin = self_dir();
  setenv("FCS_BIN_DIR", bin.c_str(), 0);
  Bench bench(o, FCS_SOURCE_DIR, bin, *tmp);
  if (const int rc = bench.run(); rc != 0) return rc;
  if (o.json) {
    bench.print_json();
  } else {
    bench.print_text();
  }
  return 0;
}
