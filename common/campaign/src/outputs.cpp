#include "fcs/campaign/outputs.hpp"

#include "fcs/campaign/sample.hpp"
#include "fcs/campaign/scenario_tree.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace fcs::campaign {

namespace {

namespace fs = std::filesystem;

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot open " + path.string() + " for writing: " + std::strerror(errno));
  f << text;
  if (!f.flush()) throw std::runtime_error("write to " + path.string() + " failed");
}

std::vector<std::string> read_lines(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open " + path.string() + ": " + std::strerror(errno));
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(f, line)) lines.push_back(line);
  return lines;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = line.find(',', start);
    cells.push_back(line.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return cells;
    start = at + 1;
  }
}

std::string join_csv(const std::vector<std::string>& cells) {
  std::string out;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) out.push_back(',');
    out += cells[i];
  }
  return out;
}

// runs.csv has no quoting: an error message keeps to one plain cell.
std::string plain_cell(std::string s) {
  for (char& ch : s) {
    if (ch == ',' || ch == '\n' || ch == '\r' || ch == '"') ch = ch == ',' ? ';' : ' ';
  }
  return s;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(ch)));
          out += buf;
        } else {
          out.push_back(ch);
        }
    }
  }
  return out + "\"";
}

// A JSON number: shortest exact, null for NaN and infinities (JSON has neither).
std::string json_number(double v) { return std::isfinite(v) ? format_number(v) : "null"; }

std::optional<double> parse_number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec != std::errc() || res.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

std::string hex64(std::uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string format_metric(const RunMetrics& m, std::size_t field) {
  const MetricField& f = metric_fields()[field];
  const double v = metric_value(m, field);
  switch (f.kind) {
    case MetricKind::kCount:
      return std::to_string(static_cast<long long>(v));
    case MetricKind::kFlag:
      return v != 0.0 ? "true" : "false";
    case MetricKind::kReal:
      return format_number(v);
  }
  return "";
}

std::string shard_json(const ShardInfo& s) {
  std::string out = "{\n";
  out += "  \"campaign\": " + json_string(s.campaign) + ",\n";
  out += "  \"campaign_file\": " + json_string(s.campaign_file) + ",\n";
  out += "  \"fingerprint\": " + json_string(hex64(s.fingerprint)) + ",\n";
  out += "  \"seed\": " + std::to_string(s.seed) + ",\n";
  out += "  \"runs\": " + std::to_string(s.runs) + ",\n";
  out += "  \"shard\": {\"index\": " + std::to_string(s.index) + ", \"count\": " + std::to_string(s.count) +
         ", \"first_run\": " + std::to_string(s.first) + ", \"last_run\": " + std::to_string(s.last - 1) + "}\n";
  return out + "}\n";
}

std::string envelope_header(const Campaign& c) {
  std::string h = "run,variant,signal";
  const std::int64_t stride = c.envelope_stride_steps();
  for (std::int64_t k = 0; k < c.envelope_samples(); ++k)
    h += "," + format_number(step_time(k * stride, c.base.step_s));
  return h;
}

void append_envelope(std::string& out, std::int64_t run, const std::string& variant, const std::vector<double>& data,
                     std::size_t samples, const char* const names[3]) {
  for (std::size_t j = 0; j < 3; ++j) {
    out += std::to_string(run) + "," + variant + "," + names[j];
    for (std::size_t k = 0; k < samples; ++k) {
      out.push_back(',');
      const std::size_t at = 3 * k + j;
      out += at < data.size() ? format_number(data[at]) : "nan";
    }
    out.push_back('\n');
  }
}

// ---- statistics

struct Stats {
  std::size_t count = 0, non_finite = 0;
  double mean = std::nan(""), p50 = std::nan(""), p95 = std::nan(""), p99 = std::nan(""), max = std::nan("");
};

Stats stats_of(const std::vector<double>& values) {
  Stats s;
  std::vector<double> finite;
  for (const double v : values) {
    if (std::isfinite(v)) {
      finite.push_back(v);
    } else {
      ++s.non_finite;
    }
  }
  s.count = values.size();
  if (finite.empty()) return s;
  double sum = 0.0;
  for (const double v : finite) sum += v;  // in run order: the same sum however the runs were split
  s.mean = sum / static_cast<double>(finite.size());
  std::sort(finite.begin(), finite.end());
  s.p50 = percentile_nearest_rank(finite, 50.0);
  s.p95 = percentile_nearest_rank(finite, 95.0);
  s.p99 = percentile_nearest_rank(finite, 99.0);
  s.max = finite.back();
  return s;
}

std::string stats_json(const Stats& s) {
  return "{\"mean\": " + json_number(s.mean) + ", \"p50\": " + json_number(s.p50) + ", \"p95\": " + json_number(s.p95) +
         ", \"p99\": " + json_number(s.p99) + ", \"max\": " + json_number(s.max) +
         ", \"count\": " + std::to_string(s.count) + ", \"non_finite\": " + std::to_string(s.non_finite) + "}";
}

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

int column(const RunsTable& t, const std::string& name) {
  for (std::size_t i = 0; i < t.header.size(); ++i) {
    if (t.header[i] == name) return static_cast<int>(i);
  }
  throw std::runtime_error("runs.csv has no column '" + name + "'");
}

// Shard directory `dir` is of another campaign run than `first_dir`: on `what`, it has y, first_dir x.
[[noreturn]] void shard_differs(const std::string& dir, const std::string& first_dir, const std::string& what,
                                const std::string& x, const std::string& y) {
  throw std::runtime_error("merge: " + dir + " is a shard of another campaign run (" + what + " " + y + ", " +
                           first_dir + " has " + x + ")");
}

// Larger is worse; NaN and infinities (an unbounded run) are worse than any number.
double badness(double v) { return std::isfinite(v) ? v : std::numeric_limits<double>::infinity(); }

}  // namespace

std::pair<std::int64_t, std::int64_t> shard_range(std::int64_t runs, int index, int count) {
  // runs and count are at most 1e9 (the CLI's limits), so the products fit in 64 bits.
  if (count < 1 || index < 0 || index >= count || runs < 0 || runs > 1000000000)
    throw std::invalid_argument("shard_range: bad shard");
  return {runs * index / count, runs * (index + 1) / count};
}

RunsTable runs_table(const Campaign& c, const std::vector<RunResult>& results) {
  RunsTable t;
  t.header.push_back("run");
  for (const Parameter& p : c.parameters) t.header.push_back(p.name);
  for (const Variant& v : c.variants) {
    for (const MetricField& f : metric_fields()) t.header.push_back(v.name + "." + f.name);
    t.header.push_back(v.name + ".error");
  }
  for (const RunResult& r : results) {
    std::vector<std::string> row;
    row.reserve(t.header.size());
    row.push_back(std::to_string(r.sample.run));
    for (const Value& v : r.sample.values) row.push_back(format_value(v));
    for (const VariantRun& v : r.variants) {
      for (std::size_t f = 0; f < metric_fields().size(); ++f)
        row.push_back(v.error.empty() ? format_metric(v.metrics, f) : "");
      row.push_back(plain_cell(v.error));
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

void write_runs_csv(const std::string& path, const RunsTable& t) {
  std::string out = join_csv(t.header) + "\n";
  for (const auto& row : t.rows) out += join_csv(row) + "\n";
  write_file(path, out);
}

RunsTable read_runs_csv(const std::string& path) {
  const std::vector<std::string> lines = read_lines(path);
  if (lines.empty()) throw std::runtime_error(path + ": empty (no header)");
  RunsTable t;
  t.header = split_csv(lines[0]);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    std::vector<std::string> row = split_csv(lines[i]);
    if (row.size() != t.header.size()) {
      throw std::runtime_error(path + ":" + std::to_string(i + 1) + ": " + std::to_string(row.size()) +
                               " cells, the header has " + std::to_string(t.header.size()));
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

void write_shard_outputs(const std::string& dir, const Campaign& c, const ShardInfo& info,
                         const std::vector<RunResult>& results) {
  const fs::path d(dir);
  write_runs_csv((d / "runs.csv").string(), runs_table(c, results));
  const auto samples = static_cast<std::size_t>(c.envelope_samples());
  static const char* const kStates3[3] = {"alpha_rad", "beta_rad", "p_rad_s"};
  static const char* const kRefs3[3] = {"alpha_ref_rad", "beta_ref_rad", "p_ref_rad_s"};
  std::string env = envelope_header(c) + "\n";
  for (const RunResult& r : results) {
    append_envelope(env, r.sample.run, "reference", r.reference_envelope, samples, kRefs3);
    for (std::size_t v = 0; v < r.variants.size(); ++v) {
      append_envelope(env, r.sample.run, c.variants[v].name, r.variants[v].envelope, samples, kStates3);
    }
  }
  write_file(d / "envelope.csv", env);
  write_file(d / "shard.json", shard_json(info));
}

ShardInfo read_shard_json(const std::string& path) {
  try {
    const YAML::Node n = YAML::LoadFile(path);  // JSON is YAML
    ShardInfo s;
    s.campaign = n["campaign"].as<std::string>();
    s.campaign_file = n["campaign_file"].as<std::string>();
    s.fingerprint = std::stoull(n["fingerprint"].as<std::string>(), nullptr, 16);
    s.seed = n["seed"].as<std::uint64_t>();
    s.runs = n["runs"].as<std::int64_t>();
    s.index = n["shard"]["index"].as<int>();
    s.count = n["shard"]["count"].as<int>();
    s.first = n["shard"]["first_run"].as<std::int64_t>();
    s.last = n["shard"]["last_run"].as<std::int64_t>() + 1;  // the file says the last run, inclusive
    return s;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not a shard.json written by fcs-campaign (" + e.what() + ")");
  }
}

ShardInfo merge_shards(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw std::runtime_error("merge: no shard directories given");
  std::vector<std::pair<ShardInfo, std::string>> shards;
  shards.reserve(dirs.size());
  for (const std::string& d : dirs) shards.emplace_back(read_shard_json((fs::path(d) / "shard.json").string()), d);
  const ShardInfo& a = shards.front().first;
  const std::string& first_dir = shards.front().second;
  for (const auto& [s, d] : shards) {
    if (s.campaign != a.campaign) shard_differs(d, first_dir, "campaign", a.campaign, s.campaign);
    if (s.fingerprint != a.fingerprint)
      shard_differs(d, first_dir, "fingerprint", hex64(a.fingerprint), hex64(s.fingerprint));
    if (s.seed != a.seed) shard_differs(d, first_dir, "seed", std::to_string(a.seed), std::to_string(s.seed));
    if (s.runs != a.runs) shard_differs(d, first_dir, "runs", std::to_string(a.runs), std::to_string(s.runs));
    if (s.count != a.count)
      shard_differs(d, first_dir, "shard count", std::to_string(a.count), std::to_string(s.count));
    const auto range = shard_range(s.runs, s.index, s.count);
    if (range.first != s.first || range.second != s.last)
      throw std::runtime_error("merge: " + d + "/shard.json: its run range is not shard " + std::to_string(s.index) +
                               "'s");
  }
  std::sort(shards.begin(), shards.end(), [](const auto& x, const auto& y) { return x.first.index < y.first.index; });
  for (int i = 0; i < a.count; ++i) {
    const bool present = i < static_cast<int>(shards.size()) && shards[static_cast<std::size_t>(i)].first.index == i;
    if (!present) {
      std::string given;
      for (const auto& s : shards) given += (given.empty() ? "" : ", ") + std::to_string(s.first.index);
      throw std::runtime_error("merge: shard " + std::to_string(i) + "/" + std::to_string(a.count) +
                               " is missing or repeated (shards given: " + given + ")");
    }
  }
  if (static_cast<int>(shards.size()) != a.count) throw std::runtime_error("merge: more shard directories than shards");

  RunsTable merged;
  std::string envelope;
  for (const auto& [s, d] : shards) {
    RunsTable t = read_runs_csv((fs::path(d) / "runs.csv").string());
    if (merged.header.empty()) merged.header = t.header;
    if (t.header != merged.header)
      throw std::runtime_error("merge: " + d + "/runs.csv has other columns than " + shards.front().second +
                               "/runs.csv");
    if (static_cast<std::int64_t>(t.rows.size()) != s.last - s.first) {
      throw std::runtime_error("merge: " + d + "/runs.csv has " + std::to_string(t.rows.size()) + " runs, its shard " +
                               std::to_string(s.last - s.first));
    }
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      if (t.rows[i][0] != std::to_string(s.first + static_cast<std::int64_t>(i))) {
        throw std::runtime_error("merge: " + d + "/runs.csv row " + std::to_string(i + 2) + " is run " + t.rows[i][0] +
                                 ", expected " + std::to_string(s.first + static_cast<std::int64_t>(i)));
      }
      merged.rows.push_back(std::move(t.rows[i]));
    }
    const std::vector<std::string> lines = read_lines(fs::path(d) / "envelope.csv");
    if (lines.empty()) throw std::runtime_error("merge: " + d + "/envelope.csv is empty");
    if (envelope.empty()) envelope = lines[0] + "\n";
    if (envelope.compare(0, lines[0].size(), lines[0]) != 0)
      throw std::runtime_error("merge: " + d + "/envelope.csv has other columns");
    for (std::size_t i = 1; i < lines.size(); ++i) envelope += lines[i] + "\n";
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error("cannot create " + out_dir + ": " + ec.message());
  clear_outputs(out_dir);
  write_runs_csv((fs::path(out_dir) / "runs.csv").string(), merged);
  write_file(fs::path(out_dir) / "envelope.csv", envelope);
  ShardInfo whole = a;
  whole.index = 0;
  whole.count = 1;
  whole.first = 0;
  whole.last = a.runs;
  write_file(fs::path(out_dir) / "shard.json", shard_json(whole));
  return whole;
}

void clear_outputs(const std::string& dir) {
  for (const char* name : {"runs.csv", "envelope.csv", "shard.json", "summary.json", "worst", "plots"}) {
    std::error_code ec;
    fs::remove_all(fs::path(dir) / name, ec);
    if (ec) throw std::runtime_error("cannot remove " + (fs::path(dir) / name).string() + ": " + ec.message());
  }
}

namespace {

// ---- summary.json

std::size_t field_of(const std::string& name) { return static_cast<std::size_t>(metric_index(name)); }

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

// One variant's runs as runs.csv has them: each metric's values in run order (NaN where the variant
// was not flown) and each run's error (empty: flown).
struct VariantData {
  std::vector<bool> flown;
  std::vector<std::vector<double>> metric;  // [field][run]
  std::vector<std::string> error;
};

// The value of a metric cell of `row`: a flag is 1 or 0, anything else a number.
double metric_cell(const std::string& dir, const RunsTable& t, const std::vector<std::string>& row, int col,
                   MetricKind kind) {
  const std::string& cell = row[static_cast<std::size_t>(col)];
  if (kind == MetricKind::kFlag) return cell == "true" ? 1.0 : 0.0;
  const auto x = parse_number(cell);
  if (!x) {
    throw std::runtime_error(dir + "/runs.csv: run " + row[0] + ": '" + t.header[static_cast<std::size_t>(col)] +
                             "' is '" + cell + "', not a number");
  }
  return *x;
}

VariantData read_variant(const std::string& dir, const RunsTable& t, const std::string& variant) {
  const std::vector<MetricField>& fields = metric_fields();
  VariantData vd;
  vd.metric.assign(fields.size(), std::vector<double>(t.rows.size(), std::nan("")));
  const int error_col = column(t, variant + ".error");
  std::vector<int> cols;
  cols.reserve(fields.size());
  for (const MetricField& f : fields) cols.push_back(column(t, variant + "." + f.name));
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const auto& row = t.rows[r];
    vd.error.push_back(row[static_cast<std::size_t>(error_col)]);
    vd.flown.push_back(vd.error.back().empty());
    if (!vd.flown.back()) continue;
    for (std::size_t f = 0; f < fields.size(); ++f) vd.metric[f][r] = metric_cell(dir, t, row, cols[f], fields[f].kind);
  }
  return vd;
}

// (variant, metric) -> the worst runs_per_metric flown rows by that metric, worst first (ties: lower run first).
using WorstRows = std::map<std::pair<std::size_t, std::string>, std::vector<std::size_t>>;
// (variant, row) -> the worst run's scenario file, relative to the output directory.
using WorstTrees = std::map<std::pair<std::size_t, std::size_t>, std::string>;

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

// The campaign, its variants, parameters and departure limits: summary.json up to "per_variant".
std::string campaign_json(const Campaign& c, const ShardInfo& whole) {
  std::string out = "{\n";
  out += "  \"campaign\": " + json_string(c.name) + ",\n";
  out += "  \"description\": " + json_string(c.description) + ",\n";
  out += "  \"campaign_file\": " + json_string(whole.campaign_file) + ",\n";
  out += "  \"fingerprint\": " + json_string(hex64(c.fingerprint)) + ",\n";
  out += "  \"base_scenario\": " + json_string(c.base_scenario_name) + ",\n";
  out += "  \"seed\": " + std::to_string(whole.seed) + ",\n";
  out += "  \"runs\": " + std::to_string(whole.runs) + ",\n";
  out += "  \"duration_s\": " + json_number(c.duration()) + ",\n";
  out += "  \"variants\": [";
  for (std::size_t v = 0; v < c.variants.size(); ++v) {
    const Variant& var = c.variants[v];
    out += std::string(v ? ", " : "") + "{\"name\": " + json_string(var.name) +
           ", \"controller\": " + json_string(var.controller) + ", \"allocator\": " + json_string(var.allocator) +
           ", \"reconfiguration\": " + json_string(reconfiguration_name(var.reconfiguration)) + "}";
  }
  out += "],\n  \"parameters\": [";
  for (std::size_t p = 0; p < c.parameters.size(); ++p)
    out += std::string(p ? "," : "") + "\n    " + distribution_json(c.parameters[p]);
  out += "\n  ],\n";
  out += "  \"departure\": {\"max_abs_alpha_deg\": " + json_number(c.departure.max_abs_alpha_deg) +
         ", \"max_abs_beta_deg\": " + json_number(c.departure.max_abs_beta_deg) +
         ", \"max_abs_p_deg_s\": " + json_number(c.departure.max_abs_p_deg_s) + "},\n";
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

// How a variant's runs ended: flown or an error, bounded, departed.
struct RunCounts {
  std::size_t flown = 0, bounded = 0;
  std::vector<std::int64_t> departed_runs, error_runs;
};

RunCounts count_runs(const Campaign& c, const VariantData& vd) {
  const std::size_t f_bounded = field_of("bounded");
  RunCounts n;
  for (std::size_t r = 0; r < vd.flown.size(); ++r) {
    if (!vd.flown[r]) {
      n.error_runs.push_back(static_cast<std::int64_t>(r));
      continue;
    }
    ++n.flown;
    RunMetrics m;
    m.bounded = vd.metric[f_bounded][r] != 0.0;
    m.max_abs_alpha_deg = vd.metric[field_of("max_abs.alpha_deg")][r];
    m.max_abs_beta_deg = vd.metric[field_of("max_abs.beta_deg")][r];
    m.max_abs_p_deg_s = vd.metric[field_of("max_abs.p_deg_s")][r];
    if (m.bounded) ++n.bounded;
    if (departed(c, m)) n.departed_runs.push_back(static_cast<std::int64_t>(r));
  }
  return n;
}

// A variant's "flown" to "departed_runs" lines.
std::string counts_json(const RunCounts& n, const VariantData& vd) {
  const double nf = static_cast<double>(n.flown);
  const double departed_n = static_cast<double>(n.departed_runs.size());
  std::string out;
  out += "      \"flown\": " + std::to_string(n.flown) + ",\n";
  out += "      \"errors\": " + std::to_string(n.error_runs.size()) + ",\n";
  if (!n.error_runs.empty()) {
    out += "      \"first_error\": {\"run\": " + std::to_string(n.error_runs.front()) +
           ", \"error\": " + json_string(vd.error[static_cast<std::size_t>(n.error_runs.front())]) + "},\n";
  }
  out += "      \"bounded_fraction\": " + json_number(n.flown ? static_cast<double>(n.bounded) / nf : std::nan("")) +
         ",\n";
  out += "      \"departed_fraction\": " + json_number(n.flown ? departed_n / nf : std::nan("")) + ",\n";
  out += "      \"departed_runs\": [";
  for (std::size_t i = 0; i < n.departed_runs.size(); ++i) out += (i ? ", " : "") + std::to_string(n.departed_runs[i]);
  return out + "],\n";
}

// The statistics of every real metric over the runs the variant flew.
std::string metric_stats_json(const VariantData& vd) {
  const std::vector<MetricField>& fields = metric_fields();
  std::string out;
  bool first = true;
  for (std::size_t f = 0; f < fields.size(); ++f) {
    if (fields[f].kind != MetricKind::kReal) continue;
    std::vector<double> values;
    for (std::size_t r = 0; r < vd.flown.size(); ++r) {
      if (vd.flown[r]) values.push_back(vd.metric[f][r]);
    }
    out += std::string(first ? "" : ",\n") + "        " + json_string(fields[f].name) + ": " +
           stats_json(stats_of(values));
    first = false;
  }
  return out;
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

// "per_variant": counts, metric statistics and worst runs of each variant.
std::string per_variant_json(const Campaign& c, const RunsTable& t, const std::vector<VariantData>& data,
                             const WorstRows& worst, const WorstTrees& tree_of) {
  std::string out = "  \"per_variant\": {\n";
  for (std::size_t v = 0; v < c.variants.size(); ++v) {
    const VariantData& vd = data[v];
    out += "    " + json_string(c.variants[v].name) + ": {\n";
    out += counts_json(count_runs(c, vd), vd);
    out += "      \"metrics\": {\n";
    out += metric_stats_json(vd);
    out += "\n      },\n      \"worst\": {\n";
    out += worst_json(c, t, v, vd, worst, tree_of);
    out += "      }\n    }";
    out += v + 1 < c.variants.size() ? ",\n" : "\n";
  }
  return out + "  },\n";
}

// Variant v against the reference (the first) on metric f, over the runs both flew to finite values.
std::string paired_metric_json(const VariantData& ref_data, const VariantData& vd, std::size_t f) {
  std::vector<double> diff;
  std::size_t lower = 0, equal = 0;
  for (std::size_t r = 0; r < vd.flown.size(); ++r) {
    if (!ref_data.flown[r] || !vd.flown[r]) continue;
    const double ref = ref_data.metric[f][r], x = vd.metric[f][r];
    if (!std::isfinite(ref) || !std::isfinite(x)) continue;
    diff.push_back(x - ref);
    if (ref < x) ++lower;
    if (ref == x) ++equal;
  }
  const Stats s = stats_of(diff);
  const double n = static_cast<double>(diff.size());
  return "{\"pairs\": " + std::to_string(diff.size()) + ", \"reference_lower_fraction\": " +
         json_number(diff.empty() ? std::nan("") : static_cast<double>(lower) / n) +
         ", \"equal_fraction\": " + json_number(diff.empty() ? std::nan("") : static_cast<double>(equal) / n) +
         ", \"difference\": " + stats_json(s) + "}";
}

// "paired": each variant against the first, run by run, metric by metric.
std::string paired_json(const Campaign& c, const std::vector<VariantData>& data) {
  const std::vector<MetricField>& fields = metric_fields();
  std::string out = "  \"paired\": {";
  for (std::size_t v = 1; v < c.variants.size(); ++v) {
    out += std::string(v > 1 ? "," : "") + "\n    " + json_string(c.variants[v].name) +
           ": {\"reference\": " + json_string(c.variants[0].name) + ", \"metrics\": {";
    bool first = true;
    for (std::size_t f = 0; f < fields.size(); ++f) {
      if (fields[f].kind != MetricKind::kReal) continue;
      out += std::string(first ? "" : ",") + "\n      " + json_string(fields[f].name) + ": " +
             paired_metric_json(data[0], data[v], f);
      first = false;
    }
    out += "\n    }}";
  }
  return out + (c.variants.size() > 1 ? "\n  }\n" : "}\n");
}

}  // namespace

void write_summary(const std::string& dir, const Campaign& c, const ShardInfo& whole) {
  check_fingerprint(dir, c, whole);
  const RunsTable t = read_whole_runs(dir, whole);
  std::vector<VariantData> data;
  data.reserve(c.variants.size());
  for (const Variant& v : c.variants) data.push_back(read_variant(dir, t, v.name));
  const WorstRows worst = worst_rows(c, t, data);
  const WorstTrees tree_of = write_worst_trees(dir, c, whole, t, worst);
  std::string out = campaign_json(c, whole);
  out += per_variant_json(c, t, data, worst, tree_of);
  out += paired_json(c, data);
  out += "}\n";
  write_file(fs::path(dir) / "summary.json", out);
}

}  // namespace fcs::campaign
