#include "fcs/node/watch.hpp"

#include "fcs/bus/bus_table.hpp"
#include "fcs/types.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace fcs::node {

WatchTable::WatchTable(std::vector<FdirWatch> watches, std::vector<FdirAction> actions, double step_s)
    : watches_(std::move(watches)),
      actions_(std::move(actions)),
      state_(watches_.size()),
      last_fired_(actions_.size(), -1),
      step_s_(step_s) {}

void WatchTable::retune(const std::vector<FdirWatch>& watches) {
  if (watches.size() != watches_.size()) throw std::logic_error("a run-time change does not add or remove watches");
  watches_ = watches;
}

bool WatchTable::reads(std::string_view topic_name) const {
  for (const FdirWatch& w : watches_)
    if (w.topic == topic_name) return true;
  return false;
}

const FdirAction& WatchTable::action_of(int watch) const {
  return actions_.at(static_cast<std::size_t>(watches_.at(static_cast<std::size_t>(watch)).action));
}

namespace {
// The sim time of the watched topic's sample, or nullopt when there is none.
std::optional<double> sample_time(const WatchedStep& s, std::string_view topic_name) {
  if (topic_name == bus::topic::kAircraftState && s.aircraft_state) return s.aircraft_state->sim_time_s;
  if (topic_name == bus::topic::kSurfaceState && s.surface_state) return s.surface_state->sim_time_s;
  if (topic_name == bus::topic::kSurfaceDiagnosis && s.surface_diagnosis) return s.surface_diagnosis->sim_time_s;
  return std::nullopt;
}
}  // namespace

std::vector<WatchOutcome> WatchTable::step(std::int64_t k, double t_s, const WatchedStep& step) {
  std::vector<WatchOutcome> out;
  for (std::size_t i = 0; i < watches_.size(); ++i) {
    const FdirWatch& w = watches_[i];
    State& st = state_[i];
    const int index = static_cast<int>(i);
    const std::optional<double> at = sample_time(step, w.topic);
    if (!at || (t_s - *at) * 1000.0 > w.stale_age_ms + 1e-9) {
      if (!st.stale) out.push_back({WatchOutcome::kStale, index, 0.0});
      st = State{0, false, true};
      continue;
    }
    st.stale = false;
    const double v = watched_value(step, w.topic, w.field_index);
    if (!comparison_fails(w.comparison, v, w.limit)) {
      if (st.fired) out.push_back({WatchOutcome::kCleared, index, v});
      st = State{};
      continue;
    }
    if (st.failing < w.persistence_steps) ++st.failing;
    if (st.fired || st.failing < w.persistence_steps) continue;
    const auto a = static_cast<std::size_t>(w.action);
    const FdirAction& action = actions_[a];
    const std::int64_t cooldown_steps =
        static_cast<std::int64_t>(std::ceil(action.cooldown_ms / 1000.0 / step_s_ - 1e-9));
    if (last_fired_[a] >= 0 && k - last_fired_[a] < cooldown_steps) {
      // Within the action's cooldown: reported once, fired when the cooldown ends if still failing.
      if (st.failing == w.persistence_steps) out.push_back({WatchOutcome::kSuppressed, index, v});
      st.failing = w.persistence_steps + 1;
      continue;
    }
    st.fired = true;
    last_fired_[a] = k;
    out.push_back({WatchOutcome::kFired, index, v});
  }
  return out;
}

namespace {
// "0.0729575 rad (4.18 deg)": angles and rates also in degrees.
std::string with_unit(double v, const std::string& unit) {
  if (unit == "rad" || unit == "rad/s")
    return fmt::format("{:.6g} {} ({:.2f} {})", v, unit, v * kDegPerRad, unit == "rad" ? "deg" : "deg/s");
  return unit.empty() ? fmt::format("{:.6g}", v) : fmt::format("{:.6g} {}", v, unit);
}
}  // namespace

std::string WatchTable::describe(const WatchOutcome& o) const {
  const FdirWatch& w = watch(o.watch);
  switch (o.kind) {
    case WatchOutcome::kFired:
    case WatchOutcome::kSuppressed:
      return fmt::format("watch {}: {} {} = {} {} {} for {} step{}", w.name, w.topic, w.field,
                         with_unit(o.value, w.unit), comparison_symbol(w.comparison), with_unit(w.limit, w.unit),
                         w.persistence_steps, w.persistence_steps == 1 ? "" : "s");
    case WatchOutcome::kCleared:
      return fmt::format("watch {}: {} {} = {} passes again", w.name, w.topic, w.field, with_unit(o.value, w.unit));
    case WatchOutcome::kStale:
      break;
  }
  return fmt::format("watch {}: {} has no sample within {:.6g} ms", w.name, w.topic, w.stale_age_ms);
}

}  // namespace fcs::node
