#include "fcs/campaign/outputs.hpp"

#include "fcs/campaign/sample.hpp"
#include "text.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace fcs::campaign {

namespace {

namespace fs = std::filesystem;
using detail::hex64;
using detail::join_csv;
using detail::json_string;
using detail::read_lines;
using detail::split_csv;
using detail::write_file;

// runs.csv has no quoting: an error message keeps to one plain cell.
std::string plain_cell(std::string s) {
  for (char& ch : s) {
    if (ch == ',' || ch == '\n' || ch == '\r' || ch == '"') ch = ch == ',' ? ';' : ' ';
  }
  return s;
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

// A number that may be absent (NaN): empty.
std::string optional_number(double v) { return std::isnan(v) ? "" : format_number(v); }

// The fdir cells of a flown variant, in fdir_columns' order.
std::vector<std::string> fdir_cells(const Campaign& c, const FdirOutcome& f) {
  std::vector<std::string> cells = {std::to_string(f.detections), std::to_string(f.false_alarms),
                                    std::to_string(f.missed),     f.false_alarm_surface,
                                    f.false_alarm_condition,      optional_number(f.false_alarm_t_s)};
  for (std::size_t k = 0; k < static_cast<std::size_t>(c.fault_count); ++k) {
    const FaultOutcome o = k < f.faults.size() ? f.faults[k] : FaultOutcome{};
    cells.insert(cells.end(), {o.detected ? "true" : "false", o.condition, o.final_condition,
                               o.detected ? optional_number(o.latency_ms) : ""});
  }
  return cells;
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

// Shard directory `dir` is of another campaign run than `first_dir`: on `what`, it has y, first_dir x.
[[noreturn]] void shard_differs(const std::string& dir, const std::string& first_dir, const std::string& what,
                                const std::string& x, const std::string& y) {
  throw std::runtime_error("merge: " + dir + " is a shard of another campaign run (" + what + " " + y + ", " +
                           first_dir + " has " + x + ")");
}

// A file written through a stream, failures named.
class OutFile {
 public:
  explicit OutFile(fs::path path) : path_(std::move(path)), f_(path_, std::ios::binary | std::ios::trunc) {
    if (!f_) throw std::runtime_error("cannot open " + path_.string() + " for writing: " + std::strerror(errno));
  }
  void put(const std::string& text) { f_ << text; }
  void close() {
    if (!f_.flush()) throw std::runtime_error("write to " + path_.string() + " failed");
  }

 private:
  fs::path path_;
  std::ofstream f_;
};

}  // namespace

std::pair<std::int64_t, std::int64_t> shard_range(std::int64_t runs, int index, int count) {
  // runs and count are at most 1e9 (the CLI's limits), so the products fit in 64 bits.
  if (count < 1 || index < 0 || index >= count || runs < 0 || runs > 1000000000)
    throw std::invalid_argument("shard_range: bad shard");
  return {runs * index / count, runs * (index + 1) / count};
}

std::vector<std::string> fdir_columns(const Campaign& c) {
  std::vector<std::string> out = {"fdir.detections",          "fdir.false_alarms",          "fdir.missed",
                                  "fdir.false_alarm.surface", "fdir.false_alarm.condition", "fdir.false_alarm.t_s"};
  for (int k = 0; k < c.fault_count; ++k) {
    const std::string pre = "fdir.faults[" + std::to_string(k) + "].";
    for (const char* leaf : {"detected", "condition", "final_condition", "latency_ms"}) out.push_back(pre + leaf);
  }
  return out;
}

std::vector<std::string> runs_header(const Campaign& c) {
  std::vector<std::string> h = {"run"};
  for (const Parameter& p : c.parameters) h.push_back(p.name);
  for (const Variant& v : c.variants) {
    for (const MetricField& f : metric_fields()) h.push_back(v.name + "." + f.name);
    if (c.kind == CampaignKind::kFdir) {
      for (const std::string& f : fdir_columns(c)) h.push_back(v.name + "." + f);
    }
    h.push_back(v.name + ".error");
  }
  return h;
}

std::vector<std::string> variant_cells(const Campaign& c, const VariantRun& v) {
  std::vector<std::string> row;
  for (std::size_t f = 0; f < metric_fields().size(); ++f)
    row.push_back(v.error.empty() ? format_metric(v.metrics, f) : "");
  if (c.kind == CampaignKind::kFdir) {
    const std::vector<std::string> cells =
        v.error.empty() ? fdir_cells(c, v.fdir) : std::vector<std::string>(fdir_columns(c).size());
    row.insert(row.end(), cells.begin(), cells.end());
  }
  row.push_back(plain_cell(v.error));
  return row;
}

std::vector<std::string> run_cells(const Campaign& c, const RunResult& r) {
  std::vector<std::string> row;
  row.push_back(std::to_string(r.sample.run));
  for (const Value& v : r.sample.values) row.push_back(format_value(v));
  for (const VariantRun& v : r.variants) {
    const std::vector<std::string> cells = variant_cells(c, v);
    row.insert(row.end(), cells.begin(), cells.end());
  }
  return row;
}

std::string envelope_header(const Campaign& c) {
  std::string h = "run,variant,signal";
  const std::int64_t stride = c.envelope_stride_steps();
  for (std::int64_t k = 0; k < c.envelope_samples(); ++k)
    h += "," + format_number(step_time(k * stride, c.base.step_s));
  return h;
}

RunRecord run_record(const Campaign& c, const RunResult& r) {
  static const char* const kStates3[3] = {"alpha_rad", "beta_rad", "p_rad_s"};
  static const char* const kRefs3[3] = {"alpha_ref_rad", "beta_ref_rad", "p_ref_rad_s"};
  RunRecord rec;
  rec.run = r.sample.run;
  rec.row = join_csv(run_cells(c, r)) + "\n";
  const auto samples = static_cast<std::size_t>(c.envelope_samples());
  append_envelope(rec.envelope, r.sample.run, "reference", r.reference_envelope, samples, kRefs3);
  for (std::size_t v = 0; v < r.variants.size(); ++v) {
    append_envelope(rec.envelope, r.sample.run, c.variants[v].name, r.variants[v].envelope, samples, kStates3);
  }
  return rec;
}

RunsTable runs_table(const Campaign& c, const std::vector<RunResult>& results) {
  RunsTable t;
  t.header = runs_header(c);
  for (const RunResult& r : results) t.rows.push_back(run_cells(c, r));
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
                         const std::function<RunRecord(std::int64_t run)>& record) {
  const fs::path d(dir);
  OutFile runs(d / "runs.csv"), envelope(d / "envelope.csv");
  runs.put(join_csv(runs_header(c)) + "\n");
  envelope.put(envelope_header(c) + "\n");
  for (std::int64_t run = info.first; run < info.last; ++run) {
    const RunRecord r = record(run);
    if (r.run != run) throw std::logic_error("write_shard_outputs: record of run " + std::to_string(r.run));
    runs.put(r.row);
    envelope.put(r.envelope);
  }
  runs.close();
  envelope.close();
  write_file(d / "shard.json", shard_json(info));
}

void write_shard_outputs(const std::string& dir, const Campaign& c, const ShardInfo& info,
                         const std::vector<RunResult>& results) {
  if (static_cast<std::int64_t>(results.size()) != info.last - info.first)
    throw std::invalid_argument("write_shard_outputs: not the shard's runs");
  write_shard_outputs(dir, c, info, [&](std::int64_t run) {
    return run_record(c, results[static_cast<std::size_t>(run - info.first)]);
  });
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
  for (const std::string& d : dirs) {
    // What is missing, said as such: the parse error of a file that is not there names neither.
    if (!fs::is_directory(d)) throw std::runtime_error("merge: " + d + ": no such directory (a shard's --out)");
    const fs::path file = fs::path(d) / "shard.json";
    if (!fs::exists(file)) {
      throw std::runtime_error("merge: " + file.string() + ": missing (" + d +
                               " is not the output of fcs-campaign --shard, or that run did not finish)");
    }
    shards.emplace_back(read_shard_json(file.string()), d);
  }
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
  for (const char* name :
       {"runs.csv", "envelope.csv", "shard.json", "summary.json", "worst", "plots", "runs.journal", "progress.json"}) {
    std::error_code ec;
    fs::remove_all(fs::path(dir) / name, ec);
    if (ec) throw std::runtime_error("cannot remove " + (fs::path(dir) / name).string() + ": " + ec.message());
  }
}

}  // namespace fcs::campaign
