// A campaign run into its output directory so that it survives being killed: progress.json says what
// was asked, runs.journal receives each run as it finishes (its runs.csv row and envelope lines, in a
// record a torn write cannot pass for whole), and `fcs-campaign resume DIR` flies only the runs the
// journal lacks. With --until, the targets are checked after every statistics.until_check_every runs,
// on runs 0 .. n - 1 alone, so the campaign stops at the same run for any thread count, resumed or
// not, and its outputs are those of a fixed campaign of that many runs. At the end the outputs are
// written in run order (byte-identical to an uninterrupted run) and the journal removed.
#pragma once

#include "fcs/campaign/campaign.hpp"
#include "fcs/campaign/outputs.hpp"

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace fcs::campaign {

// What fcs-campaign was asked (progress.json while the campaign is unfinished).
struct Plan {
  std::string campaign_file;  // absolute
  std::uint64_t fingerprint = 0;
  std::uint64_t seed = 0;
  std::int64_t runs = 0;  // with until: the cap
  int shard_index = 0, shard_count = 1;
  std::vector<std::string> until;  // --until targets (a whole campaign only)
};

struct Outcome {
  ShardInfo info;                 // what was written
  std::int64_t from_journal = 0;  // runs an earlier, interrupted invocation had flown
  std::int64_t flown = 0;         // runs flown by this one
  std::size_t errors = 0;         // run/variant pairs that could not be flown
  Stopping stopping;
};

// Clears what an earlier campaign left in dir and writes progress.json.
void start_plan(const std::string& dir, const Plan& plan);
// progress.json of an unfinished campaign in dir; throws std::runtime_error naming the file.
Plan read_plan(const std::string& dir);

// Flies the runs of the plan the journal lacks on `threads` threads, appending each to
// dir/runs.journal; writes runs.csv, envelope.csv, shard.json (and, for a whole campaign,
// summary.json and worst/); removes progress.json and the journal. progress(done, total) after each run.
// Throws std::invalid_argument for a bad --until target, std::runtime_error otherwise.
Outcome run_plan(const std::string& dir, const Campaign& c, const Plan& plan, int threads,
                 const std::function<void(std::int64_t done, std::int64_t total)>& progress = {});

// The records of dir/runs.journal, checked; read-only (a torn last record is left out).
struct JournalRows {
  std::map<std::int64_t, std::string> rows;  // run -> its runs.csv line, without the newline
};
JournalRows read_journal_rows(const std::string& dir);

}  // namespace fcs::campaign
