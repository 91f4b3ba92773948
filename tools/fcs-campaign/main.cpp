// fcs-campaign: Monte Carlo campaigns in one process, on every core.
//   campaign.yaml + (seed, run) -> dispersed scenario per run and variant -> ClosedLoop -> runs.csv,
//   envelope.csv, summary.json, worst-run config trees, plots
//   fcs-campaign merge SHARD_DIR... --out DIR joins shards run with --shard i/N.
#include "fcs/campaign/campaign.hpp"
#include "fcs/campaign/outputs.hpp"
#include "fcs/campaign/runner.hpp"
#include "fcs/cli.hpp"
#include "fcs/config/loader.hpp"

#include <CLI/CLI.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <regex>
#include <thread>

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Runs/s and ETA on stderr: a redrawn bar on a terminal, a line every 10 % otherwise.
class Progress {
 public:
  Progress(std::int64_t total, bool quiet)
      : total_(total), quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0), start_(Clock::now()) {}
  void update(std::int64_t done) {
    if (quiet_) return;
    const auto now = Clock::now();
    const bool last = done == total_;
    if (tty_) {
      if (!last && now - drawn_ < std::chrono::milliseconds(200)) return;
    } else {
      const std::int64_t tenth = total_ >= 10 ? done * 10 / total_ : done;
      if (!last && tenth == reported_) return;
      reported_ = tenth;
    }
    drawn_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0.0 ? static_cast<double>(done) / elapsed : 0.0;
    const double eta = rate > 0.0 ? static_cast<double>(total_ - done) / rate : 0.0;
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? static_cast<int>(kWidth * done / total_) : kWidth;
    std::fprintf(stderr, "%s[%s%s] %lld/%lld runs  %.1f runs/s  ETA %.0f s%s", tty_ ? "\r" : "",
                 std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(kWidth - filled), '.').c_str(), static_cast<long long>(done),
                 static_cast<long long>(total_), rate, eta, tty_ && !last ? "" : "\n");
    std::fflush(stderr);
  }
  double elapsed_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  std::int64_t total_;
  bool quiet_, tty_;
  Clock::time_point start_, drawn_{};
  std::int64_t reported_ = -1;
};

// The plot script installed next to this executable (tools/fcs-campaign/CMakeLists.txt copies it).
int run_plots(const std::string& dir) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  const fs::path script = self.parent_path() / "fcs-campaign-plot";
  if (ec || !fs::exists(script)) {
    std::fprintf(stderr, "fcs-campaign: no plot script at %s (run with --no-plots to skip the plots)\n",
                 script.c_str());
    return 1;
  }
  const pid_t pid = fork();
  if (pid < 0) return 1;
  if (pid == 0) {
    execl("/usr/bin/python3", "python3", script.c_str(), dir.c_str(), static_cast<char*>(nullptr));
    std::perror("fcs-campaign: /usr/bin/python3");
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "fcs-campaign: %s %s failed; runs.csv and summary.json are written\n", script.c_str(),
                 dir.c_str());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fcs-campaign: Monte Carlo campaigns of FCS scenarios in one process (docs/CAMPAIGNS.md)"};
  std::string campaign_file, out_dir, shard_text;
  std::int64_t runs = 0;
  std::uint64_t seed = 0;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool quiet = false, no_plots = false;
  app.add_option("--campaign", campaign_file, "campaign YAML (e.g. config/campaigns/deadzone.yaml)");
  app.add_option("--runs", runs, "number of runs (1 to 1e9)");
  app.add_option("--seed", seed, "seed: run i's parameters come from (seed, i) alone");
  app.add_option("--threads", threads, "threads (default: every core)")->check(CLI::Range(1, 1024));
  app.add_option("--shard", shard_text, "run only shard i of N (0 <= i < N), e.g. 0/4; join with `merge`");
  app.add_option("--out", out_dir, "output directory (created; earlier campaign outputs in it are replaced)");
  app.add_flag("--quiet", quiet, "print nothing on success");
  app.add_flag("--no-plots", no_plots, "skip the plots (tools/fcs-campaign/fcs-campaign-plot)");

  CLI::App* merge = app.add_subcommand("merge", "join shard directories into one campaign output");
  std::vector<std::string> shard_dirs;
  std::string merge_out, merge_campaign;
  merge->add_option("dirs", shard_dirs, "shard output directories")->required();
  merge->add_option("--out", merge_out, "output directory")->required();
  merge->add_option("--campaign", merge_campaign, "campaign file (default: the one the shards recorded)");
  merge->add_flag("--quiet", quiet, "print nothing on success");
  merge->add_flag("--no-plots", no_plots, "skip the plots");
  if (const auto code = fcs::tools::parse_command_line(app, argc, argv, "fcs-campaign")) return *code;

  try {
    if (merge->parsed()) {
      const Clock::time_point start = Clock::now();
      const fcs::campaign::ShardInfo whole = fcs::campaign::merge_shards(shard_dirs, merge_out);
      const std::string file = merge_campaign.empty() ? whole.campaign_file : merge_campaign;
      const fcs::campaign::Campaign c = fcs::campaign::load_campaign(file);
      fcs::campaign::write_summary(merge_out, c, whole);
      if (!quiet) {
        std::printf("merged %zu shards of %s (%lld runs) into %s in %.2f s\n", shard_dirs.size(), c.name.c_str(),
                    static_cast<long long>(whole.runs), merge_out.c_str(),
                    std::chrono::duration<double>(Clock::now() - start).count());
      }
      return no_plots ? 0 : run_plots(merge_out);
    }

    if (campaign_file.empty() || out_dir.empty() || app.count("--runs") == 0 || app.count("--seed") == 0) {
      std::fprintf(stderr,
                   "fcs-campaign: --campaign FILE, --runs N, --seed S and --out DIR are required (or: fcs-campaign "
                   "merge DIR... --out DIR)\n");
      return 2;
    }
    if (runs < 1 || runs > 1000000000) {
      std::fprintf(stderr, "fcs-campaign: --runs: expected a whole number in [1, 1e9], got %lld\n",
                   static_cast<long long>(runs));
      return 2;
    }
    int shard_index = 0, shard_count = 1;
    if (!shard_text.empty()) {
      std::smatch m;
      const std::regex pattern("^([0-9]{1,9})/([0-9]{1,9})$");
      if (!std::regex_match(shard_text, m, pattern) || std::stoi(m[2]) < 1 || std::stoi(m[1]) >= std::stoi(m[2]) ||
          std::stoll(m[2]) > runs) {
        std::fprintf(stderr, "fcs-campaign: --shard: expected i/N with 0 <= i < N <= runs, got '%s'\n",
                     shard_text.c_str());
        return 2;
      }
      shard_index = std::stoi(m[1]);
      shard_count = std::stoi(m[2]);
    }

    const fcs::campaign::Campaign c = fcs::campaign::load_campaign(campaign_file);
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec) throw std::runtime_error("cannot create output directory " + out_dir + ": " + ec.message());
    fcs::campaign::clear_outputs(out_dir);

    fcs::campaign::ShardInfo info;
    info.campaign = c.name;
    info.campaign_file = fs::absolute(campaign_file).lexically_normal().string();
    info.fingerprint = c.fingerprint;
    info.seed = seed;
    info.runs = runs;
    info.index = shard_index;
    info.count = shard_count;
    std::tie(info.first, info.last) = fcs::campaign::shard_range(runs, shard_index, shard_count);

    Progress progress(info.last - info.first, quiet);
    const auto results = fcs::campaign::fly_runs(c, seed, info.first, info.last, threads,
                                                 [&progress](std::int64_t done) { progress.update(done); });
    const double wall_s = progress.elapsed_s();
    fcs::campaign::write_shard_outputs(out_dir, c, info, results);
    if (shard_count == 1) fcs::campaign::write_summary(out_dir, c, info);
    if (!quiet) {
      const double n = static_cast<double>(info.last - info.first);
      std::printf(
          "%s: %lld runs x %zu variants (%.1f s sim each) in %.2f s on %d threads: %.1f runs/s, %.0fx real time\n",
          c.name.c_str(), static_cast<long long>(info.last - info.first), c.variants.size(), c.duration(), wall_s,
          threads, n / wall_s, n * static_cast<double>(c.variants.size()) * c.duration() / wall_s);
      std::size_t errors = 0;
      for (const auto& r : results) {
        for (const auto& v : r.variants) errors += v.error.empty() ? 0 : 1;
      }
      if (errors) std::printf("  %zu run/variant pairs could not be flown (their error is in runs.csv)\n", errors);
      std::printf("  wrote %s/runs.csv, envelope.csv, shard.json%s\n", out_dir.c_str(),
                  shard_count == 1 ? ", summary.json and worst/" : " (join the shards with fcs-campaign merge)");
    }
    return shard_count == 1 && !no_plots ? run_plots(out_dir) : 0;
  } catch (const fcs::config::ConfigError& e) {
    std::fprintf(stderr, "fcs-campaign: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs-campaign: error: %s\n", e.what());
    return 1;
  }
}
