// Why a bus sample is not applied (SPEC §9): rejected samples are counted by kind, logged with the
// reason, and never acted on.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace fcs::bus {

enum class Rejection { kNonFinite, kOutOfRange, kStale, kDuplicate, kOutOfSequence, kMalformed, kUnexpectedWriter };
inline constexpr int kRejectionKinds = 7;
const char* rejection_name(Rejection r);

struct RejectionCounters {
  std::array<std::uint64_t, kRejectionKinds> by_kind{};
  void add(Rejection r) { ++by_kind[static_cast<std::size_t>(r)]; }
  std::uint64_t operator[](Rejection r) const { return by_kind[static_cast<std::size_t>(r)]; }
  std::uint64_t total() const;
  RejectionCounters& operator+=(const RejectionCounters& o);
  // "non_finite=0 out_of_range=3 stale=0 duplicate=0 out_of_sequence=0 malformed=0 unexpected_writer=0"
  std::string summary() const;
};

struct Verdict {
  Rejection reason;
  std::string why;  // what was wrong, for the log
};

// "%.17g": every double a message quotes reads back exactly.
std::string exact_number(double v);

}  // namespace fcs::bus
