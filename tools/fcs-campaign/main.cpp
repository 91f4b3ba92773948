// fcs-campaign: Monte Carlo campaigns in one process, on every core.
//   campaign.yaml + (seed, run) -> dispersed scenario per run and variant -> ClosedLoop -> runs.csv,
//   envelope.csv, summary.json, worst-run config trees, plots; --until stops at a target.
//   fcs-campaign merge SHARD_DIR... --out DIR joins shards run with --shard i/N.
//   fcs-campaign resume DIR continues a killed campaign; rerun DIR --runs LIST re-flies runs.
#include "fcs/campaign/campaign.hpp"
#include "fcs/campaign/driver.hpp"
#include "fcs/campaign/outputs.hpp"
#include "fcs/campaign/rerun.hpp"
#include "fcs/campaign/runner.hpp"
#include "fcs/campaign/stopping.hpp"
#include "fcs/cli.hpp"
#include "fcs/config/loader.hpp"

#include <CLI/CLI.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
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

// Flies a plan (new or resumed) into dir and says what it did.
int fly_plan(const std::string& dir, const fcs::campaign::Campaign& c, const fcs::campaign::Plan& plan, int threads,
             bool quiet, bool no_plots) {
  const auto range = fcs::campaign::shard_range(plan.runs, plan.shard_index, plan.shard_count);
  Progress progress(range.second - range.first, quiet);
  const fcs::campaign::Outcome o = fcs::campaign::run_plan(
      dir, c, plan, threads, [&progress](std::int64_t done, std::int64_t) { progress.update(done); });
  const double wall_s = progress.elapsed_s();
  const bool whole = plan.shard_count == 1;
  if (!quiet) {
    const double n = static_cast<double>(o.flown);
    std::printf(
        "%s: %lld runs x %zu variants (%.1f s sim each) in %.2f s on %d threads: %.1f runs/s, %.0fx real time\n",
        c.name.c_str(), static_cast<long long>(o.flown), c.variants.size(), c.duration(), wall_s, threads, n / wall_s,
        n * static_cast<double>(c.variants.size()) * c.duration() / wall_s);
    if (o.from_journal > 0) {
      std::printf("  resumed: %lld runs were in the journal, %lld flown now\n", static_cast<long long>(o.from_journal),
                  static_cast<long long>(o.flown));
    }
    if (!plan.until.empty()) std::printf("  %s\n", o.stopping.reason.c_str());
    if (o.errors) std::printf("  %zu run/variant pairs could not be flown (their error is in runs.csv)\n", o.errors);
    std::printf("  wrote %s/runs.csv, envelope.csv, shard.json%s\n", dir.c_str(),
                whole ? ", summary.json and worst/" : " (join the shards with fcs-campaign merge)");
  }
  return whole && !no_plots ? run_plots(dir) : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fcs-campaign: Monte Carlo campaigns of FCS scenarios in one process (docs/CAMPAIGNS.md)"};
  std::string campaign_file, out_dir, shard_text;
  std::vector<std::string> until;
  std::int64_t runs = 0;
  std::uint64_t seed = 0;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool quiet = false, no_plots = false;
  app.add_option("--campaign", campaign_file, "campaign YAML (e.g. config/campaigns/deadzone.yaml)");
  app.add_option("--runs", runs, "number of runs (1 to 1e9); with --until, the most to fly");
  app.add_option("--seed", seed, "seed: run i's parameters come from (seed, i) alone");
  app.add_option("--threads", threads, "threads (default: every core)")->check(CLI::Range(1, 1024));
  app.add_option("--shard", shard_text, "run only shard i of N (0 <= i < N), e.g. 0/4; join with `merge`");
  app.add_option("--until", until,
                 "stop at the first check (every statistics.until_check_every runs) at which the target holds, e.g. "
                 "departed.upper<0.05 or rms.alpha_deg.p95.halfwidth<0.1 (repeatable: all must hold)");
  app.add_option("--out", out_dir, "output directory (created; earlier campaign outputs in it are replaced)");
  app.add_flag("--quiet", quiet, "print nothing on success");
  app.add_flag("--no-plots", no_plots, "skip the plots (tools/fcs-campaign/fcs-campaign-plot)");

  CLI::App* merge = app.add_subcommand("merge", "join shard directories into one campaign output");
  std::vector<std::string> shard_dirs;
  std::string merge_out, merge_campaign;
  merge->add_option("dirs", shard_dirs, "shard output directories")->required();
  merge->add_option("--out", merge_out, "output directory")->required();
  merge->add_option("--campaign", merge_campaign, "campaign file (default: the one the shards recorded)");
  merge->add_option("--threads", threads, "threads for the summary's bootstrap")->check(CLI::Range(1, 1024));
  merge->add_flag("--quiet", quiet, "print nothing on success");
  merge->add_flag("--no-plots", no_plots, "skip the plots");

  CLI::App* resume = app.add_subcommand("resume", "continue an interrupted campaign: fly the runs its journal lacks");
  std::string resume_dir;
  resume->add_option("dir", resume_dir, "the campaign's output directory")->required();
  resume->add_option("--threads", threads, "threads (default: every core)")->check(CLI::Range(1, 1024));
  resume->add_flag("--quiet", quiet, "print nothing on success");
  resume->add_flag("--no-plots", no_plots, "skip the plots");

  CLI::App* rerun =
      app.add_subcommand("rerun", "re-fly chosen runs of a campaign, each as a config tree with its trace");
  std::string rerun_dir, rerun_runs, rerun_out, rerun_campaign;
  std::vector<std::string> rerun_variants;
  rerun->add_option("dir", rerun_dir, "the campaign's output directory (finished, a shard, or unfinished)")->required();
  rerun->add_option("--runs", rerun_runs, "the runs, e.g. 3,17,40-45")->required();
  rerun->add_option("--variant", rerun_variants, "only these variants (repeatable; default: every one)");
  rerun->add_option("--out", rerun_out, "where the trees go (default: DIR/rerun)");
  rerun->add_option("--campaign", rerun_campaign, "campaign file (default: the one the campaign recorded)");
  rerun->add_flag("--quiet", quiet, "print nothing on success");
  if (const auto code = fcs::tools::parse_command_line(app, argc, argv, "fcs-campaign")) return *code;

  try {
    if (merge->parsed()) {
      const Clock::time_point start = Clock::now();
      const fcs::campaign::ShardInfo whole = fcs::campaign::merge_shards(shard_dirs, merge_out);
      const std::string file = merge_campaign.empty() ? whole.campaign_file : merge_campaign;
      const fcs::campaign::Campaign c = fcs::campaign::load_campaign(file);
      fcs::campaign::write_summary(merge_out, c, whole, {}, threads);
      if (!quiet) {
        std::printf("merged %zu shards of %s (%lld runs) into %s in %.2f s\n", shard_dirs.size(), c.name.c_str(),
                    static_cast<long long>(whole.runs), merge_out.c_str(),
                    std::chrono::duration<double>(Clock::now() - start).count());
      }
      return no_plots ? 0 : run_plots(merge_out);
    }

    if (resume->parsed()) {
      fcs::campaign::Plan plan;
      try {
        plan = fcs::campaign::read_plan(resume_dir);
      } catch (const std::runtime_error& e) {
        std::fprintf(stderr, "fcs-campaign resume: %s\n", e.what());
        return 2;
      }
      const fcs::campaign::Campaign c = fcs::campaign::load_campaign(plan.campaign_file);
      return fly_plan(resume_dir, c, plan, threads, quiet, no_plots);
    }

    if (rerun->parsed()) {
      std::vector<std::int64_t> list;
      try {
        list = fcs::campaign::parse_run_list(rerun_runs);
      } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "fcs-campaign rerun: --runs %s\n", e.what());
        return 2;
      }
      // The campaign as its outputs record it: finished (shard.json, runs.csv) or unfinished (its journal).
      std::string file;
      std::uint64_t rerun_seed = 0;
      std::int64_t first = 0, last = 0;
      std::vector<std::string> header;
      std::map<std::int64_t, std::string> rows;
      if (fs::exists(fs::path(rerun_dir) / "shard.json")) {
        const fcs::campaign::ShardInfo info = fcs::campaign::read_shard_json(rerun_dir + "/shard.json");
        file = info.campaign_file;
        rerun_seed = info.seed;
        std::tie(first, last) = std::make_pair(info.first, info.last);
        const fcs::campaign::RunsTable t = fcs::campaign::read_runs_csv(rerun_dir + "/runs.csv");
        header = t.header;
        for (const auto& row : t.rows) {
          std::string line;
          for (std::size_t i = 0; i < row.size(); ++i) line += (i ? "," : "") + row[i];
          rows[std::stoll(row[0])] = line;
        }
      } else {
        fcs::campaign::Plan plan;
        try {
          plan = fcs::campaign::read_plan(rerun_dir);
        } catch (const std::runtime_error& e) {
          std::fprintf(stderr, "fcs-campaign rerun: %s is not a campaign's output directory (%s)\n", rerun_dir.c_str(),
                       e.what());
          return 2;
        }
        file = plan.campaign_file;
        rerun_seed = plan.seed;
        std::tie(first, last) = fcs::campaign::shard_range(plan.runs, plan.shard_index, plan.shard_count);
        rows = fcs::campaign::read_journal_rows(rerun_dir).rows;
      }
      const fcs::campaign::Campaign c = fcs::campaign::load_campaign(rerun_campaign.empty() ? file : rerun_campaign);
      if (header.empty()) header = fcs::campaign::runs_header(c);
      for (const std::int64_t r : list) {
        if (r < first || r >= last) {
          std::fprintf(stderr, "fcs-campaign rerun: --runs: run %lld is not one of %s's runs (%lld to %lld)\n",
                       static_cast<long long>(r), rerun_dir.c_str(), static_cast<long long>(first),
                       static_cast<long long>(last - 1));
          return 2;
        }
      }
      std::vector<std::size_t> variants;
      for (std::size_t v = 0; v < c.variants.size(); ++v) {
        if (rerun_variants.empty() ||
            std::find(rerun_variants.begin(), rerun_variants.end(), c.variants[v].name) != rerun_variants.end())
          variants.push_back(v);
      }
      for (const std::string& name : rerun_variants) {
        if (std::none_of(c.variants.begin(), c.variants.end(), [&](const auto& v) { return v.name == name; })) {
          std::fprintf(stderr, "fcs-campaign rerun: --variant: %s has no variant '%s'\n", c.name.c_str(), name.c_str());
          return 2;
        }
      }
      const std::string out = rerun_out.empty() ? rerun_dir + "/rerun" : rerun_out;
      const auto done = fcs::campaign::rerun(c, rerun_seed, list, variants, out, header, rows);
      int code = 0;
      for (const auto& r : done) {
        if (!r.mismatch.empty()) {
          std::fprintf(stderr, "fcs-campaign rerun: run %lld %s differs from the campaign's row: %s\n",
                       static_cast<long long>(r.run), r.variant.c_str(), r.mismatch.c_str());
          code = 1;
        } else if (!quiet) {
          std::printf("run %lld %s: %s/{trace.csv,metrics.json}, scenario %s%s\n", static_cast<long long>(r.run),
                      r.variant.c_str(), r.dir.c_str(), r.scenario_file.c_str(),
                      r.compared ? " (as in the campaign's row)" : " (the campaign has no row of it yet)");
        }
      }
      return code;
    }

    if (campaign_file.empty() || out_dir.empty() || app.count("--runs") == 0 || app.count("--seed") == 0) {
      std::fprintf(stderr,
                   "fcs-campaign: --campaign FILE, --runs N, --seed S and --out DIR are required (or: fcs-campaign "
                   "merge|resume|rerun ...)\n");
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
    if (!until.empty() && shard_count != 1) {
      std::fprintf(stderr, "fcs-campaign: --until stops a whole campaign: it cannot be given with --shard\n");
      return 2;
    }

    // Loaded from the path progress.json records, so that summary.json's inputs are the same resumed or not.
    const std::string campaign_path = fs::absolute(campaign_file).lexically_normal().string();
    const fcs::campaign::Campaign c = fcs::campaign::load_campaign(campaign_path);
    for (const std::string& u : until) {
      try {
        fcs::campaign::parse_stop_target(u, c);
      } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "fcs-campaign: --until %s\n", e.what());
        return 2;
      }
    }
    fcs::campaign::Plan plan;
    plan.campaign_file = campaign_path;
    plan.fingerprint = c.fingerprint;
    plan.seed = seed;
    plan.runs = runs;
    plan.shard_index = shard_index;
    plan.shard_count = shard_count;
    plan.until = until;
    fcs::campaign::start_plan(out_dir, plan);
    return fly_plan(out_dir, c, plan, threads, quiet, no_plots);
  } catch (const fcs::config::ConfigError& e) {
    std::fprintf(stderr, "fcs-campaign: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs-campaign: error: %s\n", e.what());
    return 1;
  }
}
