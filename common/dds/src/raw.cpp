#include "fcs/dds/raw.hpp"

#include "fcs/bus/bus_table.hpp"
#include "fcs/dds/types.hpp"

#include <fastdds/dds/core/status/SampleRejectedStatus.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>
#include <stdexcept>

namespace fcs::dds {

using eprosima::fastrtps::rtps::SerializedPayload_t;
using eprosima::fastrtps::types::ReturnCode_t;

RawTopicType::RawTopicType(std::unique_ptr<eprosima::fastdds::dds::TopicDataType> generated,
                           std::uint32_t max_size_bytes)
    : generated_(std::move(generated)) {
  setName(generated_->getName());
  m_typeSize = max_size_bytes > 0 ? max_size_bytes : generated_->m_typeSize;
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
  const auto* sample = static_cast<RawSample*>(data);
  const auto& bytes = sample->key_bytes.empty() ? sample->bytes : sample->key_bytes;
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

std::unique_ptr<eprosima::fastdds::dds::TopicDataType> generated_type(std::string_view topic_name) {
  const char* type = bus::topic_info(topic_name).type;
  auto out = generated_type_named(type);
  if (out == nullptr) throw std::logic_error(std::string(type) + ": no generated type support");
  return out;
}

// ------------------------------------------------------------------ endpoints

namespace {
std::uint64_t time_ns(const eprosima::fastrtps::rtps::Time_t& t) {
  const std::int64_t ns = t.to_ns();
  return ns > 0 ? static_cast<std::uint64_t>(ns) : 0;
}

fastdds::TypeSupport raw_type_of(const char* topic_name, std::uint32_t max_size_bytes) {
  return fastdds::TypeSupport(new RawTopicType(generated_type(topic_name), max_size_bytes));
}
}  // namespace

RawReader::RawReader(Bus& bus, const char* topic_name, const char* profile, std::vector<std::string> expected_writers,
                     Handler handler)
    : Endpoint(bus, topic_name, "reader", std::move(expected_writers)), handler_(std::move(handler)) {
  fastdds::Topic* t = bus.topic(topic_name, raw_type_of(topic_name, 0), true);
  fastdds::DataReaderQos qos;
  if (bus.subscriber()->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    detail::missing_profile("data_reader", profile);
  }
  // Without a handler the samples are taken through data_condition(): the listener hears matches only.
  const fastdds::StatusMask mask = handler_ ? fastdds::StatusMask::data_available()
                                                  << fastdds::StatusMask::subscription_matched()
                                            : fastdds::StatusMask::subscription_matched();
  reader_ = bus.subscriber()->create_datareader(t, qos, this, mask);
  if (reader_ == nullptr) detail::endpoint_refused(bus, "DataReader", topic_name);
  reader_->get_statuscondition().set_enabled_statuses(fastdds::StatusMask::data_available());
}

RawReader::~RawReader() { detail::delete_reader(bus_.subscriber(), reader_); }

bool RawReader::take(RawSample& sample, RawSampleInfo& info) {
  fastdds::SampleInfo si;
  if (reader_->take_next_sample(&sample, &si) != ReturnCode_t::RETCODE_OK) return false;
  info.valid = si.valid_data;
  info.received_ns = time_ns(si.reception_timestamp);
  info.source_ns = time_ns(si.source_timestamp);
  info.writer = si.sample_identity.writer_guid();
  info.sequence = static_cast<std::int64_t>(si.sample_identity.sequence_number().to64long());
  info.publication_handle = si.publication_handle;
  return true;
}

fastdds::StatusCondition& RawReader::data_condition() { return reader_->get_statuscondition(); }

std::int32_t RawReader::lost() const {
  fastdds::SampleLostStatus s;
  return reader_->get_sample_lost_status(s) == ReturnCode_t::RETCODE_OK ? s.total_count : 0;
}

std::int32_t RawReader::rejected() const {
  fastdds::SampleRejectedStatus s;
  return reader_->get_sample_rejected_status(s) == ReturnCode_t::RETCODE_OK ? static_cast<std::int32_t>(s.total_count)
                                                                            : 0;
}

bool RawReader::reliable() const { return reader_->get_qos().reliability().kind == fastdds::RELIABLE_RELIABILITY_QOS; }

bool RawReader::transient_local() const {
  return reader_->get_qos().durability().kind == fastdds::TRANSIENT_LOCAL_DURABILITY_QOS;
}

void RawReader::on_data_available(fastdds::DataReader*) {
  std::lock_guard<std::mutex> lock(take_mutex_);
  RawSampleInfo info;
  while (take(sample_, info))
    if (info.valid) handler_(sample_, info);
}

void RawReader::on_subscription_matched(fastdds::DataReader*, const fastdds::SubscriptionMatchedStatus& s) {
  match_changed(s.last_publication_handle, s.current_count_change);
}

RawWriter::RawWriter(Bus& bus, const char* topic_name, const char* profile, std::vector<std::string> expected_readers,
                     std::uint32_t ownership_strength, std::uint32_t max_size_bytes)
    : Endpoint(bus, topic_name, "writer", std::move(expected_readers)) {
  fastdds::Topic* t = bus.topic(topic_name, raw_type_of(topic_name, max_size_bytes), true);
  fastdds::DataWriterQos qos;
  if (bus.publisher()->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    detail::missing_profile("data_writer", profile);
  }
  if (qos.ownership().kind == fastdds::EXCLUSIVE_OWNERSHIP_QOS) qos.ownership_strength().value = ownership_strength;
  writer_ = bus.publisher()->create_datawriter(t, qos, this, fastdds::StatusMask::publication_matched());
  if (writer_ == nullptr) detail::endpoint_refused(bus, "DataWriter", topic_name);
}

RawWriter::~RawWriter() { detail::delete_writer(bus_.publisher(), writer_); }

bool RawWriter::write(const RawSample& sample) { return writer_->write(const_cast<RawSample*>(&sample)); }

bool RawWriter::wait_for_acknowledgments(std::chrono::milliseconds timeout) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
  const eprosima::fastrtps::Duration_t d(static_cast<std::int32_t>(ns / 1000000000),
                                         static_cast<std::uint32_t>(ns % 1000000000));
  return writer_->wait_for_acknowledgments(d) == ReturnCode_t::RETCODE_OK;
}

void RawWriter::assert_liveliness() { writer_->assert_liveliness(); }

void RawWriter::on_publication_matched(fastdds::DataWriter*, const fastdds::PublicationMatchedStatus& s) {
  match_changed(s.last_subscription_handle, s.current_count_change);
}

// ------------------------------------------------------------------ on the bus

RawWriter& Bus::raw_writer(const char* topic_name, const char* profile, std::vector<std::string> expected_readers,
                           std::uint32_t ownership_strength, std::uint32_t max_size_bytes) {
  auto w = std::make_unique<RawWriter>(*this, topic_name, profile, std::move(expected_readers), ownership_strength,
                                       max_size_bytes);
  RawWriter& ref = *w;
  endpoints_.push_back(std::move(w));
  return ref;
}

RawReader& Bus::raw_reader(const char* topic_name, const char* profile, std::vector<std::string> expected_writers,
                           std::function<void(const RawSample&, const RawSampleInfo&)> handler) {
  auto r = std::make_unique<RawReader>(*this, topic_name, profile, std::move(expected_writers), std::move(handler));
  RawReader& ref = *r;
  endpoints_.push_back(std::move(r));
  return ref;
}

}  // namespace fcs::dds
