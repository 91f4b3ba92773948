#include "fcs/io/metrics_json.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace fcs::io {

namespace {
std::string num(double v) {
  if (!std::isfinite(v)) return "null";  // JSON has no NaN/Inf; a non-finite metric is reported as null
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// A tiny ordered tree of numbers for the `extra` fields.
struct Node {
  std::string key;
  bool leaf = false;
  double value = 0.0;
  std::vector<Node> children;
  Node& child(const std::string& k) {
    for (auto& c : children)
      if (c.key == k) return c;
    children.push_back(Node{k, false, 0.0, {}});
    return children.back();
  }
};

void emit(std::string& out, const Node& n, int indent) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  if (n.leaf) {
    out += num(n.value);
    return;
  }
  out += "{\n";
  for (std::size_t i = 0; i < n.children.size(); ++i) {
    out += pad + "  \"" + n.children[i].key + "\": ";
    emit(out, n.children[i], indent + 2);
    out += i + 1 < n.children.size() ? ",\n" : "\n";
  }
  out += pad + "}";
}

void per_surface(std::string& out, const char* key, const std::array<double, kSurfaces>& a, bool last = false) {
  out += std::string("  \"") + key + "\": {";
  for (int i = 0; i < kSurfaces; ++i) {
    out += std::string(i ? ", " : "") + "\"" + std::string(kSurfaceNames[static_cast<std::size_t>(i)]) +
           "\": " + num(a[static_cast<std::size_t>(i)]);
  }
  out += last ? "}\n" : "},\n";
}
std::string optional_int(const std::optional<std::int64_t>& v) { return v ? std::to_string(*v) : "null"; }

std::string detection_json(const FdirDetectionRecord& d) {
  return "{\"surface\": \"" + std::string(kSurfaceNames[static_cast<std::size_t>(d.surface)]) +
         "\", \"condition\": \"" + d.condition +
         "\", \"injected\": " + (d.injected_type ? "\"" + *d.injected_type + "\"" : std::string("null")) +
         ", \"injected_onset_step\": " + optional_int(d.onset_step) +
         ", \"detection_step\": " + std::to_string(d.detection_step) +
         ", \"latency_ms\": " + (d.latency_ms ? num(*d.latency_ms) : std::string("null")) + "}";
}

std::string fdir_json(const FdirMetrics& f) {
  const auto list = [](const std::vector<FdirDetectionRecord>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += std::string(i ? ",\n      " : "\n      ") + detection_json(v[i]);
    return s + (v.empty() ? "]" : "\n    ]");
  };
  std::string missed = "[";
  for (std::size_t i = 0; i < f.missed.size(); ++i) {
    const InjectedFault& m = f.missed[i];
    missed += std::string(i ? ", " : "") + "{\"surface\": \"" +
              std::string(kSurfaceNames[static_cast<std::size_t>(m.surface)]) + "\", \"injected\": \"" + m.type +
              "\", \"injected_onset_step\": " + std::to_string(m.onset_step) + "}";
  }
  return "{\n    \"detections\": " + list(f.detections) + ",\n    \"false_alarms\": " + list(f.false_alarms) +
         ",\n    \"missed\": " + missed + "]\n  }";
}
}  // namespace

std::string metrics_to_json(const RunMetrics& m, const std::string& scenario_name,
                            const std::map<std::string, double>& extra) {
  std::string out = "{\n";
  out += "  \"scenario\": \"" + scenario_name + "\",\n";
  out += "  \"steps\": " + std::to_string(m.steps) + ",\n";
  out += "  \"rms\": {\"alpha_deg\": " + num(m.rms_alpha_deg) + ", \"beta_deg\": " + num(m.rms_beta_deg) +
         ", \"p_deg_s\": " + num(m.rms_p_deg_s) + "},\n";
  out += "  \"max_abs\": {\"alpha_deg\": " + num(m.max_abs_alpha_deg) + ", \"beta_deg\": " + num(m.max_abs_beta_deg) +
         ", \"p_deg_s\": " + num(m.max_abs_p_deg_s) + "},\n";
  per_surface(out, "total_variation_deg", m.total_variation_deg);
  per_surface(out, "saturation_fraction", m.saturation_fraction);
  out += "  \"allocation_error_rms\": " + num(m.allocation_error_rms) + ",\n";
  out += "  \"deadline_misses\": " + std::to_string(m.deadline_misses) + ",\n";
  out += std::string("  \"bounded\": ") + (m.bounded ? "true" : "false");
  if (!extra.empty()) {
    Node root;
    for (const auto& [path, value] : extra) {
      Node* n = &root;
      std::size_t start = 0;
      while (true) {
        const std::size_t dot = path.find('.', start);
        n = &n->child(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
        if (dot == std::string::npos) break;
        start = dot + 1;
      }
      n->leaf = true;
      n->value = value;
    }
    for (const Node& c : root.children) {
      out += ",\n  \"" + c.key + "\": ";
      emit(out, c, 2);
    }
  }
  if (m.fdir) out += ",\n  \"fdir\": " + fdir_json(*m.fdir);
  out += "\n}\n";
  return out;
}

void write_metrics_json(const std::string& path, const RunMetrics& m, const std::string& scenario_name,
                        const std::map<std::string, double>& extra) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open " + path + " for writing: " + std::strerror(errno));
  f << metrics_to_json(m, scenario_name, extra);
  if (!f.flush()) throw std::runtime_error("write to " + path + " failed");
}

}  // namespace fcs::io
