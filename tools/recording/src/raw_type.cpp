#include "fcs/recording/raw_type.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>

namespace fcs::recording {

using eprosima::fastrtps::rtps::SerializedPayload_t;

RawTopicType::RawTopicType(std::unique_ptr<eprosima::fastdds::dds::TopicDataType> generated)
    : generated_(std::move(generated)) {
  setName(generated_->getName());
  m_typeSize = generated_->m_typeSize;
  m_isGetKeyDefined = generated_->m_isGetKeyDefined;
  if (m_isGetKeyDefined) key_sample_ = generated_->createData();
}

RawTopicType::~RawTopicType() {
  if (key_sample_ != nullptr) generated_->deleteData(key_sample_);
}

bool RawTopicType::serialize(void* data, SerializedPayload_t* payload) {
  const auto& bytes = static_cast<RawSample*>(data)->bytes;
  if (bytes.size() < 4 || bytes.size() > payload->max_size) return false;
  std::memcpy(payload->data, bytes.data(), bytes.size());
  payload->length = static_cast<std::uint32_t>(bytes.size());
  // Byte 1 of the encapsulation header: 0x01 little-endian CDR, 0x00 big-endian.
  payload->encapsulation = (bytes[1] & 0x01) != 0 ? CDR_LE : CDR_BE;
  return true;
}

bool RawTopicType::deserialize(SerializedPayload_t* payload, void* data) {
  auto& bytes = static_cast<RawSample*>(data)->bytes;
  bytes.assign(payload->data, payload->data + payload->length);  // keeps its capacity across samples
  return true;
}

std::function<std::uint32_t()> RawTopicType::getSerializedSizeProvider(void* data) {
  const auto size = static_cast<std::uint32_t>(static_cast<RawSample*>(data)->bytes.size());
  return [size] { return size; };
}

void* RawTopicType::createData() { return new RawSample(); }

void RawTopicType::deleteData(void* data) { delete static_cast<RawSample*>(data); }

bool RawTopicType::getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) {
  if (!m_isGetKeyDefined) return false;
  const auto& bytes = static_cast<RawSample*>(data)->bytes;
  std::lock_guard<std::mutex> lock(key_mutex_);
  if (!decode(*generated_, bytes.data(), bytes.size(), key_sample_)) return false;
  return generated_->getKey(key_sample_, handle, force_md5);
}

bool decode(eprosima::fastdds::dds::TopicDataType& generated, const std::uint8_t* bytes, std::size_t size,
            void* sample) {
  if (size < 4) return false;
  SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  std::memcpy(payload.data, bytes, size);
  payload.length = static_cast<std::uint32_t>(size);
  payload.encapsulation = (bytes[1] & 0x01) != 0 ? CDR_LE : CDR_BE;
  try {
    return generated.deserialize(&payload, sample);
  } catch (...) {
    return false;  // Fast CDR throws NotEnoughMemoryException on short data
  }
}

}  // namespace fcs::recording
