// trace.csv and metrics.json writers (fcs_io).
#include "fcs/io/metrics_json.hpp"
#include "fcs/io/trace_csv.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fcs {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

std::string read_all(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The 22 numbers of a row in the order the issue gives: t, x, r, v, u, gamma.
std::vector<double> row_values(const TraceRow& row) {
  std::vector<double> v{row.t_s};
  for (int i = 0; i < kStates; ++i) v.push_back(row.x[i]);
  for (int i = 0; i < kAxes; ++i) v.push_back(row.r[i]);
  for (int i = 0; i < kAxes; ++i) v.push_back(row.v[i]);
  for (int i = 0; i < kSurfaces; ++i) v.push_back(row.u[i]);
  for (int i = 0; i < kSurfaces; ++i) v.push_back(row.gamma[i]);
  return v;
}

std::size_t index_of(const std::vector<std::string>& cols, const std::string& name) {
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i] == name) return i;
  return cols.size();
}

TEST(TraceCsv, HeaderNamesQuantitySurfaceAndUnit) {
  const std::string header = io::trace_csv_header();
  ASSERT_FALSE(header.empty());
  EXPECT_EQ(header.find('\n'), std::string::npos) << "header is one line, without the newline";
  const auto cols = split(header, ',');
  for (const auto& c : cols) {
    EXPECT_FALSE(c.empty());
    EXPECT_EQ(c.find(' '), std::string::npos) << "'" << c << "'";
  }
  // Unique names.
  for (std::size_t i = 0; i < cols.size(); ++i)
    for (std::size_t j = i + 1; j < cols.size(); ++j) EXPECT_NE(cols[i], cols[j]);
  // The names the issue gives, and the same pattern for every surface.
  for (const char* name : {"t_s", "alpha_rad", "u_left_elevon_rad", "gamma_right_amt_rad"})
    EXPECT_LT(index_of(cols, name), cols.size()) << name << " missing from: " << header;
  for (auto s : kSurfaceNames) {
    EXPECT_LT(index_of(cols, "u_" + std::string(s) + "_rad"), cols.size()) << s;
    EXPECT_LT(index_of(cols, "gamma_" + std::string(s) + "_rad"), cols.size()) << s;
  }
  EXPECT_LT(index_of(cols, "beta_rad"), cols.size());
  // t, x, r, v, u, gamma: 1 + 5 + 3 + 3 + 5 + 5 = 22 columns from t_s on, x right after t,
  // u and gamma in surface order.
  const std::size_t t = index_of(cols, "t_s");
  ASSERT_EQ(cols.size() - t, 22u) << header;
  EXPECT_EQ(cols[t + 1], "alpha_rad");
  EXPECT_EQ(cols[t + 2], "beta_rad");
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    EXPECT_EQ(cols[t + 12 + i], "u_" + std::string(kSurfaceNames[i]) + "_rad");
    EXPECT_EQ(cols[t + 17 + i], "gamma_" + std::string(kSurfaceNames[i]) + "_rad");
  }
  // The state rates and the references carry a unit too.
  for (std::size_t i = t + 1; i < t + 12; ++i) {
    EXPECT_TRUE(cols[i].find("_rad") != std::string::npos || cols[i].find("_s") != std::string::npos) << cols[i];
  }
}

TraceRow random_row(std::mt19937_64& rng, std::int64_t step) {
  std::uniform_real_distribution<double> mant(-1.0, 1.0);
  std::uniform_int_distribution<int> expo(-30, 30);
  auto val = [&] { return mant(rng) * std::pow(10.0, expo(rng)); };
  TraceRow r;
  r.step = step;
  r.t_s = step_time(step, 0.001);
  for (int i = 0; i < kStates; ++i) r.x[i] = val();
  for (int i = 0; i < kAxes; ++i) r.r[i] = val();
  for (int i = 0; i < kAxes; ++i) r.v[i] = val();
  for (int i = 0; i < kSurfaces; ++i) r.u[i] = val();
  for (int i = 0; i < kSurfaces; ++i) r.gamma[i] = val();
  return r;
}

void expect_round_trip(const TraceRow& row, const std::string& line, std::size_t t_col) {
  const auto fields = split(line, ',');
  ASSERT_EQ(fields.size(), t_col + 22) << line;
  if (t_col > 0) {
    // A leading step column, if present, is the step index.
    EXPECT_EQ(std::strtoll(fields[0].c_str(), nullptr, 10), row.step);
  }
  const auto expected = row_values(row);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    char* end = nullptr;
    const double got = std::strtod(fields[t_col + i].c_str(), &end);
    ASSERT_EQ(*end, '\0') << "field '" << fields[t_col + i] << "'";
    // Bit for bit: 17 significant digits read back as the same double.
    ASSERT_EQ(std::memcmp(&got, &expected[i], sizeof(double)), 0)
        << "column " << t_col + i << ": wrote " << expected[i] << " read '" << fields[t_col + i] << "'";
  }
}

TEST(TraceCsv, ValuesRoundTripExactly) {
  const std::size_t t_col = index_of(split(io::trace_csv_header(), ','), "t_s");
  std::mt19937_64 rng(42);
  std::string line;
  for (std::int64_t k = 0; k < 500; ++k) {
    const TraceRow row = random_row(rng, k);
    io::format_trace_row(row, line);
    EXPECT_EQ(line.find('\n'), std::string::npos);
    expect_round_trip(row, line, t_col);
  }
  // Awkward values: thirds, the extremes, a subnormal, negative zero, and the paper's numbers.
  TraceRow hard;
  hard.step = 19999;
  hard.t_s = step_time(19999, 0.001);
  hard.x << 1.0 / 3.0, -2.0 / 3.0, std::numeric_limits<double>::max(), std::numeric_limits<double>::min(),
      std::numeric_limits<double>::denorm_min();
  hard.r << 5 * kRadPerDeg, -0.0, 10 * kRadPerDeg;
  hard.v << 0.1, 0.2, 0.30000000000000004;
  hard.u << 30 * kRadPerDeg, -30 * kRadPerDeg, std::nextafter(1.0, 2.0), 60 * kRadPerDeg, 0.0;
  hard.gamma << -std::numeric_limits<double>::max(), 1e-300, -1e300, 123456789.123456789, kPi;
  io::format_trace_row(hard, line);
  expect_round_trip(hard, line, t_col);
}

TEST(TraceCsv, WriterWritesHeaderThenOneLinePerRow) {
  test::TempDir dir("trace");
  const std::string path = (dir.path() / "trace.csv").string();
  std::mt19937_64 rng(1);
  std::vector<TraceRow> rows;
  for (int k = 0; k < 100; ++k) rows.push_back(random_row(rng, k));
  {
    io::TraceCsvWriter w(path);
    for (const auto& r : rows) w.write(r);
    w.close();
  }
  const auto lines = split(read_all(path), '\n');
  // header + 100 rows + the empty string after the final newline
  ASSERT_EQ(lines.size(), 102u);
  EXPECT_EQ(lines.back(), "");
  EXPECT_EQ(lines[0], io::trace_csv_header());
  const std::size_t t_col = index_of(split(lines[0], ','), "t_s");
  std::string expected_line;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    io::format_trace_row(rows[k], expected_line);
    EXPECT_EQ(lines[k + 1], expected_line);
    expect_round_trip(rows[k], lines[k + 1], t_col);
  }
}

TEST(TraceCsv, WriterClosesOnDestructionAndNamesAPathItCannotOpen) {
  test::TempDir dir("trace2");
  const std::string path = (dir.path() / "t.csv").string();
  {
    io::TraceCsvWriter w(path);
    w.write(TraceRow{});
  }  // no explicit close
  EXPECT_EQ(split(read_all(path), '\n').size(), 3u);
  const std::string bad = (dir.path() / "no" / "such" / "dir" / "trace.csv").string();
  try {
    io::TraceCsvWriter w(bad);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

TEST(LoopLatencyCsv, OneRowPerSampleThatReadsBackExactly) {
  test::TempDir dir("latency");
  const std::string path = (dir.path() / "loop_latency.csv").string();
  const std::vector<std::int64_t> steps = {0, 1, 3, 2};  // arrival order, a step may be missing
  const std::vector<double> us = {412.25, 0.1 + 0.2, 1e-7, 123456.789};
  {
    io::LoopLatencyCsvWriter w(path);
    for (std::size_t i = 0; i < steps.size(); ++i) w.write(steps[i], us[i]);
    w.close();
    EXPECT_THROW(w.write(4, 1.0), std::runtime_error) << "closed";
  }
  const auto lines = split(read_all(path), '\n');
  ASSERT_EQ(lines.size(), steps.size() + 2);  // header, rows, the empty string after the final newline
  EXPECT_EQ(lines[0], "step,latency_us");
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const auto cells = split(lines[i + 1], ',');
    ASSERT_EQ(cells.size(), 2u) << lines[i + 1];
    EXPECT_EQ(std::stoll(cells[0]), steps[i]);
    EXPECT_EQ(std::strtod(cells[1].c_str(), nullptr), us[i]) << cells[1] << " does not read back bit for bit";
  }
  const std::string bad = (dir.path() / "no" / "such" / "loop_latency.csv").string();
  try {
    io::LoopLatencyCsvWriter w(bad);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------- metrics.json

// A small JSON reader, enough to check the document's structure and numbers.
struct Json {
  enum Kind { kNull, kBool, kNumber, kString, kArray, kObject } kind = kNull;
  double number = 0;
  bool boolean = false;
  std::string str;
  std::vector<Json> array;
  std::map<std::string, Json> object;
  const Json* get(const std::string& key) const {
    auto it = object.find(key);
    return it == object.end() ? nullptr : &it->second;
  }
};

class JsonParser {
 public:
  explicit JsonParser(const std::string& s) : s_(s) {}
  Json parse() {
    Json j = value();
    ws();
    if (i_ != s_.size()) throw std::runtime_error("trailing characters at " + std::to_string(i_));
    return j;
  }

 private:
  void ws() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  char peek() {
    ws();
    if (i_ >= s_.size()) throw std::runtime_error("unexpected end");
    return s_[i_];
  }
  void expect(char c) {
    if (peek() != c) throw std::runtime_error(std::string("expected '") + c + "' at " + std::to_string(i_));
    ++i_;
  }
  std::string string_lit() {
    expect('"');
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      if (s_[i_] == '\\') ++i_;
      out += s_[i_++];
    }
    expect('"');
    return out;
  }
  Json value() {
    Json j;
    const char c = peek();
    if (c == '{') {
      j.kind = Json::kObject;
      ++i_;
      if (peek() == '}') {
        ++i_;
        return j;
      }
      for (;;) {
        const std::string k = string_lit();
        expect(':');
        if (j.object.count(k)) throw std::runtime_error("duplicate key " + k);
        j.object[k] = value();
        if (peek() == ',') {
          ++i_;
          continue;
        }
        expect('}');
        return j;
      }
    }
    if (c == '[') {
      j.kind = Json::kArray;
      ++i_;
      if (peek() == ']') {
        ++i_;
        return j;
      }
      for (;;) {
        j.array.push_back(value());
        if (peek() == ',') {
          ++i_;
          continue;
        }
        expect(']');
        return j;
      }
    }
    if (c == '"') {
      j.kind = Json::kString;
      j.str = string_lit();
      return j;
    }
    if (s_.compare(i_, 4, "true") == 0 || s_.compare(i_, 5, "false") == 0) {
      j.kind = Json::kBool;
      j.boolean = s_[i_] == 't';
      i_ += j.boolean ? 4 : 5;
      return j;
    }
    if (s_.compare(i_, 4, "null") == 0) {
      i_ += 4;
      return j;
    }
    char* end = nullptr;
    j.number = std::strtod(s_.c_str() + i_, &end);
    if (end == s_.c_str() + i_) throw std::runtime_error("bad value at " + std::to_string(i_));
    j.kind = Json::kNumber;
    i_ = static_cast<std::size_t>(end - s_.c_str());
    return j;
  }
  const std::string& s_;
  std::size_t i_ = 0;
};

RunMetrics sample_metrics() {
  RunMetrics m;
  m.rms_alpha_deg = 0.123456789012345;
  m.rms_beta_deg = 0.0021;
  m.rms_p_deg_s = 1.5;
  m.max_abs_alpha_deg = 0.9;
  m.max_abs_beta_deg = 0.01;
  m.max_abs_p_deg_s = 4.25;
  m.total_variation_deg = {10.0, 11.5, 2.25, 300.0, 301.0};
  m.saturation_fraction = {0.0, 0.5, 0.125, 0.0625, 1.0};
  m.allocation_error_rms = 3.5e-7;
  m.steps = 20000;
  m.deadline_misses = 0;
  return m;
}

// Per-surface fields: an object keyed by surface name, or an array in surface order.
double per_surface(const Json& j, std::size_t i) {
  if (j.kind == Json::kObject) {
    const Json* v = j.get(std::string(kSurfaceNames[i]));
    if (!v) throw std::runtime_error("no surface " + std::string(kSurfaceNames[i]));
    return v->number;
  }
  if (j.kind == Json::kArray && j.array.size() == kSurfaces) return j.array[i].number;
  throw std::runtime_error("not a per-surface object or array");
}

bool contains_string(const Json& j, const std::string& s) {
  if (j.kind == Json::kString) return j.str == s;
  for (const auto& a : j.array)
    if (contains_string(a, s)) return true;
  for (const auto& kv : j.object)
    if (contains_string(kv.second, s)) return true;
  return false;
}

void expect_metrics(const Json& j, const RunMetrics& m) {
  ASSERT_EQ(j.kind, Json::kObject);
  const Json* rms = j.get("rms");
  const Json* max_abs = j.get("max_abs");
  ASSERT_NE(rms, nullptr);
  ASSERT_NE(max_abs, nullptr);
  auto num = [](const Json* o, const char* k) {
    const Json* v = o ? o->get(k) : nullptr;
    if (!v || v->kind != Json::kNumber) throw std::runtime_error(std::string("missing number ") + k);
    return v->number;
  };
  const double rel = 1e-12;
  EXPECT_NEAR(num(rms, "alpha_deg"), m.rms_alpha_deg, rel * m.rms_alpha_deg);
  EXPECT_NEAR(num(rms, "beta_deg"), m.rms_beta_deg, rel * m.rms_beta_deg);
  EXPECT_NEAR(num(rms, "p_deg_s"), m.rms_p_deg_s, rel * m.rms_p_deg_s);
  EXPECT_NEAR(num(max_abs, "alpha_deg"), m.max_abs_alpha_deg, rel * m.max_abs_alpha_deg);
  EXPECT_NEAR(num(max_abs, "beta_deg"), m.max_abs_beta_deg, rel * m.max_abs_beta_deg);
  EXPECT_NEAR(num(max_abs, "p_deg_s"), m.max_abs_p_deg_s, rel * m.max_abs_p_deg_s);
  const Json* tv = j.get("total_variation_deg");
  const Json* sat = j.get("saturation_fraction");
  ASSERT_NE(tv, nullptr);
  ASSERT_NE(sat, nullptr);
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    EXPECT_NEAR(per_surface(*tv, i), m.total_variation_deg[i], rel * m.total_variation_deg[i]);
    EXPECT_NEAR(per_surface(*sat, i), m.saturation_fraction[i], 1e-15);
  }
  EXPECT_NEAR(num(&j, "allocation_error_rms"), m.allocation_error_rms, rel * m.allocation_error_rms);
  EXPECT_EQ(num(&j, "steps"), static_cast<double>(m.steps));
}

TEST(MetricsJson, HasTheSpecFields) {
  const RunMetrics m = sample_metrics();
  const std::string text = io::metrics_to_json(m, "paper-deadzone");
  Json j;
  ASSERT_NO_THROW(j = JsonParser(text).parse()) << text;
  expect_metrics(j, m);
  EXPECT_TRUE(contains_string(j, "paper-deadzone")) << text;
}

TEST(MetricsJson, ExtraFieldsNestByDottedPath) {
  const RunMetrics m = sample_metrics();
  const std::string text = io::metrics_to_json(
      m, "x", {{"loop_latency_us.p50", 12.5}, {"loop_latency_us.p99", 80.0}, {"wall_time_s", 0.75}});
  Json j;
  ASSERT_NO_THROW(j = JsonParser(text).parse()) << text;
  const Json* lat = j.get("loop_latency_us");
  ASSERT_NE(lat, nullptr) << text;
  ASSERT_NE(lat->get("p50"), nullptr) << text;
  EXPECT_EQ(lat->get("p50")->number, 12.5);
  EXPECT_EQ(lat->get("p99")->number, 80.0);
  ASSERT_NE(j.get("wall_time_s"), nullptr);
  EXPECT_EQ(j.get("wall_time_s")->number, 0.75);
  expect_metrics(j, m);  // the standard fields are still there
}

TEST(MetricsJson, WriteMatchesToJson) {
  test::TempDir dir("metrics");
  const std::string path = (dir.path() / "metrics.json").string();
  const RunMetrics m = sample_metrics();
  io::write_metrics_json(path, m, "paper-none");
  const std::string text = read_all(path);
  Json j;
  ASSERT_NO_THROW(j = JsonParser(text).parse()) << text;
  expect_metrics(j, m);
  EXPECT_TRUE(contains_string(j, "paper-none"));
}

}  // namespace
}  // namespace fcs
