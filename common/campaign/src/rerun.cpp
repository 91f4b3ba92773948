#include "fcs/campaign/rerun.hpp"

#include "fcs/campaign/outputs.hpp"
#include "fcs/campaign/runner.hpp"
#include "fcs/campaign/sample.hpp"
#include "fcs/campaign/scenario_tree.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/config/node_settings.hpp"
#include "fcs/io/metrics_json.hpp"
#include "fcs/io/trace_csv.hpp"
#include "fcs/loop/fly.hpp"
#include "text.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>

namespace fcs::campaign {

namespace {

namespace fs = std::filesystem;

std::int64_t run_number(const std::string& text, const std::string& whole) {
  if (text.empty() || text.size() > 10 ||
      !std::all_of(text.begin(), text.end(), [](unsigned char ch) { return std::isdigit(ch) != 0; })) {
    throw std::invalid_argument("'" + whole + "': '" + text + "' is not a run number (expected e.g. 3,17,40-45)");
  }
  return std::stoll(text);
}

}  // namespace

std::vector<std::int64_t> parse_run_list(const std::string& text) {
  std::vector<std::int64_t> out;
  for (const std::string& item : detail::split_csv(text)) {
    const std::size_t dash = item.find('-');
    if (dash == std::string::npos) {
      out.push_back(run_number(item, text));
      continue;
    }
    const std::int64_t a = run_number(item.substr(0, dash), text), b = run_number(item.substr(dash + 1), text);
    if (b < a || b - a > 1000000)
      throw std::invalid_argument(
          std::string("'").append(text).append("': '").append(item).append("' is not a range a-b, a <= b"));
    for (std::int64_t r = a; r <= b; ++r) out.push_back(r);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<Reflown> rerun(const Campaign& c, std::uint64_t seed, const std::vector<std::int64_t>& runs,
                           const std::vector<std::size_t>& variants, const std::string& out,
                           const std::vector<std::string>& header, const std::map<std::int64_t, std::string>& rows) {
  std::vector<Reflown> done;
  for (const std::int64_t run : runs) {
    const Sample sample = draw_sample(c, seed, run);
    for (const std::size_t v : variants) {
      Reflown r;
      r.run = run;
      r.variant = c.variants[v].name;
      r.dir = (fs::path(out) / r.variant / run_label(run)).string();
      fs::remove_all(r.dir);
      // As fcs-sim flies the tree: its scenario loaded, the nodes' settings from its services.yaml. A
      // run its variant cannot fly fails as it failed in the campaign.
      VariantRun flown;
      try {
        r.scenario_file = write_scenario_tree(c, sample, v, r.dir);
        const Scenario s = config::load_scenario(r.scenario_file);
        io::TraceCsvWriter trace(r.dir + "/trace.csv");
        const Flight flight = fly(s, config::node_settings_for(r.scenario_file),
                                  [&trace](const TraceRow& row, const ControllerDiagnostics&) { trace.write(row); });
        trace.close();
        io::write_metrics_json(r.dir + "/metrics.json", flight.metrics, s.name);
        flown.metrics = flight.metrics;
        if (c.kind == CampaignKind::kFdir) flown.fdir = fdir_outcome(c, s, flight);
      } catch (const std::exception& e) {
        flown = VariantRun{};
        flown.error = e.what();
      }
      const auto row = rows.find(run);
      if (row != rows.end()) {
        r.compared = true;
        const std::vector<std::string> cells = detail::split_csv(row->second);
        const std::vector<std::string> mine = variant_cells(c, flown);
        const auto first = std::find(header.begin(), header.end(), r.variant + "." + metric_fields().front().name);
        const auto at = static_cast<std::size_t>(first - header.begin());
        for (std::size_t i = 0; i < mine.size() && r.mismatch.empty(); ++i) {
          if (at + i >= cells.size() || cells[at + i] != mine[i]) {
            r.mismatch = header.at(at + i) + ": runs.csv has '" + (at + i < cells.size() ? cells[at + i] : "") +
                         "', the rerun '" + mine[i] + "'";
          }
        }
      }
      done.push_back(std::move(r));
    }
  }
  return done;
}

}  // namespace fcs::campaign
