// fcs-campaign rerun DIR --runs LIST: chosen runs of a campaign flown again, each written as the
// config tree that re-flies it (scenario_tree.hpp) with the trace and metrics.json of that flight, as
// fcs-sim writes them, and checked against the campaign's row of the run.
#pragma once

#include "fcs/campaign/campaign.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace fcs::campaign {

// "3,17,40-45" -> 3, 17, 40, ..., 45 (ascending, each once). Throws std::invalid_argument.
std::vector<std::int64_t> parse_run_list(const std::string& text);

struct Reflown {
  std::int64_t run = 0;
  std::string variant;
  std::string dir;            // OUT/<variant>/run-NNNNNN: the tree, trace.csv, metrics.json
  std::string scenario_file;  // the tree's scenario
  bool compared = false;      // the campaign has a row of the run
  std::string mismatch;       // "" when its cells are the row's, else the first that differs
};

// Flies each run with each of `variants` (indices into c.variants) from its written tree, under out.
// `rows` holds the campaign's runs.csv lines by run (those it has), `header` its columns.
std::vector<Reflown> rerun(const Campaign& c, std::uint64_t seed, const std::vector<std::int64_t>& runs,
                           const std::vector<std::size_t>& variants, const std::string& out,
                           const std::vector<std::string>& header, const std::map<std::int64_t, std::string>& rows);

}  // namespace fcs::campaign
