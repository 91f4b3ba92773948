#include "fcs/io/trace_csv.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <stdexcept>

namespace fcs::io {

std::string trace_csv_header() {
  std::string h =
      "step,t_s,alpha_rad,beta_rad,p_rad_s,q_rad_s,r_rad_s,alpha_ref_rad,beta_ref_rad,p_ref_rad_s,"
      "v_roll_rad_s2,v_pitch_rad_s2,v_yaw_rad_s2";
  for (auto s : kSurfaceNames) h.append(",u_").append(s).append("_rad");
  for (auto s : kSurfaceNames) h.append(",gamma_").append(s).append("_rad");
  return h;
}

namespace {
// The shortest text that reads back as the same double (std::to_chars): exact like "%.17g", at a
// fifth of its cost (with printf, the conversion takes half of fcs-sim's run).
void append_number(std::string& out, double v) {
  char buf[32];
  buf[0] = ',';
  const auto r = std::to_chars(buf + 1, buf + sizeof buf, v);
  out.append(buf, static_cast<std::size_t>(r.ptr - buf));
}
}  // namespace

void format_trace_row(const TraceRow& row, std::string& out) {
  out.clear();
  out.append(std::to_string(row.step));
  append_number(out, row.t_s);
  for (int i = 0; i < kStates; ++i) append_number(out, row.x[i]);
  for (int i = 0; i < kAxes; ++i) append_number(out, row.r[i]);
  for (int i = 0; i < kAxes; ++i) append_number(out, row.v[i]);
  for (int i = 0; i < kSurfaces; ++i) append_number(out, row.u[i]);
  for (int i = 0; i < kSurfaces; ++i) append_number(out, row.gamma[i]);
}

LoopLatencyCsvWriter::LoopLatencyCsvWriter(const std::string& path) : path_(path) {
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw std::runtime_error("cannot open " + path + " for writing: " + std::strerror(errno));
  const std::string h = "step,latency_us\n";
  if (std::fwrite(h.data(), 1, h.size(), f_) != h.size())
    throw std::runtime_error("write to " + path_ + " failed: " + std::strerror(errno));
  line_.reserve(64);
}

LoopLatencyCsvWriter::~LoopLatencyCsvWriter() {
  if (f_) std::fclose(f_);
}

void LoopLatencyCsvWriter::write(std::int64_t step, double latency_us) {
  if (!f_) throw std::runtime_error("write to " + path_ + " after it was closed");
  line_ = std::to_string(step);
  append_number(line_, latency_us);
  line_.push_back('\n');
  if (std::fwrite(line_.data(), 1, line_.size(), f_) != line_.size())
    throw std::runtime_error("write to " + path_ + " failed: " + std::strerror(errno));
}

void LoopLatencyCsvWriter::close() {
  if (f_ && std::fclose(f_) != 0) {
    f_ = nullptr;
    throw std::runtime_error("closing " + path_ + " failed: " + std::strerror(errno));
  }
  f_ = nullptr;
}

TraceCsvWriter::TraceCsvWriter(const std::string& path) : path_(path) {
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw std::runtime_error("cannot open " + path + " for writing: " + std::strerror(errno));
  const std::string h = trace_csv_header() + "\n";
  std::fwrite(h.data(), 1, h.size(), f_);
  line_.reserve(512);
}

TraceCsvWriter::~TraceCsvWriter() {
  if (f_) std::fclose(f_);
}

void TraceCsvWriter::write(const TraceRow& row) {
  format_trace_row(row, line_);
  line_.push_back('\n');
  if (std::fwrite(line_.data(), 1, line_.size(), f_) != line_.size()) {
    throw std::runtime_error("write to " + path_ + " failed: " + std::strerror(errno));
  }
}

void TraceCsvWriter::close() {
  if (f_ && std::fclose(f_) != 0) {
    f_ = nullptr;
    throw std::runtime_error("closing " + path_ + " failed: " + std::strerror(errno));
  }
  f_ = nullptr;
}

}  // namespace fcs::io
