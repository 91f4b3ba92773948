// A TopicDataType that carries a sample as its serialized CDR payload, byte for byte: readers get
// exactly what the writer published (fcs-record), writers publish recorded bytes unchanged
// (fcs-replay). It takes the name, the maximum size and the key handling of the generated type it
// wraps, so it matches the FCS services' endpoints like that type does.
#pragma once

#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace fcs::recording {

struct RawSample {
  std::vector<std::uint8_t> bytes;  // encapsulation header + CDR body
};

class RawTopicType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit RawTopicType(std::unique_ptr<eprosima::fastdds::dds::TopicDataType> generated);
  ~RawTopicType() override;

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  // Keyed types: the key of the raw bytes, through the generated type.
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5 = false) override;

 private:
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> generated_;
  std::mutex key_mutex_;
  void* key_sample_ = nullptr;  // a generated-type sample to decode keys into
};

// Decodes raw CDR bytes into a sample of the generated type (e.g. fcs::msg::AircraftState);
// false when the bytes do not decode.
bool decode(eprosima::fastdds::dds::TopicDataType& generated, const std::uint8_t* bytes, std::size_t size,
            void* sample);

}  // namespace fcs::recording
