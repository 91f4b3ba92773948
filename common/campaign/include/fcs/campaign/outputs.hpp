// What a campaign writes into its output directory, and what `fcs-campaign merge` reads back:
//   runs.csv      one row per run: run, every dispersed parameter, then per variant every metric of
//                 metrics.json ("<variant>.rms.alpha_deg", ...) and "<variant>.error"
//   envelope.csv  alpha, beta, p (and their references) every envelope_period_s, per run and variant
//   shard.json    which campaign (file, fingerprint), seed, runs and shard these rows are
//   summary.json  per variant and metric: mean, p50, p95, p99, max with bootstrap intervals; bounded and
//                 departed fractions with Clopper-Pearson intervals and bounds; the worst runs by each
//                 worst.metrics entry with their parameters and scenario; paired differences of every
//                 variant against the first, with intervals; the parameters' rank correlations with
//                 every outcome (sensitivity); kind fdir: the FDIR's tables; why the campaign stopped
//   worst/<variant>/run-NNNNNN/  a config tree per worst run that fcs-sim or deploy/launch.sh re-flies
// Numbers are written shortest-exact (std::to_chars), so a row reads back as the doubles it was made of,
// and the files are byte-identical for any thread count and sharding.
#pragma once

#include "fcs/campaign/campaign.hpp"
#include "fcs/campaign/runner.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace fcs::campaign {

struct RunsTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // in run order
};

// runs.csv's columns: run, the parameters, then per variant its metrics, (kind fdir) its fdir_columns
// and its error.
std::vector<std::string> runs_header(const Campaign& c);
// A variant's fdir columns, after "<variant>.": detections, false alarms and missed faults counted;
// the first false alarm's surface, condition and time; per drawn fault k
// fdir.faults[k].detected, .condition (the first diagnosis), .final_condition, .latency_ms.
std::vector<std::string> fdir_columns(const Campaign& c);
std::vector<std::string> run_cells(const Campaign& c, const RunResult& r);
// A variant's cells of a row: its metrics, fdir columns and error.
std::vector<std::string> variant_cells(const Campaign& c, const VariantRun& v);
RunsTable runs_table(const Campaign& c, const std::vector<RunResult>& results);

// One run as written: its runs.csv line and its envelope.csv lines, each ending in '\n'.
struct RunRecord {
  std::int64_t run = 0;
  std::string row;
  std::string envelope;
};
RunRecord run_record(const Campaign& c, const RunResult& r);
std::string envelope_header(const Campaign& c);
void write_runs_csv(const std::string& path, const RunsTable& t);
// Throws std::runtime_error naming the file and line of a malformed row.
RunsTable read_runs_csv(const std::string& path);

struct ShardInfo {
  std::string campaign;           // its name
  std::string campaign_file;      // absolute path
  std::uint64_t fingerprint = 0;  // Campaign::fingerprint
  std::uint64_t seed = 0;
  std::int64_t runs = 0;   // of the whole campaign
  int index = 0;           // this shard, 0-based
  int count = 1;           // shards in all
  std::int64_t first = 0;  // its runs: [first, last)
  std::int64_t last = 0;
};

// Shard `index` of `count` (0-based) holds runs [floor(index runs / count), floor((index + 1) runs / count)).
std::pair<std::int64_t, std::int64_t> shard_range(std::int64_t runs, int index, int count);

// runs.csv, envelope.csv and shard.json of the runs of one shard (or of the whole campaign): the
// results of runs info.first.. in order, or each run's record as `record(run)` gives it.
void write_shard_outputs(const std::string& dir, const Campaign& c, const ShardInfo& info,
                         const std::vector<RunResult>& results);
void write_shard_outputs(const std::string& dir, const Campaign& c, const ShardInfo& info,
                         const std::function<RunRecord(std::int64_t run)>& record);
ShardInfo read_shard_json(const std::string& path);  // throws std::runtime_error

// Joins shard directories into out_dir (runs.csv, envelope.csv, shard.json of the whole campaign).
// Refuses shards of different campaigns, fingerprints, seeds or run counts, and missing or repeated
// shards. Returns the whole campaign's ShardInfo.
ShardInfo merge_shards(const std::vector<std::string>& dirs, const std::string& out_dir);

// Why a campaign has the runs it has (summary.json "stopping"): a fixed number, or --until targets
// checked every `check_every` runs up to a cap.
struct Stopping {
  std::vector<std::string> until;  // the targets as given; empty: a fixed number of runs
  std::int64_t cap = 0;            // --runs
  int check_every = 0;
  bool met = false;    // the targets held at the last check (false: the cap was reached first)
  std::string reason;  // one sentence, with the values read at the stop
};

// summary.json and the worst-run trees of a whole campaign whose runs.csv is in dir. Checks that the
// campaign has the fingerprint the runs were made with, and that each worst run's parameters drawn
// again from (seed, run) are those in runs.csv. The bootstrap intervals are computed on `threads`
// threads (the same numbers on any count).
void write_summary(const std::string& dir, const Campaign& c, const ShardInfo& whole, const Stopping& stopping = {},
                   int threads = 1);

// Removes what a campaign writes (runs.csv, envelope.csv, shard.json, summary.json, worst/, plots/,
// and an unfinished campaign's runs.journal and progress.json) from dir, so that nothing of an
// earlier campaign is left beside the new outputs.
void clear_outputs(const std::string& dir);

}  // namespace fcs::campaign
