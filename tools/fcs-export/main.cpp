// fcs-export: an MCAP recording of the FCS bus (fcs-record) -> CSV files.
//
//   fcs-export FILE.mcap --out DIR [--scenario FILE] [--topics LIST]
//
// DIR/<topic>.csv   one per recorded topic (fcs/aircraft_state -> aircraft_state.csv): a header
//                   row, then one row per message in file order, decoded with the IDL recorded in
//                   the file (so older recordings export after idl/fcs.idl changes). Every row
//                   starts with log_time_ns and publish_time_ns (ns since the Unix epoch: reception
//                   at the recorder, DDS source timestamp) and the publisher's sequence; then one
//                   column per field, arrays expanded with the names of SPEC §2 (alpha_rad, p_rad_s,
//                   u_left_elevon_rad, v_roll_rad_s2 ...), nested structs joined with '_', fields
//                   in microseconds converted to seconds (_us -> _s), enums by name.
// DIR/trace.csv     the run as the plant writes it (step, t, x, r, v, u, gamma), one row per
//                   step that has all five loop samples, pairing samples by their step index. In
//                   lockstep this is the plant's trace.csv to the bit; in realtime the plant's rows
//                   take the latest samples at each tick, so they differ where samples arrive late.
// DIR/metrics.json  the metrics of SPEC §10 over trace.csv (the aircraft's effectiveness and limits
//                   come from the run's scenario), the deadline misses from each service's last
//                   service_status, and the loop latency the recorder saw (aircraft_state ->
//                   surface_state of the same step, reception times).
// The scenario: --scenario FILE, else the one in the recording's run manifest (fcs-record
// --scenario, deploy/launch.sh --record), materialized with the run's presets into a temporary
// directory that is removed once it is loaded. A recording with neither gets no metrics.json, and
// the report says what is missing.
// Damaged files (truncated, killed recorder, CRC mismatch) are exported up to the damage, and the
// damage is reported. Exit status: 0 exported; 3 exported, but the file is damaged (everything
// before the damage was exported, or its run manifest is unusable); 1 cannot read the file at all
// (missing, not MCAP); 2 usage, or a scenario (given, or the manifest's) that does not load.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "fcs/cli.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/idl_cdr.hpp"
#include "fcs/io/metrics_json.hpp"
#include "fcs/io/trace_csv.hpp"
#include "fcs/mcap/reader.hpp"
#include "fcs/metrics.hpp"
#include "fcs/recorded/trace.hpp"
#include "fcs/recording/manifest.hpp"
#include "fcs/trace.hpp"

namespace {

namespace fs = std::filesystem;

const std::array<const char*, 5> kSurfaces = {"left_elevon", "right_elevon", "pitch_flap", "left_amt", "right_amt"};
const std::array<const char*, 5> kStateCols = {"alpha_rad", "beta_rad", "p_rad_s", "q_rad_s", "r_rad_s"};
const std::array<const char*, 3> kRefCols = {"alpha_ref_rad", "beta_ref_rad", "p_ref_rad_s"};
const std::array<const char*, 3> kAxes = {"roll", "pitch", "yaw"};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// How a leaf becomes a column: its name and a scale (1e-6 for microsecond fields).
struct Column {
  std::string name;
  double scale = 1.0;
};

// "x[2]" -> alpha_rad's neighbours, "u[0]" -> u_left_elevon_rad, "loop.mean_us" -> loop_mean_s.
Column column_for(const std::string& path, std::size_t array_length) {
  std::string name = path;
  std::size_t index = 0;
  bool indexed = false;
  const auto lb = path.find('[');
  if (lb != std::string::npos && path.find('[', lb + 1) == std::string::npos) {
    index = std::stoul(path.substr(lb + 1));
    const std::string rest = path.substr(path.find(']') + 1);
    name = path.substr(0, lb) + rest;
    indexed = true;
  }
  std::replace(name.begin(), name.end(), '.', '_');
  std::replace(name.begin(), name.end(), '[', '_');
  name.erase(std::remove(name.begin(), name.end(), ']'), name.end());
  Column c;
  if (ends_with(name, "_us")) {
    name = name.substr(0, name.size() - 3) + "_s";
    c.scale = 1e-6;
  }
  if (name == "allocation_error") name += "_rad_s2";
  if (!indexed) {
    c.name = name;
    return c;
  }
  if (array_length == 5 && name == "x") {
    c.name = kStateCols[index];
  } else if (array_length == 5 && name == "reference_state") {
    c.name = name + "_" + kStateCols[index];
  } else if (array_length == 3 && name == "r") {
    c.name = kRefCols[index];
  } else if (array_length == 3) {
    const bool acceleration = name == "v" || name.rfind("v_", 0) == 0 || name == "eta";
    c.name = name + "_" + kAxes[index] + (acceleration ? "_rad_s2" : "");
  } else if (array_length == 5) {
    if (ends_with(name, "_rad"))
      c.name = name.substr(0, name.size() - 4) + "_" + kSurfaces[index] + "_rad";
    else if (name == "u" || name == "gamma")
      c.name = name + "_" + kSurfaces[index] + "_rad";
    else
      c.name = name + "_" + kSurfaces[index];
  } else {
    c.name = name + "_" + std::to_string(index);
  }
  return c;
}

// Enumerators as plain words: FAULT_STUCK -> stuck (the prefix all of them share is dropped).
std::string enum_word(const fcs::idl::Type& e, const std::string& enumerator) {
  std::size_t common = std::string::npos;
  for (const auto& x : e.enumerators) {
    const std::string& first = e.enumerators.front();
    std::size_t k = 0;
    while (k < first.size() && k < x.size() && first[k] == x[k]) ++k;
    common = std::min(common, k);
  }
  if (e.enumerators.size() < 2) common = 0;
  while (common > 0 && enumerator[common - 1] != '_') --common;
  std::string w = enumerator.substr(common);
  for (auto& ch : w) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return w;
}

// CSV row builder: shortest round-trip numbers, quoted strings where needed.
class Row {
 public:
  void clear() { s_.clear(); }
  const std::string& str() const { return s_; }
  void num(double v) {
    sep();
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    s_.append(buf, r.ptr);
  }
  void integer(std::int64_t v) {
    sep();
    s_ += std::to_string(v);
  }
  void unsigned_integer(std::uint64_t v) {
    sep();
    s_ += std::to_string(v);
  }
  void text(const std::string& v) {
    sep();
    if (v.find_first_of(",\"\n\r") == std::string::npos) {
      s_ += v;
      return;
    }
    s_ += '"';
    for (char c : v) {
      if (c == '"') s_ += '"';
      s_ += c;
    }
    s_ += '"';
  }
  void value(const fcs::idl::Value& v, const fcs::idl::Leaf& leaf, double scale) {
    using fcs::idl::Kind;
    switch (v.kind) {
      case Kind::Bool:
        integer(v.b ? 1 : 0);
        break;
      case Kind::Int16:
      case Kind::Int32:
      case Kind::Int64:
        integer(v.i);
        break;
      case Kind::Octet:
      case Kind::Char:
      case Kind::UInt16:
      case Kind::UInt32:
      case Kind::UInt64:
        unsigned_integer(v.u);
        break;
      case Kind::Float32:
      case Kind::Float64:
        num(scale == 1.0 ? v.f : v.f * scale);
        break;
      case Kind::String:
        text(v.s);
        break;
      case Kind::Enum:
        text(enum_word(*leaf.enum_type, v.s));
        break;
      case Kind::Struct:
        break;
    }
  }

 private:
  void sep() {
    if (!s_.empty()) s_ += ',';
  }
  std::string s_;
};

class Exporter {
 public:
  Exporter(std::string out_dir, std::optional<fcs::Scenario> scenario)
      : out_dir_(std::move(out_dir)),
        scenario_(std::move(scenario)),
        loop_([this](const fcs::recorded::LoopTrace::Step& s) { write_trace_row(s); }) {
    if (scenario_)
      metrics_ =
          std::make_unique<fcs::MetricsAccumulator>(scenario_->aircraft.effectiveness(), scenario_->aircraft.limits);
  }

  ~Exporter() {
    for (auto& [id, c] : channels_)
      if (c.file != nullptr) std::fclose(c.file);
  }

  void on_message(const fcs::mcap::Message& m) {
    auto it = channels_.find(m.channel->id);
    if (it == channels_.end()) it = open_channel(*m.channel, m.schema);
    ChannelExport& c = it->second;
    if (c.file == nullptr) return;
    if (!fcs::idl::decode(*c.root, m.data, m.size, values_) || values_.size() != c.leaves.size()) {
      ++c.undecodable;
      return;
    }
    row_.clear();
    row_.unsigned_integer(m.log_time);
    row_.unsigned_integer(m.publish_time);
    row_.unsigned_integer(m.sequence);
    for (std::size_t k = 0; k < values_.size(); ++k) row_.value(values_[k], c.leaves[k], c.columns[k].scale);
    line_ = row_.str();
    line_ += '\n';
    std::fwrite(line_.data(), 1, line_.size(), c.file);
    ++c.rows;
    if (c.loop) loop_.add(*c.loop, values_, m.log_time);
    if (c.is_status) remember_status(c);
  }

  // Closes the topic files (a header-only one for each channel without messages), writes the last
  // trace rows and metrics.json.
  void finish(const std::map<std::uint16_t, fcs::mcap::Channel>& channels,
              const std::map<std::uint16_t, fcs::mcap::Schema>& schemas, const std::vector<std::string>& only) {
    for (const auto& [id, ch] : channels) {
      if (channels_.count(id) > 0) continue;
      if (!only.empty() && std::find(only.begin(), only.end(), ch.topic) == only.end()) continue;
      const auto s = schemas.find(ch.schema_id);
      open_channel(ch, s == schemas.end() ? nullptr : &s->second);
    }
    for (auto& [id, c] : channels_) {
      if (c.file == nullptr) continue;
      const bool failed = std::fclose(c.file) != 0;
      c.file = nullptr;
      if (failed) throw std::runtime_error(c.path + ": write failed");
    }
    loop_.finish();
    if (trace_) trace_->close();
    if (metrics_ && trace_rows_ > 0) write_metrics();
  }

  void report(std::ostream& os) const {
    for (const auto& [id, c] : channels_) {
      os << "  " << c.topic << ": " << c.rows << " rows";
      if (!c.path.empty())
        os << " -> " << c.path;
      else
        os << " (not exported: " << c.why_not << ")";
      if (c.undecodable > 0) os << ", " << c.undecodable << " messages did not decode";
      os << "\n";
    }
    if (trace_rows_ > 0)
      os << "  trace: " << trace_rows_ << " steps -> " << out_dir_ << "/trace.csv";
    else
      os << "  trace: no complete loop step (needs aircraft_state, reference, virtual_command, surface_command, "
            "surface_state)";
    if (loop_.incomplete_steps() > 0)
      os << "; " << loop_.incomplete_steps() << " steps lacked a loop sample and were left out";
    os << "\n";
    if (metrics_ && trace_rows_ > 0)
      os << "  metrics -> " << out_dir_ << "/metrics.json\n";
    else if (!metrics_)
      os << "  metrics: not written (they need the run's aircraft: the recording holds no usable run manifest, "
            "give --scenario FILE)\n";
  }

 private:
  struct ChannelExport {
    std::string topic;
    std::string path;
    std::string why_not;
    std::FILE* file = nullptr;
    std::shared_ptr<fcs::idl::Schema> schema;
    const fcs::idl::Type* root = nullptr;
    std::vector<fcs::idl::Leaf> leaves;
    std::vector<Column> columns;
    std::optional<fcs::recorded::LoopSlots> loop;
    bool is_status = false;
    std::optional<std::size_t> service_leaf, misses_requested_leaf, misses_offered_leaf;
    std::uint64_t rows = 0;
    std::uint64_t undecodable = 0;
  };

  std::optional<std::size_t> leaf_index(const ChannelExport& c, const std::string& path) const {
    for (std::size_t k = 0; k < c.leaves.size(); ++k)
      if (c.leaves[k].path == path) return k;
    return std::nullopt;
  }

  std::map<std::uint16_t, ChannelExport>::iterator open_channel(const fcs::mcap::Channel& ch,
                                                                const fcs::mcap::Schema* schema) {
    ChannelExport c;
    c.topic = ch.topic;
    if (schema == nullptr || schema->encoding != "omgidl" || ch.message_encoding != "cdr") {
      c.why_not = "not an omgidl/cdr channel";
      return channels_.emplace(ch.id, std::move(c)).first;
    }
    try {
      auto& parsed = schemas_[schema->id];
      if (!parsed) parsed = std::make_shared<fcs::idl::Schema>(schema->data);
      c.schema = parsed;
    } catch (const fcs::idl::IdlError& e) {
      c.why_not = "its schema does not parse: " + std::string(e.what());
      return channels_.emplace(ch.id, std::move(c)).first;
    }
    c.root = c.schema->find(schema->name);
    if (c.root == nullptr || c.root->kind != fcs::idl::Kind::Struct) {
      c.why_not = "its schema does not define the struct " + schema->name;
      return channels_.emplace(ch.id, std::move(c)).first;
    }
    c.leaves = fcs::idl::flatten(*c.root);
    // Array lengths per member, for the column names.
    std::map<std::string, std::size_t> lengths;
    for (const auto& l : c.leaves) {
      const auto lb = l.path.find('[');
      if (lb != std::string::npos) ++lengths[l.path.substr(0, lb) + l.path.substr(l.path.find(']') + 1)];
    }
    std::vector<std::string> names = {"log_time_ns", "publish_time_ns", "sequence"};
    for (const auto& l : c.leaves) {
      const auto lb = l.path.find('[');
      const std::size_t n =
          lb == std::string::npos ? 0 : lengths[l.path.substr(0, lb) + l.path.substr(l.path.find(']') + 1)];
      Column col = column_for(l.path, n);
      if (std::find(names.begin(), names.end(), col.name) != names.end()) col.name = "sample_" + col.name;
      names.push_back(col.name);
      c.columns.push_back(std::move(col));
    }
    std::string base = ch.topic;
    if (base.rfind("fcs/", 0) == 0) base = base.substr(4);
    std::replace(base.begin(), base.end(), '/', '_');
    c.path = out_dir_ + "/" + base + ".csv";
    c.file = std::fopen(c.path.c_str(), "w");
    if (c.file == nullptr) throw std::runtime_error(c.path + ": cannot create");
    std::string header;
    for (const auto& n : names) header += (header.empty() ? "" : ",") + n;
    header += '\n';
    std::fwrite(header.data(), 1, header.size(), c.file);

    c.loop = fcs::recorded::loop_slots(ch.topic, c.leaves);
    if (ch.topic == "fcs/service_status") {
      c.is_status = true;
      c.service_leaf = leaf_index(c, "service");
      c.misses_requested_leaf = leaf_index(c, "deadline_misses_requested");
      c.misses_offered_leaf = leaf_index(c, "deadline_misses_offered");
    }
    return channels_.emplace(ch.id, std::move(c)).first;
  }

  void remember_status(const ChannelExport& c) {
    if (!c.service_leaf || !c.misses_requested_leaf || !c.misses_offered_leaf) return;
    last_misses_[values_[*c.service_leaf].s] = fcs::recorded::integer_of(values_[*c.misses_requested_leaf]) +
                                               fcs::recorded::integer_of(values_[*c.misses_offered_leaf]);
  }

  void write_trace_row(const fcs::recorded::LoopTrace::Step& p) {
    if (!trace_) trace_ = std::make_unique<fcs::io::TraceCsvWriter>(out_dir_ + "/trace.csv");
    trace_->write(p.row);
    if (metrics_) metrics_->add(p.row);
    if (p.gamma_log_time >= p.state_log_time)
      latency_us_.push_back(static_cast<double>(p.gamma_log_time - p.state_log_time) * 1e-3);
    ++trace_rows_;
  }

  void write_metrics() {
    fcs::RunMetrics m = metrics_->result();
    std::int64_t misses = 0;
    for (const auto& [name, n] : last_misses_) misses += n;
    m.deadline_misses = misses;
    std::map<std::string, double> extra;
    if (!latency_us_.empty()) {
      std::sort(latency_us_.begin(), latency_us_.end());
      const auto q = [&](double f) {
        return latency_us_[static_cast<std::size_t>(f * static_cast<double>(latency_us_.size() - 1) + 0.5)];
      };
      extra["recorded_loop_latency_us.p50"] = q(0.50);
      extra["recorded_loop_latency_us.p99"] = q(0.99);
      extra["recorded_loop_latency_us.max"] = latency_us_.back();
    }
    fcs::io::write_metrics_json(out_dir_ + "/metrics.json", m, scenario_->name, extra);
  }

  std::string out_dir_;
  std::optional<fcs::Scenario> scenario_;
  std::map<std::uint16_t, std::shared_ptr<fcs::idl::Schema>> schemas_;
  std::map<std::uint16_t, ChannelExport> channels_;
  std::vector<fcs::idl::Value> values_;
  Row row_;
  std::string line_;
  std::map<std::string, std::int64_t> last_misses_;
  fcs::recorded::LoopTrace loop_;
  std::uint64_t trace_rows_ = 0;
  std::unique_ptr<fcs::io::TraceCsvWriter> trace_;
  std::unique_ptr<fcs::MetricsAccumulator> metrics_;
  std::vector<double> latency_us_;
};

std::vector<std::string> split_topics(const std::string& list) {
  std::vector<std::string> out;
  std::string item;
  std::stringstream ss(list);
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t");
    if (b == std::string::npos) continue;
    item = item.substr(b, item.find_last_not_of(" \t") - b + 1);
    out.push_back(item.find('/') == std::string::npos ? "fcs/" + item : item);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fcs-export: an FCS MCAP recording -> one CSV per topic, trace.csv and metrics.json"};
  std::string input;
  std::string out_dir;
  std::string scenario_path;
  std::string topic_list;
  app.add_option("FILE", input, "MCAP file (fcs-record)")->required();
  app.add_option("--out", out_dir, "output directory (created)")->required();
  app.add_option("--scenario", scenario_path,
                 "the run's scenario, for metrics.json (default: the one in the recording's run manifest)")
      ->check(CLI::ExistingFile);
  app.add_option("--topics", topic_list, "comma-separated topics to export (default: all)");
  if (const auto code = fcs::tools::parse_command_line(app, argc, argv, "fcs-export")) return *code;

  std::optional<fcs::Scenario> scenario;
  fcs::mcap::ReadOptions options;
  std::string manifest_problem;  // a manifest that is there but unusable: the file is damaged
  try {
    if (!scenario_path.empty()) scenario = fcs::config::load_scenario(scenario_path);
    options.topics = split_topics(topic_list);
  } catch (const std::exception& e) {
    std::cerr << "fcs-export: " << e.what() << "\n";
    return 2;
  }
  if (!scenario) {
    std::optional<fcs::recording::RunManifest> manifest;
    try {
      manifest = fcs::recording::read_manifest(input);  // damage is reported by the export's own read
    } catch (const fcs::recording::ManifestError& e) {
      manifest_problem = e.what();
      std::cerr << "fcs-export: " << manifest_problem << "\n";
    } catch (const fcs::mcap::ReadError&) {
      // not MCAP at all: the export below says so
    }
    if (manifest) {
      try {
        const fcs::recording::TemporaryDirectory dir("fcs-export");
        scenario = fcs::config::load_scenario(fcs::recording::materialize(*manifest, dir.path()));
      } catch (const std::exception& e) {
        std::cerr << "fcs-export: the scenario " << manifest->scenario_path
                  << " of the recording's run manifest does not load: " << e.what() << " (give --scenario FILE)\n";
        return 2;
      }
      std::cerr << "fcs-export: scenario " << manifest->scenario_path << " from the recording's run manifest (run "
                << (manifest->run_id.empty() ? "unnamed" : manifest->run_id) << ", "
                << (manifest->mode.empty() ? "mode unknown" : manifest->mode) << ", code version "
                << manifest->code_version << ")\n";
    }
  }
  try {
    fcs::mcap::Reader reader(input);
    fs::create_directories(out_dir);
    Exporter exporter(out_dir, std::move(scenario));
    const fcs::mcap::ReadResult result =
        reader.read([&](const fcs::mcap::Message& m) { exporter.on_message(m); }, options);
    exporter.finish(reader.channels(), reader.schemas(), options.topics);
    std::cerr << "fcs-export: " << input << ": " << result.messages << " messages"
              << (result.indexed ? "" : " (no usable index: read sequentially)") << "\n";
    exporter.report(std::cerr);
    if (!result.ok()) {
      std::cerr << "fcs-export: the file is damaged; everything before the damage was exported:\n"
                << result.describe() << "\n";
      return 3;
    }
    if (!manifest_problem.empty()) {
      std::cerr << "fcs-export: the file's run manifest is unusable (above); the rest was exported\n";
      return 3;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "fcs-export: " << e.what() << "\n";
    return 1;
  }
}
