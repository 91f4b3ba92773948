// trace.csv: one row per step, t, x, r, v, u, gamma; header names carry quantity, surface and unit.
// Numbers are written as the shortest text that reads back as the same double (std::to_chars), so a
// value read back is the value written.
#pragma once

#include "fcs/trace.hpp"

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace fcs::io {

std::string trace_csv_header();
// Formats one row (no trailing newline) into out, reusing its capacity.
void format_trace_row(const TraceRow& row, std::string& out);

// loop_latency.csv (realtime runs): "step,latency_us", one row per loop latency the plant measured,
// in arrival order (the distribution behind metrics.json's loop_latency_us), written as measured so
// that a run of any length keeps none in memory. Throws std::runtime_error naming the path.
class LoopLatencyCsvWriter {
 public:
  explicit LoopLatencyCsvWriter(const std::string& path);
  ~LoopLatencyCsvWriter();
  LoopLatencyCsvWriter(const LoopLatencyCsvWriter&) = delete;
  LoopLatencyCsvWriter& operator=(const LoopLatencyCsvWriter&) = delete;
  void write(std::int64_t step, double latency_us);
  void close();

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
  std::string line_;
};

class TraceCsvWriter {
 public:
  // Opens path for writing and writes the header; throws std::runtime_error naming the path.
  explicit TraceCsvWriter(const std::string& path);
  ~TraceCsvWriter();
  TraceCsvWriter(const TraceCsvWriter&) = delete;
  TraceCsvWriter& operator=(const TraceCsvWriter&) = delete;
  void write(const TraceRow& row);
  void close();

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
  std::string line_;
};

}  // namespace fcs::io
