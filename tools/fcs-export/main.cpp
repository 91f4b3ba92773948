// fcs-export: an MCAP recording of the FCS bus (fcs-record) -> CSV files.
//
//   fcs-export FILE.mcap --out DIR [--scenario FILE] [--topics LIST]
//
// DIR/<topic>.csv   one per recorded topic (fcs/aircraft_state -> aircraft_state.csv): a header
//                   row, then one row per message in file order. Column names carry the SI unit
//                   (rad, rad/s, rad/s^2, s; ns for the integer clocks; '-' quantities have none);
//                   every row starts with log_time_ns and publish_time_ns (ns since the Unix epoch:
//                   reception at the recorder, DDS source timestamp) and the publisher's sequence.
// DIR/trace.csv     the run as the plant writes it (step, t, x, r, v, u, gamma), one row per
//                   step that has all five loop samples, pairing samples by their step index. In
//                   lockstep this is the plant's trace.csv to the bit; in realtime the plant's rows
//                   take the latest samples at each tick, so they differ where samples arrive late.
// DIR/metrics.json  with --scenario (the aircraft's effectiveness and limits come from it): the
//                   metrics of SPEC §10 over trace.csv, the deadline misses from each service's
//                   last service_status, and the loop latency the recorder saw (aircraft_state ->
//                   surface_state of the same step, reception times).
// Damaged files (truncated, killed recorder, CRC mismatch) are exported up to the damage, and the
// damage is reported. Exit status: 0 exported; 3 exported, but the file is damaged (everything
// before the damage was exported); 1 cannot read the file at all (missing, not MCAP); 2 usage.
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
#include <string>
#include <vector>

#include "fcs/config/loader.hpp"
#include "fcs/idl/fcs.h"
#include "fcs/io/metrics_json.hpp"
#include "fcs/io/trace_csv.hpp"
#include "fcs/mcap/reader.hpp"
#include "fcs/metrics.hpp"
#include "fcs/recording/raw_type.hpp"
#include "fcs/recording/topics.hpp"
#include "fcs/service/translate.hpp"
#include "fcs/trace.hpp"

namespace {

namespace msg = fcs::msg;
using fcs::recording::TopicInfo;

const std::array<const char*, 5> kSurfaces = {"left_elevon", "right_elevon", "pitch_flap", "left_amt", "right_amt"};
const std::array<const char*, 5> kStateCols = {"alpha_rad", "beta_rad", "p_rad_s", "q_rad_s", "r_rad_s"};
const std::array<const char*, 3> kRefCols = {"alpha_ref_rad", "beta_ref_rad", "p_ref_rad_s"};
const std::array<const char*, 3> kAxes = {"roll", "pitch", "yaw"};

// CSV row builder: shortest round-trip numbers, quoted strings where needed.
class Row {
 public:
  void clear() { s_.clear(); }
  const std::string& str() const { return s_; }
  Row& num(double v) {
    sep();
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    s_.append(buf, r.ptr);
    return *this;
  }
  Row& num(std::int64_t v) {
    sep();
    s_ += std::to_string(v);
    return *this;
  }
  Row& num(std::uint64_t v) {
    sep();
    s_ += std::to_string(v);
    return *this;
  }
  Row& flag(bool v) {
    sep();
    s_ += v ? '1' : '0';
    return *this;
  }
  template <std::size_t N>
  Row& nums(const std::array<double, N>& a) {
    for (double v : a) num(v);
    return *this;
  }
  template <std::size_t N>
  Row& flags(const std::array<bool, N>& a) {
    for (bool v : a) flag(v);
    return *this;
  }
  Row& text(const std::string& v) {
    sep();
    if (v.find_first_of(",\"\n\r") == std::string::npos) {
      s_ += v;
      return *this;
    }
    s_ += '"';
    for (char c : v) {
      if (c == '"') s_ += '"';
      s_ += c;
    }
    s_ += '"';
    return *this;
  }

 private:
  void sep() {
    if (!s_.empty()) s_ += ',';
  }
  std::string s_;
};

std::string join(const std::vector<std::string>& cols) {
  std::string s;
  for (const auto& c : cols) s += (s.empty() ? "" : ",") + c;
  return s;
}

template <std::size_t N>
void add_cols(std::vector<std::string>& cols, const std::string& prefix, const std::array<const char*, N>& names,
              const std::string& suffix) {
  for (const char* n : names) cols.push_back(prefix + n + suffix);
}

const char* fault_name(msg::FaultType t) {
  switch (t) {
    case msg::FAULT_NONE: return "none";
    case msg::FAULT_STUCK: return "stuck";
    case msg::FAULT_HARDOVER: return "hardover";
    case msg::FAULT_FLOAT: return "float";
    case msg::FAULT_LOSS_OF_EFFECTIVENESS: return "loss_of_effectiveness";
    case msg::FAULT_BIAS: return "bias";
    case msg::FAULT_RATE_DEGRADATION: return "rate_degradation";
    case msg::FAULT_DEADZONE_GROWTH: return "deadzone_growth";
    case msg::FAULT_BACKLASH_GROWTH: return "backlash_growth";
    case msg::FAULT_OSCILLATION: return "oscillation";
  }
  return "unknown";
}

const char* service_state_name(msg::ServiceState s) {
  switch (s) {
    case msg::SERVICE_STARTING: return "starting";
    case msg::SERVICE_READY: return "ready";
    case msg::SERVICE_RUNNING: return "running";
    case msg::SERVICE_FAILSAFE: return "failsafe";
    case msg::SERVICE_FINISHED: return "finished";
    case msg::SERVICE_FAILED: return "failed";
    case msg::SERVICE_STOPPED: return "stopped";
  }
  return "unknown";
}

// The column names of each topic's CSV (after log_time_ns, publish_time_ns, sequence).
std::vector<std::string> columns(const std::string& type) {
  std::vector<std::string> c;
  if (type == "fcs::msg::AircraftState") {
    c = {"step", "sim_time_s"};
    add_cols(c, "", kStateCols, "");
    c.push_back("plant_publish_time_ns");
  } else if (type == "fcs::msg::Reference") {
    c = {"step", "sim_time_s"};
    add_cols(c, "", kRefCols, "");
  } else if (type == "fcs::msg::VirtualCommand") {
    c = {"step", "sim_time_s"};
    for (const char* term : {"v", "v_linear", "v_nn", "v_robust", "eta"}) add_cols(c, std::string(term) + "_", kAxes, "_rad_s2");
    add_cols(c, "reference_state_", kStateCols, "");
    c.push_back("weight_norm");
  } else if (type == "fcs::msg::SurfaceCommand") {
    c = {"step", "sim_time_s"};
    add_cols(c, "u_", kSurfaces, "_rad");
    c.push_back("allocation_error_rad_s2");
    add_cols(c, "saturated_", kSurfaces, "");
  } else if (type == "fcs::msg::SurfaceState") {
    c = {"step", "sim_time_s"};
    add_cols(c, "gamma_", kSurfaces, "_rad");
    c.push_back("failsafe");
  } else if (type == "fcs::msg::SurfaceHealth") {
    c = {"surface", "step", "sim_time_s", "active_fault", "fault_command_id", "effectiveness", "position_fixed",
         "fixed_position_rad", "failsafe", "failsafe_position_rad", "position_rad", "detail"};
  } else if (type == "fcs::msg::FaultCommand") {
    c = {"surface", "command_id", "type", "activation_time_s", "duration_s", "stuck_at_given_angle", "stuck_angle_rad",
         "hardover_direction", "factor", "bias_rad", "growth_rad",
         "oscillation_mode", "oscillation_amplitude_rad", "oscillation_frequency_hz"};
  } else if (type == "fcs::msg::ServiceStatus") {
    c = {"service", "state", "mode", "deadline_misses_requested", "deadline_misses_offered", "rejected_non_finite",
         "rejected_out_of_range", "rejected_stale", "rejected_duplicate", "rejected_out_of_sequence",
         "loop_steps_processed", "loop_last_step", "loop_last_sim_time_s", "loop_processing_time_mean_s",
         "loop_processing_time_max_s", "detail"};
  }
  return c;
}

// One loop step as the samples arrive; a TraceRow once all five are in.
struct PartialStep {
  fcs::TraceRow row;
  unsigned have = 0;  // bits: 1 x, 2 r, 4 v, 8 u, 16 gamma
  std::uint64_t state_log_time = 0;
  std::uint64_t gamma_log_time = 0;
};
constexpr unsigned kAllParts = 31;

class Exporter {
 public:
  Exporter(const std::string& out_dir, std::optional<fcs::Scenario> scenario)
      : out_dir_(out_dir), scenario_(std::move(scenario)) {
    for (const auto& t : fcs::recording::topics()) generated_[t.type_name] = t.make_type();
    if (scenario_)
      metrics_ = std::make_unique<fcs::MetricsAccumulator>(scenario_->aircraft.effectiveness(), scenario_->aircraft.limits);
  }

  ~Exporter() {
    for (auto& [id, f] : files_)
      if (f.file != nullptr) std::fclose(f.file);
  }

  void on_message(const fcs::mcap::Message& m) {
    auto it = files_.find(m.channel->id);
    if (it == files_.end()) it = open_topic(*m.channel, m.schema);
    TopicFile& tf = it->second;
    if (tf.file == nullptr) return;  // not an FCS type: counted, not exported
    row_.clear();
    row_.num(m.log_time).num(m.publish_time).num(static_cast<std::uint64_t>(m.sequence));
    if (!decode_row(tf, m)) {
      ++tf.undecodable;
      return;
    }
    row_str_ = row_.str();
    row_str_ += '\n';
    std::fwrite(row_str_.data(), 1, row_str_.size(), tf.file);
    ++tf.rows;
  }

  // Closes the topic files (a header-only one for each channel without messages), writes the last
  // trace rows and metrics.json.
  void finish(const std::map<std::uint16_t, fcs::mcap::Channel>& channels,
              const std::map<std::uint16_t, fcs::mcap::Schema>& schemas, const std::vector<std::string>& only) {
    for (const auto& [id, ch] : channels) {
      if (files_.count(id) > 0) continue;
      if (!only.empty() && std::find(only.begin(), only.end(), ch.topic) == only.end()) continue;
      const auto s = schemas.find(ch.schema_id);
      open_topic(ch, s == schemas.end() ? nullptr : &s->second);
    }
    for (auto& [id, f] : files_) {
      if (f.file == nullptr) continue;
      if (std::fclose(f.file) != 0) throw std::runtime_error(f.path + ": write failed");
      f.file = nullptr;
    }
    emit_complete_steps(true);
    if (trace_) trace_->close();
    if (metrics_ && trace_rows_ > 0) write_metrics();
  }

  void report(std::ostream& os) const {
    for (const auto& [id, f] : files_) {
      os << "  " << f.topic << ": " << f.rows << " rows";
      if (!f.path.empty()) os << " -> " << f.path;
      else os << " (not an FCS topic type: skipped)";
      if (f.undecodable > 0) os << ", " << f.undecodable << " messages did not decode";
      os << "\n";
    }
    if (trace_rows_ > 0) os << "  trace: " << trace_rows_ << " steps -> " << out_dir_ << "/trace.csv";
    else os << "  trace: no complete loop step (needs aircraft_state, reference, virtual_command, surface_command, surface_state)";
    if (incomplete_steps_ > 0) os << "; " << incomplete_steps_ << " steps lacked a loop sample and were left out";
    os << "\n";
    if (metrics_ && trace_rows_ > 0) os << "  metrics -> " << out_dir_ << "/metrics.json\n";
    else if (!metrics_) os << "  metrics: not written (they need the aircraft of the run: --scenario FILE)\n";
  }

 private:
  struct TopicFile {
    std::string topic;
    std::string type;
    std::string path;
    std::FILE* file = nullptr;
    std::uint64_t rows = 0;
    std::uint64_t undecodable = 0;
  };

  std::map<std::uint16_t, TopicFile>::iterator open_topic(const fcs::mcap::Channel& ch, const fcs::mcap::Schema* schema) {
    TopicFile tf;
    tf.topic = ch.topic;
    const TopicInfo* info = fcs::recording::find_topic(ch.topic);
    tf.type = schema != nullptr ? schema->name : (info != nullptr ? info->type_name : "");
    if (generated_.count(tf.type) > 0 && ch.message_encoding == "cdr") {
      std::string base = ch.topic;
      if (base.rfind("fcs/", 0) == 0) base = base.substr(4);
      std::replace(base.begin(), base.end(), '/', '_');
      tf.path = out_dir_ + "/" + base + ".csv";
      tf.file = std::fopen(tf.path.c_str(), "w");
      if (tf.file == nullptr) throw std::runtime_error(tf.path + ": cannot create");
      std::vector<std::string> cols = {"log_time_ns", "publish_time_ns", "sequence"};
      for (auto& c : columns(tf.type)) cols.push_back(c);
      const std::string header = join(cols) + "\n";
      std::fwrite(header.data(), 1, header.size(), tf.file);
    }
    return files_.emplace(ch.id, std::move(tf)).first;
  }

  template <class T>
  bool decode_as(const fcs::mcap::Message& m, const std::string& type, T& sample) {
    return fcs::recording::decode(*generated_.at(type), m.data, m.size, &sample);
  }

  PartialStep& step_of(std::int64_t k) {
    auto& p = pending_[k];
    p.row.step = k;
    return p;
  }

  bool decode_row(TopicFile& tf, const fcs::mcap::Message& m) {
    const std::string& type = tf.type;
    if (type == "fcs::msg::AircraftState") {
      if (!decode_as(m, type, state_)) return false;
      row_.num(static_cast<std::int64_t>(state_.step())).num(state_.sim_time_s()).nums(state_.x())
          .num(static_cast<std::int64_t>(state_.publish_time_ns()));
      auto& p = step_of(state_.step());
      p.row.t_s = state_.sim_time_s();
      p.row.x = fcs::service::state_of(state_);
      p.have |= 1;
      p.state_log_time = m.log_time;
      loop_sample(state_.step());
    } else if (type == "fcs::msg::Reference") {
      if (!decode_as(m, type, reference_)) return false;
      row_.num(static_cast<std::int64_t>(reference_.step())).num(reference_.sim_time_s()).nums(reference_.r());
      auto& p = step_of(reference_.step());
      p.row.r = fcs::service::reference_of(reference_);
      p.have |= 2;
      loop_sample(reference_.step());
    } else if (type == "fcs::msg::VirtualCommand") {
      if (!decode_as(m, type, virtual_)) return false;
      row_.num(static_cast<std::int64_t>(virtual_.step())).num(virtual_.sim_time_s()).nums(virtual_.v())
          .nums(virtual_.v_linear()).nums(virtual_.v_nn()).nums(virtual_.v_robust()).nums(virtual_.eta())
          .nums(virtual_.reference_state()).num(virtual_.weight_norm());
      auto& p = step_of(virtual_.step());
      p.row.v = fcs::service::virtual_command_of(virtual_);
      p.have |= 4;
      loop_sample(virtual_.step());
    } else if (type == "fcs::msg::SurfaceCommand") {
      if (!decode_as(m, type, command_)) return false;
      row_.num(static_cast<std::int64_t>(command_.step())).num(command_.sim_time_s()).nums(command_.u())
          .num(command_.allocation_error()).flags(command_.saturated());
      auto& p = step_of(command_.step());
      p.row.u = fcs::service::surface_command_of(command_);
      p.have |= 8;
      loop_sample(command_.step());
    } else if (type == "fcs::msg::SurfaceState") {
      if (!decode_as(m, type, surface_)) return false;
      row_.num(static_cast<std::int64_t>(surface_.step())).num(surface_.sim_time_s()).nums(surface_.gamma())
          .flag(surface_.failsafe());
      auto& p = step_of(surface_.step());
      p.row.gamma = fcs::service::surface_state_of(surface_);
      p.have |= 16;
      p.gamma_log_time = m.log_time;
      loop_sample(surface_.step());
    } else if (type == "fcs::msg::SurfaceHealth") {
      if (!decode_as(m, type, health_)) return false;
      row_.text(health_.surface().to_string()).num(static_cast<std::int64_t>(health_.step())).num(health_.sim_time_s())
          .text(fault_name(health_.active_fault())).num(static_cast<std::uint64_t>(health_.fault_command_id()))
          .num(health_.effectiveness()).flag(health_.position_fixed()).num(health_.fixed_position_rad())
          .flag(health_.failsafe()).num(health_.failsafe_position_rad()).num(health_.position_rad())
          .text(health_.detail().to_string());
    } else if (type == "fcs::msg::FaultCommand") {
      if (!decode_as(m, type, fault_)) return false;
      row_.text(fault_.surface().to_string()).num(static_cast<std::uint64_t>(fault_.command_id()))
          .text(fault_name(fault_.type())).num(fault_.activation_time_s()).num(fault_.duration_s())
          .flag(fault_.stuck_at_given_angle()).num(fault_.stuck_angle_rad())
          .text(fault_.hardover_direction() == msg::HARDOVER_LATCHED ? "latched"
                : fault_.hardover_direction() == msg::HARDOVER_UPPER ? "upper"
                                                                     : "lower")
          .num(fault_.factor()).num(fault_.bias_rad()).num(fault_.growth_rad())
          .text(fault_.oscillation_mode() == msg::OSCILLATION_LIQUID ? "liquid" : "solid")
          .num(fault_.oscillation_amplitude_rad()).num(fault_.oscillation_frequency_hz());
    } else if (type == "fcs::msg::ServiceStatus") {
      if (!decode_as(m, type, status_)) return false;
      const auto& l = status_.loop();
      row_.text(status_.service().to_string()).text(service_state_name(status_.state())).text(status_.mode().to_string())
          .num(static_cast<std::uint64_t>(status_.deadline_misses_requested()))
          .num(static_cast<std::uint64_t>(status_.deadline_misses_offered()))
          .num(static_cast<std::uint64_t>(status_.rejected_non_finite()))
          .num(static_cast<std::uint64_t>(status_.rejected_out_of_range()))
          .num(static_cast<std::uint64_t>(status_.rejected_stale()))
          .num(static_cast<std::uint64_t>(status_.rejected_duplicate()))
          .num(static_cast<std::uint64_t>(status_.rejected_out_of_sequence()))
          .num(static_cast<std::uint64_t>(l.steps_processed())).num(static_cast<std::int64_t>(l.last_step()))
          .num(l.last_sim_time_s()).num(l.processing_time_mean_us() * 1e-6).num(l.processing_time_max_us() * 1e-6)
          .text(status_.detail().to_string());
      last_status_[status_.service().to_string()] = status_;
    } else {
      return false;
    }
    return true;
  }

  // A loop sample of step k arrived: emit the steps that are complete, in order. A step still
  // incomplete when samples 1000 steps later arrive is given up (a sample was not recorded).
  void loop_sample(std::int64_t k) {
    newest_step_ = std::max(newest_step_, k);
    emit_complete_steps(false);
  }

  void emit_complete_steps(bool at_end) {
    while (!pending_.empty()) {
      auto it = pending_.begin();
      if (it->second.have == kAllParts) {
        write_trace_row(it->second);
      } else if (at_end || newest_step_ - it->first > 1000) {
        ++incomplete_steps_;
      } else {
        break;
      }
      pending_.erase(it);
    }
  }

  void write_trace_row(const PartialStep& p) {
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
    for (const auto& [name, st] : last_status_)
      misses += static_cast<std::int64_t>(st.deadline_misses_requested() + st.deadline_misses_offered());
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
  std::map<std::string, std::unique_ptr<eprosima::fastdds::dds::TopicDataType>> generated_;
  std::map<std::uint16_t, TopicFile> files_;
  Row row_;
  std::string row_str_;
  msg::AircraftState state_;
  msg::Reference reference_;
  msg::VirtualCommand virtual_;
  msg::SurfaceCommand command_;
  msg::SurfaceState surface_;
  msg::SurfaceHealth health_;
  msg::FaultCommand fault_;
  msg::ServiceStatus status_;
  std::map<std::string, msg::ServiceStatus> last_status_;
  std::map<std::int64_t, PartialStep> pending_;
  std::int64_t newest_step_ = 0;
  std::uint64_t trace_rows_ = 0;
  std::uint64_t incomplete_steps_ = 0;
  std::unique_ptr<fcs::io::TraceCsvWriter> trace_;
  std::unique_ptr<fcs::MetricsAccumulator> metrics_;
  std::vector<double> latency_us_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fcs-export: an FCS MCAP recording -> one CSV per topic, trace.csv and metrics.json"};
  std::string input;
  std::string out_dir;
  std::string scenario_path;
  std::string topic_list;
  app.add_option("FILE", input, "MCAP file (fcs-record)")->required();
  app.add_option("--out", out_dir, "output directory (created)")->required();
  app.add_option("--scenario", scenario_path, "the run's scenario: its aircraft makes metrics.json possible")
      ->check(CLI::ExistingFile);
  app.add_option("--topics", topic_list, "comma-separated topics to export (default: all)");
  CLI11_PARSE(app, argc, argv);

  std::optional<fcs::Scenario> scenario;
  fcs::mcap::ReadOptions options;
  try {
    if (!scenario_path.empty()) scenario = fcs::config::load_scenario(scenario_path);
    if (!topic_list.empty())
      for (const TopicInfo* t : fcs::recording::parse_topic_list(topic_list)) options.topics.push_back(t->name);
  } catch (const std::exception& e) {
    std::cerr << "fcs-export: " << e.what() << "\n";
    return 2;
  }
  try {
    fcs::mcap::Reader reader(input);
    std::filesystem::create_directories(out_dir);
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
    return 0;
  } catch (const fcs::mcap::ReadError& e) {
    std::cerr << "fcs-export: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "fcs-export: " << e.what() << "\n";
    return 1;
  }
}
