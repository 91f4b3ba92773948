#include "fcs/node/fields.hpp"

#include "fcs/bus/bus_table.hpp"

#include <stdexcept>
#include <string>

namespace fcs::node {
namespace {

// A type's watchable leaves: their paths and their getters, in the IDL's order.
template <class T>
struct Watchable {
  std::vector<std::string> paths;
  std::vector<double (*)(const T&)> values;
  Watchable() {
    for (const bus::Field<T>& f : bus::fields<T>()) {
      if (f.kind == bus::FieldKind::kString || std::string(f.unit) == "ns") continue;
      paths.emplace_back(f.path);
      values.push_back(f.value);
    }
  }
  double value(const T& s, int index) const { return values.at(static_cast<std::size_t>(index))(s); }
};

template <class T>
const Watchable<T>& watchable() {
  static const Watchable<T> w;
  return w;
}

}  // namespace

const std::vector<std::string_view>& watchable_topics() {
  static const std::vector<std::string_view> t = {bus::topic::kAircraftState, bus::topic::kSurfaceState,
                                                  bus::topic::kSurfaceDiagnosis};
  return t;
}

const std::vector<std::string>& watchable_fields(std::string_view topic_name) {
  static const std::vector<std::string> none;
  if (topic_name == bus::topic::kAircraftState) return watchable<bus::AircraftState>().paths;
  if (topic_name == bus::topic::kSurfaceState) return watchable<bus::SurfaceState>().paths;
  if (topic_name == bus::topic::kSurfaceDiagnosis) return watchable<bus::SurfaceDiagnosis>().paths;
  return none;
}

int watchable_field_index(std::string_view topic_name, std::string_view path) {
  const std::vector<std::string>& f = watchable_fields(topic_name);
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f[i] == path) return static_cast<int>(i);
  return -1;
}

double watched_value(const WatchedStep& step, std::string_view topic_name, int field_index) {
  if (topic_name == bus::topic::kAircraftState)
    return watchable<bus::AircraftState>().value(*step.aircraft_state, field_index);
  if (topic_name == bus::topic::kSurfaceState)
    return watchable<bus::SurfaceState>().value(*step.surface_state, field_index);
  if (topic_name == bus::topic::kSurfaceDiagnosis)
    return watchable<bus::SurfaceDiagnosis>().value(*step.surface_diagnosis, field_index);
  throw std::invalid_argument("not a watchable topic: " + std::string(topic_name));
}

}  // namespace fcs::node
