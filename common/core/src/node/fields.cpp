#include "fcs/node/fields.hpp"

#include "fcs/node/bus_table.hpp"

#include <functional>
#include <stdexcept>

namespace fcs::node {
namespace {

// One IDL member of a sample type: its name, how many entries (1: a scalar) and entry i's value.
template <typename S>
struct Member {
  const char* name;
  int count;
  std::function<double(const S&, int)> value;
};

template <typename S>
struct Layout {
  std::vector<Member<S>> members;
  std::vector<std::string> paths;
  std::vector<std::pair<int, int>> leaves;  // member, entry

  explicit Layout(std::vector<Member<S>> m) : members(std::move(m)) {
    for (int i = 0; i < static_cast<int>(members.size()); ++i) {
      const Member<S>& x = members[static_cast<std::size_t>(i)];
      for (int j = 0; j < x.count; ++j) {
        paths.push_back(x.count == 1 ? std::string(x.name) : std::string(x.name) + "[" + std::to_string(j) + "]");
        leaves.emplace_back(i, j);
      }
    }
  }
  double value(const S& s, int index) const {
    const auto [m, j] = leaves.at(static_cast<std::size_t>(index));
    return members[static_cast<std::size_t>(m)].value(s, j);
  }
};

double b(bool v) { return v ? 1.0 : 0.0; }
std::size_t at(int i) { return static_cast<std::size_t>(i); }

const Layout<StateSample>& state_layout() {
  static const Layout<StateSample> l({
      {"step", 1, [](const StateSample& s, int) { return static_cast<double>(s.step); }},
      {"sim_time_s", 1, [](const StateSample& s, int) { return s.t_s; }},
      {"x", kStates, [](const StateSample& s, int i) { return s.x[i]; }},
  });
  return l;
}

const Layout<SurfaceStateSample>& surface_state_layout() {
  using S = SurfaceStateSample;
  static const Layout<S> l({
      {"step", 1, [](const S& s, int) { return static_cast<double>(s.step); }},
      {"sim_time_s", 1, [](const S& s, int) { return s.t_s; }},
      {"gamma", kSurfaces, [](const S& s, int i) { return s.gamma[i]; }},
      {"failsafe", 1, [](const S& s, int) { return b(s.failsafe); }},
      {"effectiveness", kSurfaces, [](const S& s, int i) { return s.effectiveness[at(i)]; }},
      {"position_fixed", kSurfaces, [](const S& s, int i) { return b(s.position_fixed[at(i)]); }},
      {"fixed_position_rad", kSurfaces, [](const S& s, int i) { return s.fixed_position_rad[at(i)]; }},
      {"r", kAxes, [](const S& s, int i) { return s.lineage.r[i]; }},
      {"v", kAxes, [](const S& s, int i) { return s.lineage.v[i]; }},
      {"u", kSurfaces, [](const S& s, int i) { return s.lineage.u[i]; }},
  });
  return l;
}

const Layout<SurfaceDiagnosisSample>& diagnosis_layout() {
  using S = SurfaceDiagnosisSample;
  const auto per_surface = [](const char* name, double (*f)(const SurfaceDiagnosis&)) {
    return Member<S>{name, kSurfaces, [f](const S& s, int i) { return f(s.surfaces[at(i)]); }};
  };
  static const Layout<S> l({
      {"step", 1, [](const S& s, int) { return static_cast<double>(s.step); }},
      {"sim_time_s", 1, [](const S& s, int) { return s.t_s; }},
      per_surface("condition", [](const SurfaceDiagnosis& d) { return static_cast<double>(d.condition); }),
      per_surface("confidence", [](const SurfaceDiagnosis& d) { return d.confidence; }),
      per_surface("detected_step", [](const SurfaceDiagnosis& d) { return static_cast<double>(d.detected_step); }),
      per_surface("position_rad", [](const SurfaceDiagnosis& d) { return d.position_rad; }),
      per_surface("residual_rad", [](const SurfaceDiagnosis& d) { return d.residual_rad; }),
      per_surface("stuck_position_rad", [](const SurfaceDiagnosis& d) { return d.stuck_position_rad; }),
      per_surface("effectiveness", [](const SurfaceDiagnosis& d) { return d.effectiveness; }),
      per_surface("rate_fraction", [](const SurfaceDiagnosis& d) { return d.rate_fraction; }),
      per_surface("parked", [](const SurfaceDiagnosis& d) { return b(d.parked); }),
      {"allocator_action", 1, [](const S& s, int) { return static_cast<double>(s.allocator_action); }},
  });
  return l;
}

}  // namespace

const std::vector<std::string_view>& watchable_topics() {
  static const std::vector<std::string_view> t = {topic::kAircraftState, topic::kSurfaceState,
                                                  topic::kSurfaceDiagnosis};
  return t;
}

const std::vector<std::string>& watchable_fields(std::string_view topic_name) {
  static const std::vector<std::string> none;
  if (topic_name == topic::kAircraftState) return state_layout().paths;
  if (topic_name == topic::kSurfaceState) return surface_state_layout().paths;
  if (topic_name == topic::kSurfaceDiagnosis) return diagnosis_layout().paths;
  return none;
}

int watchable_field_index(std::string_view topic_name, std::string_view path) {
  const std::vector<std::string>& f = watchable_fields(topic_name);
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f[i] == path) return static_cast<int>(i);
  return -1;
}

double watched_value(const WatchedStep& step, std::string_view topic_name, int field_index) {
  if (topic_name == topic::kAircraftState) return state_layout().value(*step.aircraft_state, field_index);
  if (topic_name == topic::kSurfaceState) return surface_state_layout().value(*step.surface_state, field_index);
  if (topic_name == topic::kSurfaceDiagnosis) return diagnosis_layout().value(*step.surface_diagnosis, field_index);
  throw std::invalid_argument("not a watchable topic: " + std::string(topic_name));
}

}  // namespace fcs::node
