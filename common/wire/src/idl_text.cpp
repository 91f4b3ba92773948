#include "fcs/idl_text.hpp"

#include "fcs_idl_text.hpp"

namespace fcs::idl {

std::string_view fcs_idl_text() { return kFcsIdlText; }

}  // namespace fcs::idl
