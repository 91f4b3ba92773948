// idl/fcs.idl as built into this binary: the MCAP schema of recordings, the source of
// fcs_dictionary.json and of the field names config tables may name.
#pragma once

#include <string_view>

namespace fcs::idl {

std::string_view fcs_idl_text();

}  // namespace fcs::idl
