#include "fcs/bridge/parameter_json.hpp"

#include "fcs/config/loader.hpp"
#include "fcs/config/parameters.hpp"
#include "fcs/node/parameters.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace fcs::bridge {

namespace {

using nlohmann::json;

// A JSON value as fcs-param's command line writes it: a number, numbers joined by commas, a name.
std::string value_text(const std::string& key, const json& v) {
  if (v.is_number()) return v.dump();
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array()) {
    std::string text;
    for (const json& x : v) {
      if (!x.is_number())
        throw ParameterJsonError("'value' of " + key + ": a list holds numbers only, got " + x.dump());
      text += (text.empty() ? "" : ",") + x.dump();
    }
    return text;
  }
  throw ParameterJsonError("'value' of " + key + " must be a number, a list of numbers or a name, got " + v.dump());
}

}  // namespace

bus::ParameterRequest parameter_request_of_json(std::string_view text, std::uint64_t request_id) {
  const json j = json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded()) throw ParameterJsonError("the parameter request is not JSON");
  if (!j.is_object()) throw ParameterJsonError("the parameter request must be a JSON object, got " + j.dump());
  for (const auto& [field, value] : j.items()) {
    if (field != "key" && field != "value" && field != "at_step")
      throw ParameterJsonError("unknown field '" + field + "' in the parameter request (key, value, at_step)");
  }
  if (!j.contains("key") || !j.at("key").is_string())
    throw ParameterJsonError("the parameter request needs a string 'key'");
  if (!j.contains("value")) throw ParameterJsonError("the parameter request needs 'value'");
  bus::ParameterRequest r;
  r.request_id = request_id;
  r.key = j.at("key").get<std::string>();
  r.at_step = -1;
  if (j.contains("at_step")) {
    const json& s = j.at("at_step");
    if (!s.is_number_integer() || s.get<std::int64_t>() < -1)
      throw ParameterJsonError("'at_step' must be a step (>= 0) or -1 (the next step), got " + s.dump());
    r.at_step = s.get<std::int64_t>();
  }
  TunableValue value;
  try {
    value = config::tunable_value_of_text(r.key, value_text(r.key, j.at("value")));
  } catch (const config::ConfigError& e) {
    throw ParameterJsonError(e.what());
  }
  if (std::string why = config::check_tunable(r.key, value); !why.empty()) throw ParameterJsonError(why);
  r.setting = node::setting_sample(value);
  return r;
}

}  // namespace fcs::bridge
