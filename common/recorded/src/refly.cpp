#include "fcs/recorded/refly.hpp"

#include "fcs/config/loader.hpp"
#include "fcs/config/node_settings.hpp"
#include "fcs/config/parameters.hpp"
#include "fcs/config/services.hpp"
#include "fcs/io/json.hpp"
#include "fcs/io/metrics_json.hpp"
#include "fcs/io/trace_csv.hpp"
#include "fcs/loop/fly.hpp"
#include "fcs/recording/manifest.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#ifndef FCS_PLOT_SCRIPT
#define FCS_PLOT_SCRIPT ""
#endif

namespace fcs::recorded {

namespace {

namespace fs = std::filesystem;

std::string number_text(double v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

void copy_into(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::create_directories(to.parent_path(), ec);
  fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
  if (ec) throw std::runtime_error("cannot copy " + from.string() + " to " + to.string() + ": " + ec.message());
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream f(file, std::ios::binary | std::ios::trunc);
  f << text;
  if (!f.flush()) throw std::runtime_error("cannot write " + file.string());
}

// The QoS file a services config names, relative to it (copied with it when inside its directory).
std::optional<fs::path> qos_file_of(const fs::path& services) {
  try {
    const YAML::Node n = YAML::LoadFile(services.string())["qos_profiles_file"];
    if (!n.IsScalar()) return std::nullopt;
    const fs::path rel(n.Scalar());
    if (rel.is_absolute() || rel.lexically_normal().string().rfind("..", 0) == 0) return std::nullopt;
    return rel;
  } catch (const YAML::Exception&) {
    return std::nullopt;  // the loader names what is wrong with it when the re-flight loads it
  }
}

}  // namespace

RunSource scenario_of(const std::string& recording, const std::optional<std::string>& scenario_override,
                      const std::string& dir) {
  const fs::path to = fs::path(dir) / "run-config";
  std::optional<recording::RunManifest> manifest;
  std::string unusable;
  try {
    manifest = recording::read_manifest(recording);
  } catch (const recording::ManifestError& e) {
    unusable = e.what();
  } catch (const mcap::ReadError& e) {
    throw std::runtime_error(e.what());
  }
  if (!scenario_override) {
    if (!manifest) {
      throw ReflyUsage(recording + ": " +
                       (unusable.empty() ? std::string("the recording holds no run manifest")
                                         : "its run manifest is unusable (" + unusable + ")") +
                       ": give the run's scenario with --scenario FILE");
    }
    RunSource s;
    s.scenario_file = recording::materialize(*manifest, to.string());
    s.services_config = manifest->services_config_path.empty() ? config::default_services_config_path(s.scenario_file)
                                                               : (to / manifest->services_config_path).string();
    s.config_root = to.string();
    s.origin = "the recording's run manifest (" + manifest->scenario_path + ", run " +
               (manifest->run_id.empty() ? "unnamed" : manifest->run_id) + ", code version " + manifest->code_version +
               ")";
    s.mode = manifest->mode;
    return s;
  }
  const fs::path scenario(*scenario_override);
  std::error_code ec;
  if (!fs::is_regular_file(scenario, ec)) throw ReflyUsage("--scenario " + scenario.string() + ": no such file");
  const fs::path root = fs::absolute(scenario).parent_path().parent_path();
  for (const char* kind : {"aircraft", "actuators", "allocators", "controllers", "fdir"})
    if (fs::is_directory(root / kind, ec)) copy_into(root / kind, to / kind);
  const fs::path services = root / "services.yaml";
  if (fs::is_regular_file(services, ec)) {
    copy_into(services, to / "services.yaml");
    if (const auto qos = qos_file_of(services); qos && fs::exists(root / *qos, ec)) copy_into(root / *qos, to / *qos);
  }
  RunSource s;
  s.scenario_file = (to / "scenarios" / scenario.filename()).string();
  copy_into(scenario, s.scenario_file);
  s.services_config = config::default_services_config_path(s.scenario_file);
  s.config_root = to.string();
  s.origin = "--scenario " + scenario.string();
  if (manifest) {
    s.mode = manifest->mode;
    s.note = "--scenario " + scenario.string() + " is flown instead of the recording's own scenario (" +
             manifest->scenario_path + ", in its run manifest)";
  }
  return s;
}

TunableValue checked_setting(const std::string& key, const std::string& text) {
  TunableValue v;
  try {
    v = config::tunable_value_of_text(key, text);
  } catch (const config::ConfigError& e) {
    throw ReflyUsage("--set " + key + "=" + text + ": " + e.what());
  }
  if (std::string why = config::check_tunable(key, v); !why.empty())
    throw ReflyUsage("--set " + key + "=" + text + ": " + why);
  return v;
}

namespace {

YAML::Node flow_map(const std::vector<std::pair<std::string, YAML::Node>>& entries) {
  YAML::Node m(YAML::NodeType::Map);
  for (const auto& [k, v] : entries) m[k] = v;
  m.SetStyle(YAML::EmitterStyle::Flow);
  return m;
}

YAML::Node value_node(const TunableValue& v) {
  YAML::Node n = YAML::Load(v.text());
  if (n.IsSequence()) n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node change_node(std::int64_t step, const std::string& key, const TunableValue& v) {
  return flow_map({{"step", YAML::Node(std::to_string(step))}, {"key", YAML::Node(key)}, {"value", value_node(v)}});
}

void write_yaml(const fs::path& file, const YAML::Node& doc, const std::string& header) {
  YAML::Emitter out;
  out << doc;
  if (!out.good()) throw std::runtime_error("cannot write " + file.string() + ": " + out.GetLastError());
  write_text(file, header + out.c_str() + "\n");
}

}  // namespace

std::string write_reflight(const RunSource& source, const Reconstruction& rebuilt, const WhatIf& what_if,
                           std::vector<std::string>& notes) {
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(source.scenario_file);
  } catch (const YAML::Exception& e) {
    throw config::ConfigError(source.scenario_file + ": " + e.what());
  }
  if (!what_if.controller.empty()) doc["controller"] = what_if.controller;
  if (!what_if.allocator.empty()) doc["allocator"] = what_if.allocator;

  YAML::Node faults(YAML::NodeType::Sequence);
  if (doc["faults"] && doc["faults"].IsSequence())
    for (const YAML::Node& f : doc["faults"]) faults.push_back(f);
  for (const FaultEntry& e : rebuilt.faults) {
    std::vector<std::pair<std::string, YAML::Node>> entry;
    for (const auto& [k, v] : e.yaml) entry.emplace_back(k, YAML::Node(v));
    faults.push_back(flow_map(entry));
  }
  faults.SetStyle(faults.size() == 0 ? YAML::EmitterStyle::Flow : YAML::EmitterStyle::Block);
  doc["faults"] = faults;

  // The scenario's own changes and --set (at step 0) first, loaded as the loader checks them.
  YAML::Node own(YAML::NodeType::Sequence);
  const YAML::Node given = doc["parameter_changes"];
  std::vector<std::pair<std::int64_t, YAML::Node>> before_sets, after_sets;  // step 0 and the later ones
  if (given && given.IsSequence()) {
    for (const YAML::Node& c : given) {
      const bool at_zero = c.IsMap() && c["step"] && c["step"].IsScalar() && c["step"].Scalar() == "0";
      (at_zero ? before_sets : after_sets).emplace_back(at_zero ? 0 : -1, c);
    }
  }
  for (const auto& [step, c] : before_sets) own.push_back(c);
  for (const auto& [key, text] : what_if.sets) own.push_back(change_node(0, key, checked_setting(key, text)));
  for (const auto& [step, c] : after_sets) own.push_back(c);
  own.SetStyle(own.size() == 0 ? YAML::EmitterStyle::Flow : YAML::EmitterStyle::Block);
  doc["parameter_changes"] = own;

  const fs::path file =
      fs::path(source.scenario_file).replace_filename(fs::path(source.scenario_file).stem().string() + "-refly.yaml");
  std::string header =
      "# The re-flight of a recorded run (fcs-refly): its scenario, with the fault commands and the "
      "parameter changes\n# of the recording as entries of faults: and parameter_changes:";
  if (what_if.any()) header += ", and the what-if changes asked for";
  header += ".\n# Fly it again: fcs-sim --scenario <this file>\n";
  write_yaml(file, doc, header);
  Scenario tuned;
  try {
    tuned = config::load_scenario(file.string());
  } catch (const config::ConfigError& e) {
    if (what_if.any()) throw ReflyUsage(std::string("the what-if changes do not fit the run: ") + e.what());
    throw;
  }

  // The recorded changes merged in step order (after the scenario's own at the same step), each
  // checked against the run as the changes before it left it.
  std::vector<ParameterChange> loaded = tuned.parameter_changes;
  Scenario run = tuned;
  YAML::Node all(YAML::NodeType::Sequence);
  std::size_t next = 0;
  const auto take_loaded_up_to = [&](std::int64_t step) {
    while (next < loaded.size() && loaded[next].step <= step) {
      run.parameters->apply(run, loaded[next].key, loaded[next].value);
      all.push_back(own[next]);
      ++next;
    }
  };
  for (const ChangeEntry& e : rebuilt.changes) {
    take_loaded_up_to(e.change.step);
    if (std::string why = run.parameters->check(run, e.change.key, e.change.value); !why.empty()) {
      notes.push_back(fmt::format("parameter request {} ({} = {} from step {}): left out: {}", e.request_id,
                                  e.change.key, e.change.value.text(), e.change.step, why));
      continue;
    }
    run.parameters->apply(run, e.change.key, e.change.value);
    all.push_back(change_node(e.change.step, e.change.key, e.change.value));
  }
  take_loaded_up_to(std::numeric_limits<std::int64_t>::max());
  all.SetStyle(all.size() == 0 ? YAML::EmitterStyle::Flow : YAML::EmitterStyle::Block);
  doc["parameter_changes"] = all;
  write_yaml(file, doc, header);
  return file.string();
}

namespace {

// The numbers of a trace row in trace.csv's column order (after the step).
std::array<double, 22> row_values(const TraceRow& r) {
  std::array<double, 22> v{};
  std::size_t k = 0;
  v[k++] = r.t_s;
  for (int i = 0; i < kStates; ++i) v[k++] = r.x[i];
  for (int i = 0; i < kAxes; ++i) v[k++] = r.r[i];
  for (int i = 0; i < kAxes; ++i) v[k++] = r.v[i];
  for (int i = 0; i < kSurfaces; ++i) v[k++] = r.u[i];
  for (int i = 0; i < kSurfaces; ++i) v[k++] = r.gamma[i];
  return v;
}

std::vector<std::string> row_names() {
  std::vector<std::string> names;
  std::stringstream ss(io::trace_csv_header());
  std::string n;
  std::getline(ss, n, ',');  // step
  while (std::getline(ss, n, ',')) names.push_back(n);
  return names;
}

// Bit for bit (tells -0 from +0 and NaN payloads apart, as cmp of two trace files would).
bool same_bits(double a, double b) {
  std::uint64_t x = 0, y = 0;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

}  // namespace

Parting compare_traces(const std::vector<TraceRow>& recorded, const std::vector<TraceRow>& reflown, bool bitwise,
                       double angle_tolerance_deg, double rate_tolerance_deg_s) {
  Parting p;
  p.bitwise = bitwise;
  p.angle_tolerance_deg = angle_tolerance_deg;
  p.rate_tolerance_deg_s = rate_tolerance_deg_s;
  static const std::vector<std::string> names = row_names();
  // Tolerance per column: t, r and v are not compared with tolerances; angles and rates are.
  std::array<double, 22> tolerance{};
  tolerance.fill(-1.0);
  const double angle = angle_tolerance_deg * kRadPerDeg, rate = rate_tolerance_deg_s * kRadPerDeg;
  tolerance[1] = tolerance[2] = angle;                         // alpha, beta
  tolerance[3] = tolerance[4] = tolerance[5] = rate;           // p, q, r
  for (std::size_t k = 12; k < 22; ++k) tolerance[k] = angle;  // u, gamma
  std::size_t i = 0, j = 0;
  while (i < recorded.size() && j < reflown.size()) {
    if (recorded[i].step < reflown[j].step) {
      ++p.only_recorded;
      ++i;
      continue;
    }
    if (reflown[j].step < recorded[i].step) {
      ++p.only_reflown;
      ++j;
      continue;
    }
    ++p.compared_steps;
    if (!p.first_step) {
      const auto a = row_values(recorded[i]);
      const auto b = row_values(reflown[j]);
      for (std::size_t k = 0; k < a.size(); ++k) {
        const bool parts =
            bitwise ? !same_bits(a[k], b[k]) : tolerance[k] >= 0.0 && !(std::abs(a[k] - b[k]) <= tolerance[k]);
        if (parts) {
          p.first_step = recorded[i].step;
          p.first_what = names[k] + ": recorded " + number_text(a[k]) + ", re-flown " + number_text(b[k]);
          break;
        }
      }
    }
    ++i;
    ++j;
  }
  p.only_recorded += static_cast<std::int64_t>(recorded.size() - i);
  p.only_reflown += static_cast<std::int64_t>(reflown.size() - j);
  return p;
}

namespace {

// fcs-plot's overlay of the two flights (alpha, beta, p and the surfaces). What became of it, for
// the report.
std::string draw_plots(const ReflyOptions& o, const fs::path& out) {
  std::string tool = o.plot_tool;
  if (tool.empty() && std::getenv("FCS_PLOT") != nullptr) tool = std::getenv("FCS_PLOT");
  if (tool.empty()) tool = FCS_PLOT_SCRIPT;
  std::error_code ec;
  if (tool.empty() || !fs::exists(tool, ec))
    return "not drawn: fcs-plot not found (" + (tool.empty() ? std::string("no path") : tool) +
           "; set FCS_PLOT to tools/fcs-plot/fcs-plot)";
  const std::string log = (out / "plots.log").string();
  const std::string python = "/usr/bin/python3";  // Debian's, which has matplotlib and numpy
  const std::vector<std::string> args = {python,       tool,
                                         out.string(), (out / "recorded").string(),
                                         "--out",      (out / "plots").string(),
                                         "--label",    "re-flown",
                                         "--label",    "recorded",
                                         "--title",    "re-flight against the recording"};
  const pid_t pid = fork();
  if (pid < 0) return std::string("not drawn: fork failed: ") + std::strerror(errno);
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    std::vector<char*> argv;
    argv.reserve(args.size() + 1);
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(python.c_str(), argv.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "drawn by " + tool + " into plots/";
  std::ifstream f(log);
  std::string line, last;
  bool no_matplotlib = false;
  while (std::getline(f, line)) {
    if (!line.empty()) last = line;
    no_matplotlib = no_matplotlib || line.find("No module named") != std::string::npos;
  }
  if (no_matplotlib) return "not drawn: " + tool + " needs matplotlib and numpy (" + last + ")";
  return "not drawn: " + tool + " exited " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : 128) + " (" +
         last + "; plots.log)";
}

struct MetricRow {
  std::string name;
  double recorded, reflown;
};

std::vector<MetricRow> metric_rows(const RunMetrics& a, const RunMetrics& b) {
  std::vector<MetricRow> rows = {
      {"steps", static_cast<double>(a.steps), static_cast<double>(b.steps)},
      {"rms_alpha_deg", a.rms_alpha_deg, b.rms_alpha_deg},
      {"rms_beta_deg", a.rms_beta_deg, b.rms_beta_deg},
      {"rms_p_deg_s", a.rms_p_deg_s, b.rms_p_deg_s},
      {"max_abs_alpha_deg", a.max_abs_alpha_deg, b.max_abs_alpha_deg},
      {"max_abs_beta_deg", a.max_abs_beta_deg, b.max_abs_beta_deg},
      {"max_abs_p_deg_s", a.max_abs_p_deg_s, b.max_abs_p_deg_s},
  };
  for (std::size_t i = 0; i < kSurfaces; ++i)
    rows.push_back(
        {"total_variation_deg." + std::string(kSurfaceNames[i]), a.total_variation_deg[i], b.total_variation_deg[i]});
  for (std::size_t i = 0; i < kSurfaces; ++i)
    rows.push_back(
        {"saturation_fraction." + std::string(kSurfaceNames[i]), a.saturation_fraction[i], b.saturation_fraction[i]});
  rows.push_back({"allocation_error_rms", a.allocation_error_rms, b.allocation_error_rms});
  rows.push_back({"bounded", a.bounded ? 1.0 : 0.0, b.bounded ? 1.0 : 0.0});
  return rows;
}

std::string json_number(double v) { return std::isfinite(v) ? number_text(v) : "null"; }

std::string json_list(const std::vector<std::string>& items) {
  std::string s = "[";
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + io::json_string(items[i]);
  return s + "]";
}

std::string parting_sentence(const Parting& p, double step_s) {
  const std::string how = p.bitwise
                              ? "bit for bit (a lockstep recording)"
                              : fmt::format("within {} deg (alpha, beta, u, gamma) and {} deg/s (p, q, r)",
                                            number_text(p.angle_tolerance_deg), number_text(p.rate_tolerance_deg_s));
  if (!p.first_step) return fmt::format("The flights do not part: {} steps compared {}.", p.compared_steps, how);
  return fmt::format("The flights part at step {} (t = {} s): {}; compared {}.", *p.first_step,
                     number_text(step_time(*p.first_step, step_s)), p.first_what, how);
}

void write_comparison(const fs::path& out, const ReflyOptions& o, const ReflyResult& r, const Reconstruction& rebuilt,
                      const Scenario& s) {
  const std::vector<MetricRow> rows = metric_rows(r.recorded, r.reflown);
  // comparison.json
  std::string j = "{\n";
  j += "  \"recording\": " + io::json_string(o.recording) + ",\n";
  j += "  \"mode\": " + io::json_string(r.mode) + ",\n";
  j += "  \"scenario\": " + io::json_string(r.scenario_file) + ",\n";
  j += "  \"scenario_from\": " + io::json_string(r.origin) + ",\n";
  std::vector<std::string> sets;
  for (const auto& [k, v] : o.what_if.sets) sets.push_back(k + "=" + v);
  j += "  \"what_if\": {\"set\": " + json_list(sets) + ", \"controller\": " + io::json_string(o.what_if.controller) +
       ", \"allocator\": " + io::json_string(o.what_if.allocator) + "},\n";
  j += "  \"faults\": [";
  for (std::size_t i = 0; i < rebuilt.faults.size(); ++i) {
    const FaultEntry& f = rebuilt.faults[i];
    j += fmt::format("{}\n    {{\"command_id\": {}, \"surface\": {}, \"type\": {}, \"step\": {}, \"at_s\": {}}}",
                     i ? "," : "", f.command_id,
                     io::json_string(std::string(kSurfaceNames[static_cast<std::size_t>(f.surface)])),
                     io::json_string(fault_type_name(f.spec.type)), f.step, json_number(f.spec.activation_s));
  }
  j += rebuilt.faults.empty() ? "],\n" : "\n  ],\n";
  j += "  \"parameter_changes\": [";
  for (std::size_t i = 0; i < rebuilt.changes.size(); ++i) {
    const ChangeEntry& c = rebuilt.changes[i];
    j += fmt::format("{}\n    {{\"request_id\": {}, \"service\": {}, \"step\": {}, \"key\": {}, \"value\": {}}}",
                     i ? "," : "", c.request_id, io::json_string(c.service), c.change.step,
                     io::json_string(c.change.key), io::json_string(c.change.value.text()));
  }
  j += rebuilt.changes.empty() ? "],\n" : "\n  ],\n";
  j += "  \"metrics\": {\n";
  for (std::size_t i = 0; i < rows.size(); ++i)
    j += fmt::format("    {}: {{\"recorded\": {}, \"reflown\": {}}}{}\n", io::json_string(rows[i].name),
                     json_number(rows[i].recorded), json_number(rows[i].reflown), i + 1 < rows.size() ? "," : "");
  j += "  },\n";
  const Parting& p = r.parting;
  j += fmt::format(
      "  \"parting\": {{\"compared\": {}, \"angle_tolerance_deg\": {}, \"rate_tolerance_deg_s\": {}, "
      "\"compared_steps\": {}, \"only_recorded\": {}, \"only_reflown\": {}, \"first_step\": {}, \"first_t_s\": {}, "
      "\"first_difference\": {}}},\n",
      io::json_string(p.bitwise ? "bitwise" : "tolerance"), json_number(p.angle_tolerance_deg),
      json_number(p.rate_tolerance_deg_s), p.compared_steps, p.only_recorded, p.only_reflown,
      p.first_step ? std::to_string(*p.first_step) : "null",
      p.first_step ? json_number(step_time(*p.first_step, s.step_s)) : "null", io::json_string(p.first_what));
  j += "  \"plots\": " + io::json_string(r.plots) + ",\n";
  j += "  \"notes\": " + json_list(r.notes) + "\n}\n";
  write_text(out / "comparison.json", j);

  // comparison.md
  std::string m = "# Re-flight of " + o.recording + "\n\n";
  m += fmt::format("Recorded in {} mode; the run's scenario from {}; re-flown in process from `{}`",
                   r.mode.empty() ? "an unknown" : r.mode, r.origin, r.scenario_file);
  if (o.what_if.any()) {
    std::vector<std::string> w;
    w.reserve(sets.size() + 2);
    for (const std::string& x : sets) w.push_back("`--set " + x + "`");
    if (!o.what_if.controller.empty()) w.push_back("`--controller " + o.what_if.controller + "`");
    if (!o.what_if.allocator.empty()) w.push_back("`--allocator " + o.what_if.allocator + "`");
    std::string joined;
    for (std::size_t i = 0; i < w.size(); ++i) joined += (i ? ", " : "") + w[i];
    m += " with " + joined;
  } else {
    m += " as it was";
  }
  m += ".\n\n" + parting_sentence(p, s.step_s) + "\n";
  if (p.only_recorded > 0 || p.only_reflown > 0)
    m += fmt::format("\n{} recorded steps have no re-flown step, {} re-flown steps no complete recorded step.\n",
                     p.only_recorded, p.only_reflown);
  m += "\n| metric | recorded | re-flown | re-flown - recorded |\n|---|---:|---:|---:|\n";
  for (const MetricRow& row : rows)
    m += fmt::format("| {} | {} | {} | {} |\n", row.name, json_number(row.recorded), json_number(row.reflown),
                     json_number(row.reflown - row.recorded));
  m += "\nThe recording's events, as the re-flight's scenario entries:\n\n";
  if (rebuilt.faults.empty() && rebuilt.changes.empty())
    m += "- none (no fault command or parameter change took effect)\n";
  for (const FaultEntry& f : rebuilt.faults)
    m += fmt::format("- fault command {}: {} on {} from step {} (`at_s: {}`)\n", f.command_id,
                     fault_type_name(f.spec.type), kSurfaceNames[static_cast<std::size_t>(f.surface)], f.step,
                     number_text(f.spec.activation_s));
  for (const ChangeEntry& c : rebuilt.changes)
    m += fmt::format("- parameter request {}: {} = {} from step {} ({})\n", c.request_id, c.change.key,
                     c.change.value.text(), c.change.step, c.service);
  if (!r.notes.empty()) {
    m += "\nNotes:\n\n";
    for (const std::string& n : r.notes) m += "- " + n + "\n";
  }
  m += "\nFiles: `trace.csv` and `metrics.json` (the re-flight, as fcs-sim writes them), `recorded/trace.csv` and "
       "`recorded/metrics.json` (the recorded flight rebuilt from the recording), `comparison.json`; plots " +
       r.plots + ".\n";
  if (!p.bitwise || p.first_step) {
    m += "\n![alpha, beta and p](plots/states.png)\n\n![the surfaces](plots/surfaces.png)\n";
  }
  write_text(out / "comparison.md", m);
}

}  // namespace

ReflyResult refly(const ReflyOptions& o) {
  ReflyResult r;
  const fs::path out(o.out_dir);
  std::error_code ec;
  fs::create_directories(out / "recorded", ec);
  if (ec) throw std::runtime_error("cannot create " + (out / "recorded").string() + ": " + ec.message());

  const Recording rec = read_recording(o.recording);
  r.mode = rec.mode;
  r.damage = rec.damage;
  if (rec.trace.empty())
    throw std::runtime_error(o.recording +
                             ": no complete loop step recorded (needs aircraft_state, reference, "
                             "virtual_command, surface_command and surface_state of a step)");
  const RunSource source = scenario_of(o.recording, o.scenario, o.out_dir);
  if (r.mode.empty()) r.mode = source.mode;
  r.origin = source.origin;
  const Scenario recorded_scenario = config::load_scenario(source.scenario_file);
  const Reconstruction rebuilt = reconstruct(rec, recorded_scenario);
  r.notes = rebuilt.notes;
  if (!source.note.empty()) r.notes.insert(r.notes.begin(), source.note);
  if (!rec.damage.empty()) r.notes.push_back("the recording is damaged; it was read up to the damage: " + rec.damage);
  if (rec.incomplete_steps > 0)
    r.notes.push_back(std::to_string(rec.incomplete_steps) + " recorded steps lack a loop sample and are not compared");
  r.scenario_file = write_reflight(source, rebuilt, o.what_if, r.notes);

  const Scenario scenario = config::load_scenario(r.scenario_file);
  const node::NodeSettings settings = config::node_settings_for(r.scenario_file, source.services_config);
  const config::ServicesConfig services = config::load_services_config(source.services_config);

  std::vector<TraceRow> rows;
  rows.reserve(static_cast<std::size_t>(scenario.steps()));
  io::TraceCsvWriter trace((out / "trace.csv").string());
  const Flight flight = fly(scenario, settings, [&](const TraceRow& row, const ControllerDiagnostics&) {
    trace.write(row);
    rows.push_back(row);
  });
  trace.close();
  io::write_metrics_json((out / "metrics.json").string(), flight.metrics, scenario.name);
  r.reflown = flight.metrics;

  io::TraceCsvWriter recorded_trace((out / "recorded" / "trace.csv").string());
  MetricsAccumulator recorded_metrics(recorded_scenario.aircraft.effectiveness(), recorded_scenario.aircraft.limits);
  for (const TraceRow& row : rec.trace) {
    recorded_trace.write(row);
    recorded_metrics.add(row);
  }
  recorded_trace.close();
  r.recorded = recorded_metrics.result();
  io::write_metrics_json((out / "recorded" / "metrics.json").string(), r.recorded, recorded_scenario.name);

  r.parting = compare_traces(rec.trace, rows, r.mode == "lockstep", services.refly.part_angle_tolerance_deg,
                             services.refly.part_rate_tolerance_deg_s);
  if (r.mode.empty())
    r.notes.push_back(
        "neither the recording's service_status nor a run manifest gives its mode: compared with the "
        "tolerances");
  r.plots = o.plots ? draw_plots(o, out) : "not drawn (--no-plots)";
  write_comparison(out, o, r, rebuilt, scenario);
  return r;
}

}  // namespace fcs::recorded
