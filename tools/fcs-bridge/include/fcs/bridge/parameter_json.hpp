// A client's fcs/parameter_request in JSON (docs/BRIDGE.md) -> the IDL ParameterRequest to publish,
// checked against the config schema as fcs-param checks `set KEY=VALUE`:
//   {"key": "controller.k1", "value": 2.5}
//   {"key": "allocator.weights_B", "value": [1, 1, 2, 1, 1], "at_step": 1500}
//   {"key": "allocator", "value": "wls"}
#pragma once

#include "fcs/bus/types.hpp"

#include <cstdint>
#include <stdexcept>
#include <string_view>

namespace fcs::bridge {

class ParameterJsonError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws ParameterJsonError naming what is wrong: not a JSON object, an unknown or mistyped field,
// an unknown or untunable key, a value not of the key's type, or one outside the key's range.
bus::ParameterRequest parameter_request_of_json(std::string_view text, std::uint64_t request_id);

}  // namespace fcs::bridge
