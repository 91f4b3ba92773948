// fcs-dictionary: fcs_dictionary.json, the bus as data for tools that do not link FCS: every topic
// of the bus table with its IDL type, fields (flattened, with the unit the IDL's comment gives),
// producer, consumers and QoS profiles per mode; the event ids, surface conditions and the fault
// command's types and parameters (from the scenario schema's faults[] keys). Written at build time
// beside the binaries (and installed with them).
#include "fcs/config/schema.hpp"
#include "fcs/fault.hpp"
#include "fcs/fdir.hpp"
#include "fcs/idl_cdr.hpp"
#include "fcs/idl_text.hpp"
#include "fcs/node/bus_table.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

using nlohmann::json;

// Each struct member's comment in the IDL text, by "Struct.member".
std::map<std::string, std::string> member_comments(const std::string& idl) {
  std::map<std::string, std::string> out;
  const std::regex open(R"(^\s*struct\s+(\w+)\s*\{)");
  const std::regex member(R"(^\s*[\w:<> ]+?\s+(\w+)(\[\d+\])*\s*;\s*//\s*(.*)$)");
  std::istringstream in(idl);
  std::string line, current;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, open)) {
      current = m[1];
    } else if (!current.empty() && line.find("};") != std::string::npos) {
      current.clear();
    } else if (!current.empty() && std::regex_search(line, m, member)) {
      out[current + "." + m[1].str()] = m[3];
    }
  }
  return out;
}

// The unit a member comment gives: its last "(...)" ("(rad)", "(-)", "(rad/s^2)"), or for an array
// commented "[alpha rad, beta rad, ...]" the last word of entry i.
std::string unit_of(const std::string& comment, std::size_t index, bool array) {
  static const std::regex paren(R"(\(([^()\s]{1,12})\)\s*$)");
  static const std::regex list(R"(^\[([^\]]*)\])");
  std::smatch m;
  if (array && std::regex_search(comment, m, list)) {
    std::vector<std::string> entries;
    std::stringstream ss(m[1].str());
    for (std::string e; std::getline(ss, e, ',');) entries.push_back(e);
    if (index < entries.size()) {
      const std::string e = entries[index];
      const auto last = e.find_last_of(' ');
      if (last != std::string::npos) return e.substr(last + 1);
    }
  }
  if (std::regex_search(comment, m, paren)) return m[1] == "-" ? "" : m[1].str();
  return "";
}

const char* kind_name(fcs::idl::Kind k) {
  using fcs::idl::Kind;
  switch (k) {
    case Kind::Bool:
      return "boolean";
    case Kind::Octet:
      return "octet";
    case Kind::Char:
      return "char";
    case Kind::Int16:
      return "int16";
    case Kind::UInt16:
      return "uint16";
    case Kind::Int32:
      return "int32";
    case Kind::UInt32:
      return "uint32";
    case Kind::Int64:
      return "int64";
    case Kind::UInt64:
      return "uint64";
    case Kind::Float32:
      return "float32";
    case Kind::Float64:
      return "float64";
    case Kind::String:
      return "string";
    case Kind::Enum:
      return "enum";
    case Kind::Struct:
      break;
  }
  return "struct";
}

json fields_of(const fcs::idl::Type& type, const std::map<std::string, std::string>& comments) {
  json out = json::array();
  const std::string short_name = type.name.substr(type.name.rfind(':') + 1);
  for (const fcs::idl::Leaf& leaf : fcs::idl::flatten(type)) {
    // "x[2]" -> member x, index 2; "loop.steps_processed" -> the nested struct's comment is not kept.
    const std::string top = leaf.path.substr(0, leaf.path.find_first_of("[."));
    const bool array = leaf.path.size() > top.size() && leaf.path[top.size()] == '[';
    const std::size_t index = array ? std::stoul(leaf.path.substr(top.size() + 1)) : 0;
    const auto c = comments.find(short_name + "." + top);
    json f = {{"path", leaf.path}, {"type", kind_name(leaf.kind)}};
    if (leaf.enum_type != nullptr) f["values"] = leaf.enum_type->enumerators;
    std::string unit = c != comments.end() ? unit_of(c->second, index, array) : "";
    // Else the unit the name announces (`fixed_position_rad`, `processing_time_mean_us`), as config keys do.
    if (unit.empty()) {
      const std::string last = leaf.path.substr(leaf.path.find_last_of('.') + 1);
      unit = fcs::config::schema::unit_of_name(last.substr(0, last.find('[')));
    }
    f["unit"] = unit;
    if (c != comments.end()) f["meaning"] = c->second;
    out.push_back(f);
  }
  return out;
}

json dictionary() {
  namespace node = fcs::node;
  const std::string idl = std::string(fcs::idl::fcs_idl_text());
  const fcs::idl::Schema schema(idl);
  const auto comments = member_comments(idl);
  json topics = json::array();
  for (const node::TopicInfo& t : node::bus_table()) {
    const fcs::idl::Type* type = schema.find(t.type);
    if (type == nullptr) throw std::runtime_error(std::string("the IDL has no type ") + t.type);
    const auto names = [](const std::vector<std::string_view>& v) {
      std::vector<std::string> s(v.begin(), v.end());
      return s;
    };
    topics.push_back(
        {{"name", t.name},
         {"type", t.type},
         {"loop", t.loop},
         {"keyed", t.keyed},
         {"producer", std::string(t.producer)},
         {"consumers", {{"lockstep", names(t.consumers_lockstep)}, {"realtime", names(t.consumers_realtime)}}},
         {"qos",
          {{"writer", {{"lockstep", t.writer_lockstep}, {"realtime", t.writer_realtime}}},
           {"reader", {{"lockstep", t.reader_lockstep}, {"realtime", t.reader_realtime}}}}},
         {"meaning", t.meaning},
         {"fields", fields_of(*type, comments)}});
  }
  json events = json::array();
  for (int i = 0; i < node::kEventIds; ++i) events.push_back(node::event_name(static_cast<node::EventId>(i)));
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
  for (std::string_view s : node::kAllServiceNames) services.push_back(std::string(s));
  return {{"services", services},
          {"topics", topics},
          {"event_ids", events},
          {"surface_conditions", conditions},
          {"fault_parameters", fault_keys}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fcs-dictionary: write fcs_dictionary.json (the bus table, the IDL's fields and units, event ids)"};
  std::string out;
  app.add_option("--out", out, "file to write (default: standard output)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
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
