// JSON text written by hand (metrics.json, summary.json, the tools' --json): one string quoting.
#pragma once

#include <string>

namespace fcs::io {

// s as a JSON string literal: quotes, backslashes and control characters escaped.
std::string json_string(const std::string& s);

}  // namespace fcs::io
