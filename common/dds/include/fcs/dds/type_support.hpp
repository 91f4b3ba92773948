// How every FCS process registers a topic type with Fast DDS: the one place that decides what our
// endpoints announce about their types in discovery (docs/INTEROP.md).
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

namespace fcs::dds {

// Registers `type` on `participant` without the XTypes TypeInformation parameter (PID_TYPE_INFORMATION,
// 0x0075) in its endpoints' discovery data. Fast DDS 2.9 writes that parameter as XCDR1 behind an
// encapsulation header, where DDS-XTypes 1.3 specifies bare little-endian XCDR2; a conforming
// implementation (Cyclone DDS) then rejects the whole endpoint. The TypeIdentifier and TypeObject
// parameters (PID_TYPE_IDV1, PID_TYPE_OBJECTV1) are still announced: Fast DDS matches its own
// endpoints structurally on them, and other vendors ignore them.
eprosima::fastrtps::types::ReturnCode_t register_type(eprosima::fastdds::dds::DomainParticipant* participant,
                                                      const eprosima::fastdds::dds::TypeSupport& type);

}  // namespace fcs::dds
