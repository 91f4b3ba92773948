#include "fcs/recorded/trace.hpp"

#include <algorithm>

namespace fcs::recorded {

namespace {
constexpr unsigned kAllParts = 31;
}

double number_of(const idl::Value& v) {
  using idl::Kind;
  switch (v.kind) {
    case Kind::Float32:
    case Kind::Float64:
      return v.f;
    case Kind::Int16:
    case Kind::Int32:
    case Kind::Int64:
      return static_cast<double>(v.i);
    case Kind::Bool:
      return v.b ? 1.0 : 0.0;
    default:
      return static_cast<double>(v.u);
  }
}

std::int64_t integer_of(const idl::Value& v) {
  using idl::Kind;
  if (v.kind == Kind::Int16 || v.kind == Kind::Int32 || v.kind == Kind::Int64) return v.i;
  if (v.kind == Kind::Float32 || v.kind == Kind::Float64) return static_cast<std::int64_t>(v.f);
  if (v.kind == Kind::Bool) return v.b ? 1 : 0;
  return static_cast<std::int64_t>(v.u);
}

std::optional<LoopSlots> loop_slots(const std::string& topic, const std::vector<idl::Leaf>& leaves) {
  LoopSlots s;
  std::string field;
  if (topic == "fcs/aircraft_state") {
    s = {Part::kX, 0, std::nullopt, 0, 5};
    field = "x";
  } else if (topic == "fcs/reference") {
    s = {Part::kR, 0, std::nullopt, 0, 3};
    field = "r";
  } else if (topic == "fcs/virtual_command") {
    s = {Part::kV, 0, std::nullopt, 0, 3};
    field = "v";
  } else if (topic == "fcs/surface_command") {
    s = {Part::kU, 0, std::nullopt, 0, 5};
    field = "u";
  } else if (topic == "fcs/surface_state") {
    s = {Part::kGamma, 0, std::nullopt, 0, 5};
    field = "gamma";
  } else {
    return std::nullopt;
  }
  const auto index = [&](const std::string& path) -> std::optional<std::size_t> {
    for (std::size_t k = 0; k < leaves.size(); ++k)
      if (leaves[k].path == path) return k;
    return std::nullopt;
  };
  const auto step = index("step");
  const auto first = index(field + "[0]");
  if (!step || !first || *first + s.length > leaves.size() ||
      leaves[*first + s.length - 1].path != field + "[" + std::to_string(s.length - 1) + "]")
    return std::nullopt;
  s.step = *step;
  s.array = *first;
  if (s.part == Part::kX) s.time = index("sim_time_s");
  return s;
}

void LoopTrace::add(const LoopSlots& slots, const std::vector<idl::Value>& values, std::uint64_t log_time) {
  const std::int64_t k = integer_of(values[slots.step]);
  Partial& p = pending_[k];
  TraceRow& row = p.step.row;
  row.step = k;
  const auto at = [&](int j) { return number_of(values[slots.array + static_cast<std::size_t>(j)]); };
  switch (slots.part) {
    case Part::kX:
      for (int j = 0; j < 5; ++j) row.x[j] = at(j);
      if (slots.time) row.t_s = number_of(values[*slots.time]);
      p.step.state_log_time = log_time;
      break;
    case Part::kR:
      for (int j = 0; j < 3; ++j) row.r[j] = at(j);
      break;
    case Part::kV:
      for (int j = 0; j < 3; ++j) row.v[j] = at(j);
      break;
    case Part::kU:
      for (int j = 0; j < 5; ++j) row.u[j] = at(j);
      break;
    case Part::kGamma:
      for (int j = 0; j < 5; ++j) row.gamma[j] = at(j);
      p.step.gamma_log_time = log_time;
      break;
  }
  p.have |= static_cast<unsigned>(slots.part);
  newest_ = std::max(newest_, k);
  emit(false);
}

// The complete steps, in order; a step incomplete kGiveUpAfterSteps behind the newest is given up.
void LoopTrace::emit(bool at_end) {
  while (!pending_.empty()) {
    auto it = pending_.begin();
    if (it->second.have == kAllParts) {
      ++rows_;
      if (sink_) sink_(it->second.step);
    } else if (at_end || newest_ - it->first > kGiveUpAfterSteps) {
      ++incomplete_;
    } else {
      break;
    }
    pending_.erase(it);
  }
}

}  // namespace fcs::recorded
