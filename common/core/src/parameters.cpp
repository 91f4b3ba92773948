#include "fcs/parameters.hpp"

#include <charconv>

namespace fcs {

namespace {

std::string shortest(double v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

std::string TunableValue::text() const {
  switch (type) {
    case Type::kNumber:
    case Type::kInteger:
      return shortest(number);
    case Type::kNumbers: {
      std::string s = "[";
      for (std::size_t i = 0; i < numbers.size(); ++i) s += (i ? ", " : "") + shortest(numbers[i]);
      return s + "]";
    }
    case Type::kName:
      return name;
  }
  return "";
}

const char* tunable_type_text(TunableValue::Type t) {
  switch (t) {
    case TunableValue::Type::kNumber:
      return "a number";
    case TunableValue::Type::kInteger:
      return "a whole number";
    case TunableValue::Type::kNumbers:
      return "a list of numbers";
    case TunableValue::Type::kName:
      return "a name";
  }
  return "";
}

}  // namespace fcs
