// fcs-dictionary: fcs_dictionary.json, the bus as data for tools that do not link FCS: every topic
// of the bus table with its IDL type, fields (flattened, with the unit the IDL's comment gives),
// producer, consumers and QoS profiles per mode; the event ids, surface conditions and the fault
// command's types and parameters (from the scenario schema's faults[] keys). Written at build time
// beside the binaries (and installed with them).
#include "fcs/bus/bus_table.hpp"
#include "fcs/cli.hpp"
#include "fcs/config/idl_fields.hpp"
#include "fcs/config/schema.hpp"
#include "fcs/fault.hpp"
#include "fcs/fdir.hpp"
#include "fcs/node/fields.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace {

using nlohmann::json;

// The fields of a topic; `watchable`: an fdir watch may read it (config/fdir/*.yaml watches).
json fields_of(const fcs::bus::TopicInfo& t) {
  json out = json::array();
  for (const fcs::config::IdlField& f : fcs::config::idl_fields(t.type)) {
    json j = {{"path", f.path},
              {"type", f.type},
              {"unit", f.unit},
              {"watchable", fcs::node::watchable_field_index(t.name, f.path) >= 0}};
    if (!f.values.empty()) j["values"] = f.values;
    if (!f.meaning.empty()) j["meaning"] = f.meaning;
    out.push_back(j);
  }
  return out;
}

json dictionary() {
  namespace bus = fcs::bus;
  json topics = json::array();
  for (const bus::TopicInfo& t : bus::bus_table()) {
    const auto names = [](const std::vector<bus::Consumer>& v) {
      std::vector<std::string> s;
      for (const bus::Consumer& c : v) s.emplace_back(c.service);
      return s;
    };
    // The consumers that read the topic only in some runs, with when.
    json conditions = json::object();
    for (const auto* list : {&t.consumers_lockstep, &t.consumers_realtime})
      for (const bus::Consumer& c : *list)
        if (c.when != bus::When::kAlways) conditions[std::string(c.service)] = bus::when_text(c.when);
    topics.push_back(
        {{"name", t.name},
         {"type", t.type},
         {"loop", t.loop},
         {"keyed", t.keyed},
         {"producer", std::string(t.producer)},
         {"consumers", {{"lockstep", names(t.consumers_lockstep)}, {"realtime", names(t.consumers_realtime)}}},
         {"consumers_when", conditions},
         {"qos",
          {{"writer", {{"lockstep", t.writer_lockstep}, {"realtime", t.writer_realtime}}},
           {"reader", {{"lockstep", t.reader_lockstep}, {"realtime", t.reader_realtime}}}}},
         {"meaning", t.meaning},
         {"fields", fields_of(t)}});
  }
  json events = json::array();
  for (int i = 0; i < fcs::kEventIds; ++i) events.push_back(fcs::event_name(static_cast<fcs::EventId>(i)));
  json comparisons = json::array();
  for (int i = 0; i < fcs::kWatchComparisons; ++i)
    comparisons.push_back(fcs::comparison_name(static_cast<fcs::WatchComparison>(i)));
  json conditions = json::array();
  for (int i = 0; i < fcs::kSurfaceConditions; ++i)
    conditions.push_back(fcs::condition_name(static_cast<fcs::SurfaceCondition>(i)));
  // The fault command's parameters as a scenario declares them (fcs-fault takes the same).
  json fault_keys = json::array();
  for (const auto& k : fcs::config::schema::file_schema(fcs::config::schema::FileKind::kScenario).keys) {
    if (k.path.rfind("faults[].", 0) != 0) continue;
    json j = {{"key", k.path.substr(9)}, {"unit", k.unit}, {"meaning", k.meaning}};
    if (!k.values.empty()) j["values"] = k.values;
    if (!k.when_values.empty()) j["for_types"] = k.when_values;
    fault_keys.push_back(j);
  }
  json services = json::array();
  for (std::string_view s : bus::kAllServiceNames) services.push_back(std::string(s));
  return {{"services", services},
          {"topics", topics},
          {"event_ids", events},
          {"surface_conditions", conditions},
          {"watch_comparisons", comparisons},
          {"fault_parameters", fault_keys}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fcs-dictionary: write fcs_dictionary.json (the bus table, the IDL's fields and units, event ids)"};
  std::string out;
  app.add_option("--out", out, "file to write (default: standard output)");
  if (const auto code = fcs::tools::parse_command_line(app, argc, argv, "fcs-dictionary")) return *code;
  try {
    const std::string text = dictionary().dump(2) + "\n";
    if (out.empty()) {
      std::fputs(text.c_str(), stdout);
      return 0;
    }
    std::ofstream f(out, std::ios::binary);
    if (!(f << text) || !f.flush()) throw std::runtime_error("cannot write " + out);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs-dictionary: %s\n", e.what());
    return 1;
  }
}
