// summary.json of a whole campaign, computed from its runs.csv alone (so a merged or resumed campaign
// has the summary of an uninterrupted one), and the --until targets read the same way.
#include "fcs/campaign/outputs.hpp"
#include "fcs/campaign/sample.hpp"
#include "fcs/campaign/scenario_tree.hpp"
#include "fcs/campaign/statistics.hpp"
#include "fcs/campaign/stopping.hpp"
#include "text.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>
#include <thread>

namespace fcs::campaign {

namespace {

namespace fs = std::filesystem;
using detail::hex64;
using detail::json_number;
using detail::json_numbers;
using detail::json_string;
using detail::parse_number;
using detail::write_file;

// ---- reading runs.csv

int column(const RunsTable& t, const std::string& name) {
  for (std::size_t i = 0; i < t.header.size(); ++i) {
    if (t.header[i] == name) return static_cast<int>(i);
  }
  throw std::runtime_error("runs.csv has no column '" + name + "'");
}

std::size_t field_of(const std::string& name) { return static_cast<std::size_t>(metric_index(name)); }

// One variant's runs as runs.csv has them: each metric's values in run order (NaN where the variant
// was not flown) and each run's error (empty: flown); kind fdir: its fdir cells.
struct VariantData {
  std::vector<bool> flown;
  std::vector<std::vector<double>> metric;  // [field][run]
  std::vector<std::string> error;
  std::vector<std::vector<std::string>> fdir;  // [fdir column][run]
};

// The value of a metric cell of `row`: a flag is 1 or 0, anything else a number.
double metric_cell(const std::string& where, const RunsTable& t, const std::vector<std::string>& row, int col,
                   MetricKind kind) {
  const std::string& cell = row[static_cast<std::size_t>(col)];
  if (kind == MetricKind::kFlag) return cell == "true" ? 1.0 : 0.0;
  const auto x = parse_number(cell);
  if (!x) {
    throw std::runtime_error(where + ": run " + row[0] + ": '" + t.header[static_cast<std::size_t>(col)] + "' is '" +
                             cell + "', not a number");
  }
  return *x;
}

VariantData read_variant(const std::string& where, const Campaign& c, const RunsTable& t, const std::string& variant) {
  const std::vector<MetricField>& fields = metric_fields();
  VariantData vd;
  vd.metric.assign(fields.size(), std::vector<double>(t.rows.size(), kNaN));
  const int error_col = column(t, variant + ".error");
  std::vector<int> cols, fdir_cols;
  for (const MetricField& f : fields) cols.push_back(column(t, variant + "." + f.name));
  if (c.kind == CampaignKind::kFdir) {
    const std::string prefix = variant + ".";
    for (const std::string& f : fdir_columns(c)) fdir_cols.push_back(column(t, prefix + f));
  }
  vd.fdir.assign(fdir_cols.size(), std::vector<std::string>(t.rows.size()));
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const auto& row = t.rows[r];
    vd.error.push_back(row[static_cast<std::size_t>(error_col)]);
    vd.flown.push_back(vd.error.back().empty());
    if (!vd.flown.back()) continue;
    for (std::size_t f = 0; f < fields.size(); ++f)
      vd.metric[f][r] = metric_cell(where, t, row, cols[f], fields[f].kind);
    for (std::size_t f = 0; f < fdir_cols.size(); ++f) vd.fdir[f][r] = row[static_cast<std::size_t>(fdir_cols[f])];
  }
  return vd;
}

std::vector<VariantData> read_variants(const std::string& where, const Campaign& c, const RunsTable& t) {
  std::vector<VariantData> data;
  for (const Variant& v : c.variants) data.push_back(read_variant(where, c, t, v.name));
  return data;
}

// ---- departures

// Which of a flown run's departure tests it fails: unbounded, or beyond a limit (or unbounded).
struct Departure {
  bool any = false, unbounded = false, alpha = false, beta = false, p = false;
};

Departure departure_of(const Campaign& c, const VariantData& vd, std::size_t r) {
  RunMetrics m;
  m.bounded = vd.metric[field_of("bounded")][r] != 0.0;
  m.max_abs_alpha_deg = vd.metric[field_of("max_abs.alpha_deg")][r];
  m.max_abs_beta_deg = vd.metric[field_of("max_abs.beta_deg")][r];
  m.max_abs_p_deg_s = vd.metric[field_of("max_abs.p_deg_s")][r];
  Departure d;
  d.any = departed(c, m);
  d.unbounded = !m.bounded;
  d.alpha = d.unbounded || !(m.max_abs_alpha_deg <= c.departure.max_abs_alpha_deg);
  d.beta = d.unbounded || !(m.max_abs_beta_deg <= c.departure.max_abs_beta_deg);
  d.p = d.unbounded || !(m.max_abs_p_deg_s <= c.departure.max_abs_p_deg_s);
  return d;
}

// How a variant's runs ended: flown or an error, bounded, departed (and by which test).
struct RunCounts {
  std::int64_t flown = 0, bounded = 0, unbounded = 0, alpha = 0, beta = 0, p = 0;
  std::vector<std::int64_t> departed_runs, error_runs;
  std::vector<double> departed;  // per run: 1 departed, 0 not, NaN not flown
};

RunCounts count_runs(const Campaign& c, const VariantData& vd) {
  RunCounts n;
  n.departed.assign(vd.flown.size(), kNaN);
  for (std::size_t r = 0; r < vd.flown.size(); ++r) {
    if (!vd.flown[r]) {
      n.error_runs.push_back(static_cast<std::int64_t>(r));
      continue;
    }
    ++n.flown;
    const Departure d = departure_of(c, vd, r);
    n.bounded += d.unbounded ? 0 : 1;
    n.unbounded += d.unbounded ? 1 : 0;
    n.alpha += d.alpha ? 1 : 0;
    n.beta += d.beta ? 1 : 0;
    n.p += d.p ? 1 : 0;
    n.departed[r] = d.any ? 1.0 : 0.0;
    if (d.any) n.departed_runs.push_back(static_cast<std::int64_t>(r));
  }
  return n;
}

// ---- fdir cells

// The fdir column index of a name (fdir_columns' order).
std::size_t fdir_col(const Campaign& c, const std::string& name) {
  const std::vector<std::string> cols = fdir_columns(c);
  const auto at = std::find(cols.begin(), cols.end(), name);
  if (at == cols.end()) throw std::logic_error("no fdir column " + name);
  return static_cast<std::size_t>(at - cols.begin());
}

std::string fault_col(std::size_t k, const char* leaf) { return "fdir.faults[" + std::to_string(k) + "]." + leaf; }

// Runs with at least one false alarm, per run (NaN: not flown).
std::vector<double> false_alarm_runs(const Campaign& c, const VariantData& vd) {
  const std::vector<std::string>& cells = vd.fdir[fdir_col(c, "fdir.false_alarms")];
  std::vector<double> out(vd.flown.size(), kNaN);
  for (std::size_t r = 0; r < out.size(); ++r) {
    if (vd.flown[r]) out[r] = cells[r] != "0" ? 1.0 : 0.0;
  }
  return out;
}

// k of n over the runs flown (NaN entries left out).
std::pair<std::int64_t, std::int64_t> count_of(const std::vector<double>& flags) {
  std::int64_t k = 0, n = 0;
  for (const double f : flags) {
    if (std::isnan(f)) continue;
    ++n;
    k += f != 0.0 ? 1 : 0;
  }
  return {k, n};
}

// ---- statistics text

struct Stats {
  std::size_t count = 0, non_finite = 0;
  double mean = kNaN, p50 = kNaN, p95 = kNaN, p99 = kNaN, max = kNaN;
  std::vector<double> finite;  // in run order
};

Stats stats_of(const std::vector<double>& values) {
  Stats s;
  for (const double v : values) {
    if (std::isfinite(v)) {
      s.finite.push_back(v);
    } else {
      ++s.non_finite;
    }
  }
  s.count = values.size();
  if (s.finite.empty()) return s;
  double sum = 0.0;
  for (const double v : s.finite) sum += v;  // in run order: the same sum however the runs were split
  s.mean = sum / static_cast<double>(s.finite.size());
  std::vector<double> sorted = s.finite;
  std::sort(sorted.begin(), sorted.end());
  s.p50 = percentile_nearest_rank(sorted, 50.0);
  s.p95 = percentile_nearest_rank(sorted, 95.0);
  s.p99 = percentile_nearest_rank(sorted, 99.0);
  s.max = sorted.back();
  return s;
}

std::string interval_json(const Interval& i) { return "[" + json_number(i.lower) + ", " + json_number(i.upper) + "]"; }

std::string stats_json(const Stats& s, const BootstrapIntervals& b) {
  return "{\"mean\": " + json_number(s.mean) + ", \"p50\": " + json_number(s.p50) + ", \"p95\": " + json_number(s.p95) +
         ", \"p99\": " + json_number(s.p99) + ", \"max\": " + json_number(s.max) +
         ", \"count\": " + std::to_string(s.count) + ", \"non_finite\": " + std::to_string(s.non_finite) +
         ", \"interval\": {\"mean\": " + interval_json(b.mean) + ", \"p50\": " + interval_json(b.p50) +
         ", \"p95\": " + interval_json(b.p95) + ", \"p99\": " + interval_json(b.p99) + "}}";
}

std::string binomial_json(const BinomialBounds& b) {
  return "{\"k\": " + std::to_string(b.k) + ", \"n\": " + std::to_string(b.n) +
         ", \"estimate\": " + json_number(b.estimate) + ", \"interval\": " + interval_json(b.interval) +
         ", \"upper_bound\": " + json_number(b.upper_bound) + ", \"lower_bound\": " + json_number(b.lower_bound) + "}";
}

// Bootstrap jobs, run on threads, each from its own stream: the results do not depend on the count.
class Bootstraps {
 public:
  Bootstraps(const Campaign& c, std::uint64_t seed) : c_(c), seed_(seed) {}
  std::size_t add(const std::string& what, std::vector<double> finite_values) {
    jobs_.push_back({what, std::move(finite_values)});
    return jobs_.size() - 1;
  }
  void run(int threads) {
    results_.assign(jobs_.size(), {});
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      for (std::size_t i = next.fetch_add(1); i < jobs_.size(); i = next.fetch_add(1)) {
        results_[i] = bootstrap_intervals(jobs_[i].second, c_.statistics.bootstrap_resamples, c_.statistics.confidence,
                                          bootstrap_stream(seed_, jobs_[i].first));
      }
    };
    std::vector<std::thread> pool;
    for (int i = 1; i < std::max(1, threads); ++i) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
  }
  const BootstrapIntervals& at(std::size_t i) const { return results_.at(i); }

 private:
  const Campaign& c_;
  std::uint64_t seed_;
  std::vector<std::pair<std::string, std::vector<double>>> jobs_;
  std::vector<BootstrapIntervals> results_;
};

// The values a variant flew of metric f, in run order.
std::vector<double> flown_values(const VariantData& vd, std::size_t f) {
  std::vector<double> values;
  for (std::size_t r = 0; r < vd.flown.size(); ++r) {
    if (vd.flown[r]) values.push_back(vd.metric[f][r]);
  }
  return values;
}

// Variant v against the reference on metric f, run by run over the runs both flew to finite values.
struct Pairs {
  std::vector<double> diff;   // v - reference, in run order
  std::vector<double> lower;  // per run: 1 when the reference is lower, 0 when not, NaN not paired
  std::size_t lower_n = 0, equal_n = 0;
};

Pairs pairs_of(const VariantData& ref, const VariantData& vd, std::size_t f) {
  Pairs p;
  p.lower.assign(vd.flown.size(), kNaN);
  for (std::size_t r = 0; r < vd.flown.size(); ++r) {
    if (!ref.flown[r] || !vd.flown[r]) continue;
    const double a = ref.metric[f][r], x = vd.metric[f][r];
    if (!std::isfinite(a) || !std::isfinite(x)) continue;
    p.diff.push_back(x - a);
    p.lower[r] = a < x ? 1.0 : 0.0;
    p.lower_n += a < x ? 1 : 0;
    p.equal_n += a == x ? 1 : 0;
  }
  return p;
}

std::string variant_metric_key(const std::string& variant, const std::string& metric) { return variant + ":" + metric; }

// ---- worst runs

// (variant, metric) -> the worst runs_per_metric flown rows by that metric, worst first (ties: lower run first).
using WorstRows = std::map<std::pair<std::size_t, std::string>, std::vector<std::size_t>>;
// (variant, row) -> the worst run's scenario file, relative to the output directory.
using WorstTrees = std::map<std::pair<std::size_t, std::size_t>, std::string>;

// Larger is worse; NaN and infinities (an unbounded run) are worse than any number.
double badness(double v) { return std::isfinite(v) ? v : std::numeric_limits<double>::infinity(); }

WorstRows worst_rows(const Campaign& c, const RunsTable& t, const std::vector<VariantData>& data) {
  WorstRows worst;
  for (std::size_t v = 0; v < c.variants.size(); ++v) {
    for (const std::string& name : c.worst_metrics) {
      const std::vector<double>& m = data[v].metric[field_of(name)];
      std::vector<std::size_t> rows;
      for (std::size_t r = 0; r < t.rows.size(); ++r) {
        if (data[v].flown[r]) rows.push_back(r);
      }
      std::stable_sort(rows.begin(), rows.end(),
                       [&](std::size_t x, std::size_t y) { return badness(m[x]) > badness(m[y]); });
      rows.resize(std::min<std::size_t>(rows.size(), static_cast<std::size_t>(c.worst_runs_per_metric)));
      worst[{v, name}] = rows;
    }
  }
  return worst;
}

// dir/worst/<variant>/run-NNNNNN/, a config tree per worst run, its parameters drawn again from
// (seed, run) and checked against runs.csv.
WorstTrees write_worst_trees(const std::string& dir, const Campaign& c, const ShardInfo& whole, const RunsTable& t,
                             const WorstRows& worst) {
  std::set<std::pair<std::size_t, std::size_t>> runs;  // (variant, row), each once
  for (const auto& entry : worst) {
    for (const std::size_t r : entry.second) runs.insert({entry.first.first, r});
  }
  WorstTrees tree_of;
  for (const auto& [v, r] : runs) {
    const std::int64_t run = static_cast<std::int64_t>(r);
    const Sample sample = draw_sample(c, whole.seed, run);
    for (std::size_t p = 0; p < c.parameters.size(); ++p) {
      if (format_value(sample.values[p]) != t.rows[r][p + 1]) {
        throw std::runtime_error(dir + "/runs.csv: run " + t.rows[r][0] + "'s " + c.parameters[p].name + " is " +
                                 t.rows[r][p + 1] + ", but (seed, run) draws " + format_value(sample.values[p]));
      }
    }
    const fs::path tree = fs::path("worst") / c.variants[v].name / run_label(run);
    const std::string file = write_scenario_tree(c, sample, v, (fs::path(dir) / tree).string());
    tree_of[{v, r}] = (tree / "scenarios" / fs::path(file).filename()).string();
  }
  return tree_of;
}

// ---- the campaign

// A parameter and how it is drawn, e.g. {"name": "actuator.slope", "distribution": "uniform", "min": 0.9, "max": 1.35}.
std::string distribution_json(const Parameter& p) {
  const Distribution& d = p.distribution;
  std::string out = "{\"name\": " + json_string(p.name) + ", \"key\": " + json_string(p.key) + ", \"distribution\": ";
  auto list = [&](const char* key, std::size_t n, const std::function<std::string(std::size_t)>& item) {
    out += std::string(", \"") + key + "\": [";
    for (std::size_t i = 0; i < n; ++i) out += (i ? ", " : "") + item(i);
    out += "]";
  };
  switch (d.kind) {
    case DistributionKind::kFixed:
      out += "\"fixed\", \"value\": " + (d.of_names ? json_string(d.names[0]) : json_number(d.min));
      break;
    case DistributionKind::kUniform:
      out += "\"uniform\", \"min\": " + json_number(d.min) + ", \"max\": " + json_number(d.max);
      break;
    case DistributionKind::kNormal:
      out += "\"normal\", \"mean\": " + json_number(d.mean) + ", \"sigma\": " + json_number(d.sigma) +
             ", \"min\": " + json_number(d.min) + ", \"max\": " + json_number(d.max);
      break;
    case DistributionKind::kChoice:
      out += "\"choice\"";
      if (d.of_names) {
        list("values", d.names.size(), [&](std::size_t i) { return json_string(d.names[i]); });
      } else {
        list("values", d.values.size(), [&](std::size_t i) { return json_number(d.values[i]); });
      }
      list("weights", d.weights.size(), [&](std::size_t i) { return json_number(d.weights[i]); });
      break;
  }
  return out + "}";
}

std::string stopping_json(const Stopping& s, const ShardInfo& whole) {
  if (s.until.empty()) return "  \"stopping\": {\"rule\": \"fixed\", \"runs\": " + std::to_string(whole.runs) + "},\n";
  std::string until;
  for (const std::string& u : s.until) until += (until.empty() ? "" : ", ") + json_string(u);
  return "  \"stopping\": {\"rule\": \"until\", \"until\": [" + until + "], \"runs_cap\": " + std::to_string(s.cap) +
         ", \"check_every\": " + std::to_string(s.check_every) + ", \"stopped_at\": " + std::to_string(whole.runs) +
         ", \"target_met\": " + (s.met ? "true" : "false") + ", \"reason\": " + json_string(s.reason) + "},\n";
}

// The campaign, its variants, parameters and departure limits, how uncertainty is stated and why it
// stopped: summary.json up to "per_variant".
std::string campaign_json(const Campaign& c, const ShardInfo& whole, const Stopping& stopping) {
  std::string out = "{\n";
  out += "  \"campaign\": " + json_string(c.name) + ",\n";
  out += "  \"kind\": " + json_string(campaign_kind_name(c.kind)) + ",\n";
  out += "  \"description\": " + json_string(c.description) + ",\n";
  out += "  \"campaign_file\": " + json_string(whole.campaign_file) + ",\n";
  out += "  \"fingerprint\": " + json_string(hex64(c.fingerprint)) + ",\n";
  std::string inputs;
  for (const std::string& f : c.inputs) inputs += (inputs.empty() ? "" : ", ") + json_string(f);
  out += "  \"inputs\": [" + inputs + "],\n";
  out += "  \"base_scenario\": " + json_string(c.base_scenario_name) + ",\n";
  out += "  \"seed\": " + std::to_string(whole.seed) + ",\n";
  out += "  \"runs\": " + std::to_string(whole.runs) + ",\n";
  out += "  \"duration_s\": " + json_number(c.duration()) + ",\n";
  out += "  \"variants\": [";
  for (std::size_t v = 0; v < c.variants.size(); ++v) {
    const Variant& var = c.variants[v];
    out += std::string(v ? ", " : "") + "{\"name\": " + json_string(var.name) +
           ", \"controller\": " + json_string(var.controller) + ", \"allocator\": " + json_string(var.allocator) +
           ", \"reconfiguration\": " + json_string(reconfiguration_name(var.reconfiguration)) +
           (var.fdir.empty() ? "" : ", \"fdir\": " + json_string(var.fdir)) + "}";
  }
  out += "],\n  \"parameters\": [";
  for (std::size_t p = 0; p < c.parameters.size(); ++p)
    out += std::string(p ? "," : "") + "\n    " + distribution_json(c.parameters[p]);
  out += "\n  ],\n";
  out += "  \"departure\": {\"max_abs_alpha_deg\": " + json_number(c.departure.max_abs_alpha_deg) +
         ", \"max_abs_beta_deg\": " + json_number(c.departure.max_abs_beta_deg) +
         ", \"max_abs_p_deg_s\": " + json_number(c.departure.max_abs_p_deg_s) + "},\n";
  out += "  \"statistics\": {\"confidence\": " + json_number(c.statistics.confidence) +
         ", \"interval\": \"two-sided, (1 - confidence) / 2 in each tail\", \"bounds\": \"one-sided, 1 - confidence "
         "in the tail\", \"proportions\": \"Clopper-Pearson (exact binomial)\", \"means_and_percentiles\": "
         "\"percentile bootstrap over the runs, nearest-rank percentiles\", \"bootstrap_resamples\": " +
         std::to_string(c.statistics.bootstrap_resamples) + ", \"bootstrap_streams\": \"SplitMix64 keyed by (seed, " +
         "variant and metric)\"},\n";
  out += stopping_json(stopping, whole);
  return out;
}

// Parameters of a run, as JSON.
std::string parameters_json(const Campaign& c, const RunsTable& t, std::size_t r) {
  std::string out = "{";
  for (std::size_t p = 0; p < c.parameters.size(); ++p) {
    const std::string& cell = t.rows[r][p + 1];
    out += (p ? ", " : "") + json_string(c.parameters[p].name) + ": ";
    if (cell.empty()) {
      out += "null";
    } else if (c.parameters[p].distribution.of_names) {
      out += json_string(cell);
    } else {
      out += cell;
    }
  }
  return out + "}";
}

// A variant's "flown" to "departed_runs" lines.
std::string counts_json(const Campaign& c, const RunCounts& n, const VariantData& vd) {
  const double conf = c.statistics.confidence;
  const double nf = static_cast<double>(n.flown);
  std::string out;
  out += "      \"flown\": " + std::to_string(n.flown) + ",\n";
  out += "      \"errors\": " + std::to_string(n.error_runs.size()) + ",\n";
  if (!n.error_runs.empty()) {
    out += "      \"first_error\": {\"run\": " + std::to_string(n.error_runs.front()) +
           ", \"error\": " + json_string(vd.error[static_cast<std::size_t>(n.error_runs.front())]) + "},\n";
  }
  out += "      \"bounded_fraction\": " + json_number(n.flown ? static_cast<double>(n.bounded) / nf : kNaN) + ",\n";
  out +=
      "      \"departed_fraction\": " + json_number(n.flown ? static_cast<double>(n.departed_runs.size()) / nf : kNaN) +
      ",\n";
  out += "      \"bounded\": " + binomial_json(clopper_pearson(n.bounded, n.flown, conf)) + ",\n";
  out += "      \"departed\": " +
         binomial_json(clopper_pearson(static_cast<std::int64_t>(n.departed_runs.size()), n.flown, conf)) + ",\n";
  out += "      \"departed_by\": {\"unbounded\": " + binomial_json(clopper_pearson(n.unbounded, n.flown, conf)) +
         ",\n        \"alpha\": " + binomial_json(clopper_pearson(n.alpha, n.flown, conf)) +
         ",\n        \"beta\": " + binomial_json(clopper_pearson(n.beta, n.flown, conf)) +
         ",\n        \"p\": " + binomial_json(clopper_pearson(n.p, n.flown, conf)) + "},\n";
  out += "      \"departed_runs\": [";
  for (std::size_t i = 0; i < n.departed_runs.size(); ++i) out += (i ? ", " : "") + std::to_string(n.departed_runs[i]);
  return out + "],\n";
}

// Variant v's worst runs by each worst.metrics entry: value, boundedness, scenario and parameters.
std::string worst_json(const Campaign& c, const RunsTable& t, std::size_t v, const VariantData& vd,
                       const WorstRows& worst, const WorstTrees& tree_of) {
  const std::size_t f_bounded = field_of("bounded");
  std::string out;
  for (std::size_t w = 0; w < c.worst_metrics.size(); ++w) {
    const std::string& name = c.worst_metrics[w];
    out += "        " + json_string(name) + ": [";
    const auto& rows = worst.at({v, name});
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const std::size_t r = rows[i];
      out += std::string(i ? ",\n          " : "\n          ") + "{\"run\": " + t.rows[r][0] +
             ", \"value\": " + json_number(vd.metric[field_of(name)][r]) +
             ", \"bounded\": " + (vd.metric[f_bounded][r] != 0.0 ? "true" : "false") +
             ", \"scenario\": " + json_string(tree_of.at({v, r})) + ", \"parameters\": " + parameters_json(c, t, r) +
             "}";
    }
    out += rows.empty() ? "]" : "\n        ]";
    out += w + 1 < c.worst_metrics.size() ? ",\n" : "\n";
  }
  return out;
}

// ---- the FDIR's tables (kind fdir)

// The condition a fault type is expected to be diagnosed as: the FDIR's own condition for the
// types that have one, unknown_anomaly for the rest (docs/FDIR.md, Detection).
std::string expected_condition(const std::string& type) {
  static const std::map<std::string, SurfaceCondition> own = {
      {"stuck", SurfaceCondition::kStuck},
      {"hardover", SurfaceCondition::kHardover},
      {"float", SurfaceCondition::kFloating},
      {"loss_of_effectiveness", SurfaceCondition::kLossOfEffectiveness},
      {"rate_degradation", SurfaceCondition::kRateDegraded}};
  const auto it = own.find(type);
  return condition_name(it == own.end() ? SurfaceCondition::kUnknownAnomaly : it->second);
}

// The drawn faults of one (type, surface) group, or of one type over every surface (surface "").
struct FaultGroup {
  std::string type, surface;
  std::int64_t injected = 0, detected = 0, isolated = 0;
  std::vector<double> latency_ms;                    // detected faults, in run order
  std::map<std::string, std::int64_t> first, final;  // condition (or "missed") -> count
};

std::vector<std::string> diagnosed_conditions() {
  std::vector<std::string> out;
  for (int i = 1; i < kSurfaceConditions; ++i) out.emplace_back(condition_name(static_cast<SurfaceCondition>(i)));
  out.emplace_back("healthy");
  out.emplace_back("missed");
  return out;
}

std::string counts_map_json(const std::map<std::string, std::int64_t>& m) {
  std::string out = "{";
  for (const std::string& k : diagnosed_conditions()) {
    const auto it = m.find(k);
    if (it != m.end())
      out += std::string(out.size() > 1 ? ", " : "") + json_string(k) + ": " + std::to_string(it->second);
  }
  return out + "}";
}

// The drawn faults of a variant's runs, grouped by (type, surface) in the order of the fault type
// and surface names, then by type alone.
std::vector<FaultGroup> fault_groups(const Campaign& c, const RunsTable& t, const VariantData& vd, bool by_surface) {
  std::map<std::pair<int, int>, FaultGroup> groups;
  for (std::size_t k = 0; k < static_cast<std::size_t>(c.fault_count); ++k) {
    const int type_col = column(t, "faults[" + std::to_string(k) + "].type");
    const int surface_col = column(t, "faults[" + std::to_string(k) + "].surface");
    const auto& det = vd.fdir[fdir_col(c, fault_col(k, "detected"))];
    const auto& first = vd.fdir[fdir_col(c, fault_col(k, "condition"))];
    const auto& final = vd.fdir[fdir_col(c, fault_col(k, "final_condition"))];
    const auto& latency = vd.fdir[fdir_col(c, fault_col(k, "latency_ms"))];
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      if (!vd.flown[r]) continue;
      const std::string& type = t.rows[r][static_cast<std::size_t>(type_col)];
      const std::string& surface = t.rows[r][static_cast<std::size_t>(surface_col)];
      const auto type_i = static_cast<int>(*fault_type_from_name(type));
      const int surface_i = by_surface ? surface_index(surface) : -1;
      FaultGroup& g = groups[{type_i, surface_i}];
      g.type = type;
      g.surface = by_surface ? surface : "";
      ++g.injected;
      if (det[r] != "true") {
        ++g.first["missed"];
        ++g.final["missed"];
        continue;
      }
      ++g.detected;
      g.isolated += first[r] == expected_condition(type) ? 1 : 0;
      ++g.first[first[r]];
      ++g.final[final[r]];
      if (const auto x = parse_number(latency[r])) g.latency_ms.push_back(*x);
    }
  }
  std::vector<FaultGroup> out;
  out.reserve(groups.size());
  for (auto& [key, g] : groups) out.push_back(std::move(g));
  return out;
}

std::string fault_group_json(const Campaign& c, const FaultGroup& g, const BootstrapIntervals& b) {
  const double conf = c.statistics.confidence;
  const Stats s = stats_of(g.latency_ms);
  std::string out = "{\"type\": " + json_string(g.type);
  if (!g.surface.empty()) out += ", \"surface\": " + json_string(g.surface);
  out += ", \"injected\": " + std::to_string(g.injected) + ", \"detected\": " + std::to_string(g.detected) +
         ", \"missed\": " + binomial_json(clopper_pearson(g.injected - g.detected, g.injected, conf)) +
         ", \"expected_condition\": " + json_string(expected_condition(g.type)) +
         ", \"isolated\": " + binomial_json(clopper_pearson(g.isolated, g.detected, conf)) +
         ", \"latency_ms\": " + stats_json(s, b) + ", \"condition\": " + counts_map_json(g.first) +
         ", \"final_condition\": " + counts_map_json(g.final) + "}";
  return out;
}

// The "fdir" object of a variant: false alarms over every run, the drawn faults' detection, latency
// and isolation per (type, surface) and per type, and the confusion matrices.
std::string fdir_json(const Campaign& c, const RunsTable& t, const VariantData& vd, const Bootstraps& boot,
                      const std::vector<std::size_t>& jobs) {
  const double conf = c.statistics.confidence;
  const auto [k, n] = count_of(false_alarm_runs(c, vd));
  std::map<std::string, std::int64_t> by_surface;
  std::int64_t total = 0;
  const auto& count = vd.fdir[fdir_col(c, "fdir.false_alarms")];
  const auto& surface = vd.fdir[fdir_col(c, "fdir.false_alarm.surface")];
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (!vd.flown[r] || count[r] == "0") continue;
    total += static_cast<std::int64_t>(std::stoll(count[r]));
    ++by_surface[surface[r]];
  }
  std::string out = "      \"fdir\": {\n        \"false_alarm_runs\": " + binomial_json(clopper_pearson(k, n, conf)) +
                    ",\n        \"false_alarms\": " + std::to_string(total) +
                    ",\n        \"first_false_alarm_by_surface\": {";
  bool first = true;
  for (const auto s : kSurfaceNames) {
    const auto it = by_surface.find(std::string(s));
    if (it == by_surface.end()) continue;
    out += std::string(first ? "" : ", ") + json_string(std::string(s)) + ": " + std::to_string(it->second);
    first = false;
  }
  out += "}";
  std::size_t job = 0;
  for (const bool by_surface_too : {true, false}) {
    const std::vector<FaultGroup> groups = fault_groups(c, t, vd, by_surface_too);
    out += std::string(",\n        \"") + (by_surface_too ? "faults" : "by_type") + "\": [";
    for (std::size_t i = 0; i < groups.size(); ++i)
      out +=
          std::string(i ? ",\n          " : "\n          ") + fault_group_json(c, groups[i], boot.at(jobs.at(job++)));
    out += groups.empty() ? "]" : "\n        ]";
    if (by_surface_too) continue;
    // Injected type -> the condition diagnosed first, and at the fault's end.
    std::string conditions;
    for (const std::string& x : diagnosed_conditions()) conditions += (conditions.empty() ? "" : ", ") + json_string(x);
    out += ",\n        \"confusion\": {\"conditions\": [" + conditions + "]";
    for (const char* which : {"first", "final"}) {
      out += std::string(", \"") + which + "\": {";
      for (std::size_t i = 0; i < groups.size(); ++i) {
        const auto& m = std::string(which) == "first" ? groups[i].first : groups[i].final;
        std::vector<double> row;
        for (const std::string& x : diagnosed_conditions()) {
          const auto it = m.find(x);
          row.push_back(it == m.end() ? 0.0 : static_cast<double>(it->second));
        }
        out += std::string(i ? ", " : "") + json_string(groups[i].type) + ": " + json_numbers(row);
      }
      out += "}";
    }
    out += "}";
  }
  return out + "\n      },\n";
}

// The bootstrap jobs of a variant's fdir latencies, in fdir_json's order.
std::vector<std::size_t> fdir_jobs(const Campaign& c, const RunsTable& t, std::size_t v, const VariantData& vd,
                                   Bootstraps& boot) {
  std::vector<std::size_t> jobs;
  for (const bool by_surface : {true, false}) {
    for (const FaultGroup& g : fault_groups(c, t, vd, by_surface)) {
      jobs.push_back(
          boot.add(c.variants[v].name + ":fdir.latency_ms:" + g.type + ":" + g.surface, stats_of(g.latency_ms).finite));
    }
  }
  return jobs;
}

// ---- sensitivity

// A dispersed parameter as numbers per run: its values, or (a drawn name) 1 where it has one value,
// 0 where another; NaN where the run has none (a fault field its type does not read).
struct Column {
  std::string name;
  std::vector<double> x;
  bool indicator = false;
};

std::vector<Column> parameter_columns(const Campaign& c, const RunsTable& t) {
  std::vector<Column> out;
  for (std::size_t p = 0; p < c.parameters.size(); ++p) {
    const Distribution& d = c.parameters[p].distribution;
    if (d.kind == DistributionKind::kFixed) continue;
    if (d.of_names) {
      for (const std::string& name : d.names) {
        Column col{c.parameters[p].name + "=" + name, {}, true};
        for (const auto& row : t.rows) {
          const std::string& cell = row[p + 1];
          col.x.push_back(cell.empty() ? kNaN : cell == name ? 1.0 : 0.0);
        }
        out.push_back(std::move(col));
      }
      continue;
    }
    Column col{c.parameters[p].name, {}, false};
    for (const auto& row : t.rows) col.x.push_back(parse_number(row[p + 1]).value_or(kNaN));
    out.push_back(std::move(col));
  }
  return out;
}

// Spearman's rho of a parameter and an outcome over the runs where both are numbers.
double rho(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> a, b;
  for (std::size_t r = 0; r < x.size(); ++r) {
    if (std::isnan(x[r]) || std::isnan(y[r])) continue;
    a.push_back(x[r]);
    b.push_back(y[r]);
  }
  return spearman(a, b);
}

std::vector<double> rhos(const std::vector<Column>& params, const std::vector<double>& y) {
  std::vector<double> out;
  out.reserve(params.size());
  for (const Column& p : params) out.push_back(rho(p.x, y));
  return out;
}

// The runs of the parameter's lowest and highest third (an indicator: where it is 0 and 1).
std::pair<std::vector<std::size_t>, std::vector<std::size_t>> extremes(const Column& p, const std::vector<double>& y) {
  std::vector<std::size_t> runs;
  for (std::size_t r = 0; r < p.x.size(); ++r) {
    if (!std::isnan(p.x[r]) && !std::isnan(y[r])) runs.push_back(r);
  }
  if (p.indicator) {
    std::vector<std::size_t> lo, hi;
    for (const std::size_t r : runs) (p.x[r] != 0.0 ? hi : lo).push_back(r);
    return {lo, hi};
  }
  std::stable_sort(runs.begin(), runs.end(), [&](std::size_t a, std::size_t b) { return p.x[a] < p.x[b]; });
  const std::size_t third = runs.size() / 3;
  return {std::vector<std::size_t>(runs.begin(), runs.begin() + static_cast<std::ptrdiff_t>(third)),
          std::vector<std::size_t>(runs.end() - static_cast<std::ptrdiff_t>(third), runs.end())};
}

// The parameters most correlated with departing (largest |rho| first, at most three), with the
// departures in each one's lowest and highest third.
std::string drivers_json(const std::vector<Column>& params, const std::vector<double>& departed,
                         const std::vector<double>& r) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < params.size(); ++i) {
    if (std::isfinite(r[i]) && r[i] != 0.0) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return std::abs(r[a]) > std::abs(r[b]); });
  order.resize(std::min<std::size_t>(order.size(), 3));
  auto share = [&](const std::vector<std::size_t>& runs) {
    std::int64_t k = 0;
    for (const std::size_t x : runs) k += departed[x] != 0.0 ? 1 : 0;
    return "{\"departed\": " + std::to_string(k) + ", \"runs\": " + std::to_string(runs.size()) + "}";
  };
  std::string out = "[";
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Column& p = params[order[i]];
    const auto [lo, hi] = extremes(p, departed);
    out += std::string(i ? ", " : "") + "{\"parameter\": " + json_string(p.name) +
           ", \"rho\": " + json_number(r[order[i]]) + ", \"" + (p.indicator ? "without" : "lowest_third") +
           "\": " + share(lo) + ", \"" + (p.indicator ? "with" : "highest_third") + "\": " + share(hi) + "}";
  }
  return out + "]";
}

// "sensitivity": every dispersed parameter's rank correlation with each outcome of each variant
// (departing, and by which limit; every real metric; kind fdir: a false alarm, each drawn fault's
// detection and latency), the departures' drivers, and with each paired comparison's outcome.
std::string sensitivity_json(const Campaign& c, const RunsTable& t, const std::vector<VariantData>& data) {
  const std::vector<Column> params = parameter_columns(c, t);
  std::string names;
  for (const Column& p : params) names += (names.empty() ? "" : ", ") + json_string(p.name);
  std::string out =
      "  \"sensitivity\": {\n    \"method\": \"Spearman rank correlation (ties: average ranks) over the "
      "runs where the parameter has a value and the outcome is a number; a drawn name is 1 where it "
      "has that value, 0 where another\",\n    \"parameters\": [" +
      names + "],\n    \"per_variant\": {";
  for (std::size_t v = 0; v < c.variants.size(); ++v) {
    const VariantData& vd = data[v];
    const RunCounts n = count_runs(c, vd);
    std::vector<std::pair<std::string, std::vector<double>>> targets = {{"departed", n.departed}};
    for (const char* axis : {"alpha", "beta", "p"}) {
      std::vector<double> y(vd.flown.size(), kNaN);
      for (std::size_t r = 0; r < y.size(); ++r) {
        if (!vd.flown[r]) continue;
        const Departure d = departure_of(c, vd, r);
        const bool hit = std::string(axis) == "alpha" ? d.alpha : std::string(axis) == "beta" ? d.beta : d.p;
        y[r] = hit ? 1.0 : 0.0;
      }
      targets.emplace_back(std::string("departed.") + axis, y);
    }
    for (std::size_t f = 0; f < metric_fields().size(); ++f) {
      if (metric_fields()[f].kind == MetricKind::kReal) targets.emplace_back(metric_fields()[f].name, vd.metric[f]);
    }
    if (c.kind == CampaignKind::kFdir) {
      targets.emplace_back("fdir.false_alarm", false_alarm_runs(c, vd));
      for (std::size_t k = 0; k < static_cast<std::size_t>(c.fault_count); ++k) {
        std::vector<double> detected(vd.flown.size(), kNaN), latency(vd.flown.size(), kNaN);
        const auto& det = vd.fdir[fdir_col(c, fault_col(k, "detected"))];
        const auto& lat = vd.fdir[fdir_col(c, fault_col(k, "latency_ms"))];
        for (std::size_t r = 0; r < detected.size(); ++r) {
          if (!vd.flown[r]) continue;
          detected[r] = det[r] == "true" ? 1.0 : 0.0;
          latency[r] = parse_number(lat[r]).value_or(kNaN);
        }
        targets.emplace_back(fault_col(k, "detected"), detected);
        targets.emplace_back(fault_col(k, "latency_ms"), latency);
      }
    }
    out += std::string(v ? "," : "") + "\n      " + json_string(c.variants[v].name) + ": {";
    std::vector<double> departed_rho;
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const std::vector<double> r = rhos(params, targets[i].second);
      if (i == 0) departed_rho = r;
      out += std::string(i ? ",\n        " : "\n        ") + json_string(targets[i].first) + ": " + json_numbers(r);
    }
    out += ",\n        \"departure_drivers\": " + drivers_json(params, n.departed, departed_rho) + "\n      }";
  }
  out += "\n    },\n    \"paired\": {";
  for (std::size_t v = 1; v < c.variants.size(); ++v) {
    out += std::string(v > 1 ? "," : "") + "\n      " + json_string(c.variants[v].name) + ": {";
    bool first = true;
    for (std::size_t f = 0; f < metric_fields().size(); ++f) {
      if (metric_fields()[f].kind != MetricKind::kReal) continue;
      out += std::string(first ? "\n        " : ",\n        ") +
             json_string("reference_lower." + metric_fields()[f].name) + ": " +
             json_numbers(rhos(params, pairs_of(data[0], data[v], f).lower));
      first = false;
    }
    out += "\n      }";
  }
  return out + (c.variants.size() > 1 ? "\n    }\n  }\n" : "}\n  }\n");
}

// ---- the whole summary

std::string paired_departed_json(const Campaign& c, const VariantData& ref, const VariantData& vd,
                                 const BootstrapIntervals& b) {
  const RunCounts a = count_runs(c, ref), x = count_runs(c, vd);
  std::int64_t pairs = 0, both = 0, only_ref = 0, only_v = 0;
  for (std::size_t r = 0; r < vd.flown.size(); ++r) {
    if (std::isnan(a.departed[r]) || std::isnan(x.departed[r])) continue;
    ++pairs;
    const bool da = a.departed[r] != 0.0, dx = x.departed[r] != 0.0;
    both += da && dx ? 1 : 0;
    only_ref += da && !dx ? 1 : 0;
    only_v += dx && !da ? 1 : 0;
  }
  const double diff = pairs ? static_cast<double>(only_v - only_ref) / static_cast<double>(pairs) : kNaN;
  return "{\"pairs\": " + std::to_string(pairs) + ", \"both\": " + std::to_string(both) +
         ", \"only_reference\": " + std::to_string(only_ref) + ", \"only_variant\": " + std::to_string(only_v) +
         ", \"difference\": " + json_number(diff) + ", \"interval\": " + interval_json(b.mean) + "}";
}

// Per run over the runs both flew: the variant's departure minus the reference's (-1, 0, 1).
std::vector<double> departed_differences(const Campaign& c, const VariantData& ref, const VariantData& vd) {
  const RunCounts a = count_runs(c, ref), x = count_runs(c, vd);
  std::vector<double> d;
  for (std::size_t r = 0; r < vd.flown.size(); ++r) {
    if (!std::isnan(a.departed[r]) && !std::isnan(x.departed[r])) d.push_back(x.departed[r] - a.departed[r]);
  }
  return d;
}

std::vector<std::size_t> real_fields() {
  std::vector<std::size_t> out;
  for (std::size_t f = 0; f < metric_fields().size(); ++f) {
    if (metric_fields()[f].kind == MetricKind::kReal) out.push_back(f);
  }
  return out;
}

std::string summary_text(const std::string& dir, const Campaign& c, const ShardInfo& whole, const RunsTable& t,
                         const Stopping& stopping, int threads) {
  const std::vector<VariantData> data = read_variants(dir + "/runs.csv", c, t);
  const std::vector<std::size_t> reals = real_fields();
  Bootstraps boot(c, whole.seed);
  // Every bootstrap first, on the threads; then the text, in order.
  std::vector<std::vector<std::size_t>> metric_job(c.variants.size()), paired_job(c.variants.size()),
      fdir_job(c.variants.size());
  std::vector<std::size_t> departed_job(c.variants.size());
  for (std::size_t v = 0; v < c.variants.size(); ++v) {
    const std::string& name = c.variants[v].name;
    for (const std::size_t f : reals) {
      metric_job[v].push_back(
          boot.add(variant_metric_key(name, metric_fields()[f].name), stats_of(flown_values(data[v], f)).finite));
    }
    if (c.kind == CampaignKind::kFdir) fdir_job[v] = fdir_jobs(c, t, v, data[v], boot);
    if (v == 0) continue;
    for (const std::size_t f : reals) {
      paired_job[v].push_back(
          boot.add("paired:" + variant_metric_key(name, metric_fields()[f].name), pairs_of(data[0], data[v], f).diff));
    }
    departed_job[v] = boot.add("paired:" + name + ":departed", departed_differences(c, data[0], data[v]));
  }
  boot.run(threads);

  const WorstRows worst = worst_rows(c, t, data);
  const WorstTrees tree_of = write_worst_trees(dir, c, whole, t, worst);
  std::string out = campaign_json(c, whole, stopping);
  out += "  \"per_variant\": {\n";
  for (std::size_t v = 0; v < c.variants.size(); ++v) {
    const VariantData& vd = data[v];
    out += "    " + json_string(c.variants[v].name) + ": {\n";
    out += counts_json(c, count_runs(c, vd), vd);
    out += "      \"metrics\": {\n";
    for (std::size_t i = 0; i < reals.size(); ++i) {
      out += std::string(i ? ",\n" : "") + "        " + json_string(metric_fields()[reals[i]].name) + ": " +
             stats_json(stats_of(flown_values(vd, reals[i])), boot.at(metric_job[v][i]));
    }
    out += "\n      },\n";
    if (c.kind == CampaignKind::kFdir) out += fdir_json(c, t, vd, boot, fdir_job[v]);
    out += "      \"worst\": {\n";
    out += worst_json(c, t, v, vd, worst, tree_of);
    out += "      }\n    }";
    out += v + 1 < c.variants.size() ? ",\n" : "\n";
  }
  out += "  },\n  \"paired\": {";
  for (std::size_t v = 1; v < c.variants.size(); ++v) {
    out += std::string(v > 1 ? "," : "") + "\n    " + json_string(c.variants[v].name) +
           ": {\"reference\": " + json_string(c.variants[0].name) + ", \"metrics\": {";
    for (std::size_t i = 0; i < reals.size(); ++i) {
      const Pairs p = pairs_of(data[0], data[v], reals[i]);
      const double n = static_cast<double>(p.diff.size());
      out += std::string(i ? "," : "") + "\n      " + json_string(metric_fields()[reals[i]].name) +
             ": {\"pairs\": " + std::to_string(p.diff.size()) + ", \"reference_lower_fraction\": " +
             json_number(p.diff.empty() ? kNaN : static_cast<double>(p.lower_n) / n) + ", \"reference_lower\": " +
             binomial_json(clopper_pearson(static_cast<std::int64_t>(p.lower_n),
                                           static_cast<std::int64_t>(p.diff.size()), c.statistics.confidence)) +
             ", \"equal_fraction\": " + json_number(p.diff.empty() ? kNaN : static_cast<double>(p.equal_n) / n) +
             ", \"difference\": " + stats_json(stats_of(p.diff), boot.at(paired_job[v][i])) + "}";
    }
    out += "\n    },\n    \"departed\": " + paired_departed_json(c, data[0], data[v], boot.at(departed_job[v])) + "}";
  }
  out += c.variants.size() > 1 ? "\n  },\n" : "},\n";
  out += sensitivity_json(c, t, data);
  return out + "}\n";
}

void check_fingerprint(const std::string& dir, const Campaign& c, const ShardInfo& whole) {
  if (c.fingerprint != whole.fingerprint) {
    throw std::runtime_error(dir + ": its runs were made from another version of " + whole.campaign_file +
                             " or of the config files it reads (fingerprint " + hex64(whole.fingerprint) + ", now " +
                             hex64(c.fingerprint) + ")");
  }
}

// dir/runs.csv of the whole campaign: one row per run, in run order.
RunsTable read_whole_runs(const std::string& dir, const ShardInfo& whole) {
  RunsTable t = read_runs_csv((fs::path(dir) / "runs.csv").string());
  if (static_cast<std::int64_t>(t.rows.size()) != whole.runs) {
    throw std::runtime_error(dir + "/runs.csv: " + std::to_string(t.rows.size()) + " runs, expected " +
                             std::to_string(whole.runs));
  }
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (t.rows[r][0] != std::to_string(r))
      throw std::runtime_error(dir + "/runs.csv: row " + std::to_string(r + 2) + " is run " + t.rows[r][0] +
                               ", expected " + std::to_string(r));
  }
  return t;
}

}  // namespace

void write_summary(const std::string& dir, const Campaign& c, const ShardInfo& whole, const Stopping& stopping,
                   int threads) {
  check_fingerprint(dir, c, whole);
  const RunsTable t = read_whole_runs(dir, whole);
  write_file(fs::path(dir) / "summary.json", summary_text(dir, c, whole, t, stopping, threads));
}

// ---- --until

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = s.find(sep, start);
    out.push_back(s.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return out;
    start = at + 1;
  }
}

}  // namespace

StopTarget parse_stop_target(const std::string& text, const Campaign& c) {
  StopTarget t;
  t.text = text;
  const std::size_t op = text.find_first_of("<>");
  const std::string syntax = "expected [VARIANT.]QUANTITY.MEASURE<NUMBER (or >NUMBER), e.g. departed.upper<0.05";
  if (op == std::string::npos || text.find_first_of("<>", op + 1) != std::string::npos)
    throw std::invalid_argument("'" + text + "': " + syntax);
  t.below = text[op] == '<';
  const auto value = parse_number(text.substr(op + 1));
  if (!value || !std::isfinite(*value))
    throw std::invalid_argument("'" + text + "': '" + text.substr(op + 1) + "' is not a number (" + syntax + ")");
  t.value = *value;
  std::vector<std::string> parts = split(text.substr(0, op), '.');
  if (parts.size() < 2) throw std::invalid_argument("'" + text + "': " + syntax);
  const std::string measure = parts.back();
  parts.pop_back();
  if (measure == "upper") {
    t.measure = StopTarget::Measure::kUpper;
  } else if (measure == "lower") {
    t.measure = StopTarget::Measure::kLower;
  } else if (measure == "halfwidth") {
    t.measure = StopTarget::Measure::kHalfWidth;
  } else {
    throw std::invalid_argument("'" + text + "': the measure '" + measure + "' is not upper, lower or halfwidth");
  }
  for (const Variant& v : c.variants) {
    if (parts.front() == v.name) {
      t.variant = v.name;
      parts.erase(parts.begin());
      break;
    }
  }
  std::string joined;
  for (const std::string& p : parts) joined += (joined.empty() ? "" : ".") + p;
  if (joined == "departed" || joined == "bounded" || joined == "false_alarm") {
    if (joined == "false_alarm" && c.kind != CampaignKind::kFdir)
      throw std::invalid_argument("'" + text + "': false_alarm needs a campaign of kind fdir");
    t.quantity = joined;
    return t;
  }
  const std::size_t dot = joined.rfind('.');
  const std::string stat = dot == std::string::npos ? "" : joined.substr(dot + 1);
  const std::string metric = dot == std::string::npos ? joined : joined.substr(0, dot);
  const int f = metric_index(metric);
  if (f < 0 || metric_fields()[static_cast<std::size_t>(f)].kind != MetricKind::kReal ||
      (stat != "mean" && stat != "p50" && stat != "p95" && stat != "p99")) {
    throw std::invalid_argument("'" + text + "': '" + joined +
                                "' is not departed, bounded, false_alarm or a real metric of metrics.json with "
                                ".mean, .p50, .p95 or .p99 (e.g. rms.alpha_deg.p95)");
  }
  t.quantity = metric;
  t.statistic = stat;
  return t;
}

std::vector<TargetReading> read_target(const Campaign& c, const RunsTable& t, std::uint64_t seed,
                                       const StopTarget& target) {
  const std::vector<VariantData> data = read_variants("runs", c, t);
  std::vector<TargetReading> out;
  for (std::size_t v = 0; v < c.variants.size(); ++v) {
    if (!target.variant.empty() && target.variant != c.variants[v].name) continue;
    const VariantData& vd = data[v];
    double value = kNaN;
    if (target.statistic.empty()) {
      std::pair<std::int64_t, std::int64_t> kn;
      if (target.quantity == "departed") {
        kn = count_of(count_runs(c, vd).departed);
      } else if (target.quantity == "bounded") {
        const RunCounts n = count_runs(c, vd);
        kn = {n.bounded, n.flown};
      } else {
        kn = count_of(false_alarm_runs(c, vd));
      }
      const BinomialBounds b = clopper_pearson(kn.first, kn.second, c.statistics.confidence);
      value = target.measure == StopTarget::Measure::kUpper   ? b.upper_bound
              : target.measure == StopTarget::Measure::kLower ? b.lower_bound
                                                              : 0.5 * (b.interval.upper - b.interval.lower);
    } else {
      const std::size_t f = field_of(target.quantity);
      const std::string& name = c.variants[v].name;
      // The interval summary.json states, from the same stream.
      const BootstrapIntervals b = bootstrap_intervals(
          stats_of(flown_values(vd, f)).finite, c.statistics.bootstrap_resamples, c.statistics.confidence,
          bootstrap_stream(seed, variant_metric_key(name, target.quantity)));
      const Interval& i = target.statistic == "mean"  ? b.mean
                          : target.statistic == "p50" ? b.p50
                          : target.statistic == "p95" ? b.p95
                                                      : b.p99;
      value = target.measure == StopTarget::Measure::kUpper   ? i.upper
              : target.measure == StopTarget::Measure::kLower ? i.lower
                                                              : 0.5 * (i.upper - i.lower);
    }
    const bool met = std::isfinite(value) && (target.below ? value < target.value : value > target.value);
    out.push_back({c.variants[v].name, value, met});
  }
  return out;
}

}  // namespace fcs::campaign
