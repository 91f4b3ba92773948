// Type-erased samples on the bus: a sample as its serialized CDR payload, byte for byte. Readers get
// exactly what the writer published (fcs-record, fcs-bridge, fcs-replay's comparison), writers
// publish bytes unchanged (fcs-replay, the bridge's fault commands, the hostile test probe). A raw
// topic type takes the name, the maximum size and the key handling of the generated type it wraps,
// so it matches the services' typed endpoints as that type does.
#pragma once

#include "fcs/dds/bus.hpp"

#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/Guid.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string_view>
#include <vector>

namespace fcs::dds {

struct RawSample {
  std::vector<std::uint8_t> bytes;  // encapsulation header + CDR body
  // Keyed topics, writing: the CDR of a sample whose key the instance takes, when `bytes` may not
  // decode (a hostile payload); empty: the key of `bytes`.
  std::vector<std::uint8_t> key_bytes;
};

// What a raw reader knows about a sample besides its bytes.
struct RawSampleInfo {
  bool valid = false;             // false: a disposal/unregistration notice, no bytes
  std::uint64_t received_ns = 0;  // DDS reception timestamp, ns since the Unix epoch (0: none)
  std::uint64_t source_ns = 0;    // the writer's source timestamp, ns since the Unix epoch (0: none)
  eprosima::fastrtps::rtps::GUID_t writer;
  std::int64_t sequence = 0;  // the writer's RTPS sequence number (from 1)
  InstanceHandle publication_handle;
};

class RawTopicType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  // max_size_bytes: the largest payload (0: the generated type's maximum serialized size).
  explicit RawTopicType(std::unique_ptr<eprosima::fastdds::dds::TopicDataType> generated,
                        std::uint32_t max_size_bytes = 0);
  ~RawTopicType() override;

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  // Keyed types: the key of the raw bytes (or of key_bytes), through the generated type.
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

// The PubSubType fastddsgen generated for a bus-table topic's IDL type; throws std::invalid_argument
// for a topic not in the bus table.
std::unique_ptr<eprosima::fastdds::dds::TopicDataType> generated_type(std::string_view topic_name);

// A reader of serialized samples. With a handler, each valid sample goes to it on the listener
// thread (no service lock: for tools, whose handlers only copy the bytes away); without one, the
// samples wait in the reader for take(), e.g. after a WaitSet on data_condition() woke up.
class RawReader final : public Endpoint, private fastdds::DataReaderListener {
 public:
  using Handler = std::function<void(const RawSample&, const RawSampleInfo&)>;
  RawReader(Bus& bus, const char* topic, const char* profile, std::vector<std::string> expected_writers,
            Handler handler);
  ~RawReader() override;
  // The next sample (valid or a notice); false when none is waiting.
  bool take(RawSample& sample, RawSampleInfo& info);
  // Triggers while samples wait (enabled for data-available only).
  fastdds::StatusCondition& data_condition();
  // What DDS reports lost (never received) and rejected (no room in the history), so far.
  std::int32_t lost() const;
  std::int32_t rejected() const;
  bool reliable() const;
  bool transient_local() const;

 private:
  void on_data_available(fastdds::DataReader* reader) override;
  void on_subscription_matched(fastdds::DataReader*, const fastdds::SubscriptionMatchedStatus& s) override;

  Handler handler_;
  fastdds::DataReader* reader_ = nullptr;
  std::mutex take_mutex_;  // one sample buffer for the listener
  RawSample sample_;
};

class RawWriter final : public Endpoint, private fastdds::DataWriterListener {
 public:
  // ownership_strength: set when the profile has EXCLUSIVE ownership (fcs/virtual_command).
  // max_size_bytes: room for payloads beyond the type's maximum (the hostile probe's), 0: none.
  RawWriter(Bus& bus, const char* topic, const char* profile, std::vector<std::string> expected_readers,
            std::uint32_t ownership_strength = 0, std::uint32_t max_size_bytes = 0);
  ~RawWriter() override;
  // False when DDS refuses the sample (a keep-all writer whose readers did not take it in time).
  bool write(const RawSample& sample);
  // Waits until every matched reader acknowledged what was written; false on timeout.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout);
  // For MANUAL_BY_TOPIC liveliness (the status writers).
  void assert_liveliness();

 private:
  void on_publication_matched(fastdds::DataWriter*, const fastdds::PublicationMatchedStatus& s) override;

  fastdds::DataWriter* writer_ = nullptr;
};

}  // namespace fcs::dds
