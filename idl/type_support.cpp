#include "fcs/idl/type_support.hpp"

namespace fcs::idl {

eprosima::fastrtps::types::ReturnCode_t register_type(eprosima::fastdds::dds::DomainParticipant* participant,
                                                      eprosima::fastdds::dds::TypeSupport type) {
  // Read by Fast DDS when the type is registered and again when each DataWriter/DataReader is created.
  type->auto_fill_type_information(false);
  return type.register_type(participant);
}

}  // namespace fcs::idl
