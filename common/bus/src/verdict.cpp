#include "fcs/bus/verdict.hpp"

#include <cstdio>

namespace fcs::bus {

const char* rejection_name(Rejection r) {
  switch (r) {
    case Rejection::kNonFinite:
      return "non_finite";
    case Rejection::kOutOfRange:
      return "out_of_range";
    case Rejection::kStale:
      return "stale";
    case Rejection::kDuplicate:
      return "duplicate";
    case Rejection::kOutOfSequence:
      return "out_of_sequence";
    case Rejection::kMalformed:
      return "malformed";
    case Rejection::kUnexpectedWriter:
      return "unexpected_writer";
  }
  return "unknown";
}

std::uint64_t RejectionCounters::total() const {
  std::uint64_t n = 0;
  for (auto c : by_kind) n += c;
  return n;
}

RejectionCounters& RejectionCounters::operator+=(const RejectionCounters& o) {
  for (std::size_t i = 0; i < by_kind.size(); ++i) by_kind[i] += o.by_kind[i];
  return *this;
}

std::string RejectionCounters::summary() const {
  std::string s;
  for (int i = 0; i < kRejectionKinds; ++i) {
    if (i) s += ' ';
    s += rejection_name(static_cast<Rejection>(i));
    s += '=';
    s += std::to_string(by_kind[static_cast<std::size_t>(i)]);
  }
  return s;
}

std::string exact_number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace fcs::bus
