#include "fcs/dds/type_support.hpp"

#include "fcs/dds/bus.hpp"

// Fast DDS's TypeObject.h declares operators that make Eigen's enum comparisons ambiguous: it is
// included only here, in a translation unit without Eigen.
#include "fcs/idl/fcsTypeObject.h"

#include <mutex>

namespace fcs::dds {

eprosima::fastrtps::types::ReturnCode_t register_type(eprosima::fastdds::dds::DomainParticipant* participant,
                                                      const eprosima::fastdds::dds::TypeSupport& type) {
  // Read by Fast DDS when the type is registered and again when each DataWriter/DataReader is created.
  type->auto_fill_type_information(false);
  return type.register_type(participant);
}

void register_idl_type_objects() {
  static std::once_flag once;
  std::call_once(once, [] { registerfcsTypes(); });
}

}  // namespace fcs::dds
