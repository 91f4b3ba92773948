// trace.csv: one row per step, t, x, r, v, u, gamma; header names carry quantity, surface and unit.
// Numbers are written with 17 significant digits so that a value read back is the value written.
#pragma once

#include "fcs/trace.hpp"

#include <cstdio>
#include <string>

namespace fcs::io {

std::string trace_csv_header();
// Formats one row (no trailing newline) into out, reusing its capacity.
void format_trace_row(const TraceRow& row, std::string& out);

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
