// Template definitions of bus.hpp (included at its end).
#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <spdlog/spdlog.h>

#include <stdexcept>

namespace fcs::service {

namespace detail {
double seconds_of(const eprosima::fastrtps::Duration_t& d);  // +inf for an infinite duration
[[noreturn]] void missing_profile(const char* kind, const char* profile);
void delete_writer(dds::Publisher* p, dds::DataWriter* w);
void delete_reader(dds::Subscriber* s, dds::DataReader* r);
}  // namespace detail

template <class T>
Writer<T>::Writer(Bus& bus, const char* topic_name, const char* profile, std::vector<std::string> expected_readers,
                  std::uint32_t ownership_strength)
    : Endpoint(bus, topic_name, "writer", std::move(expected_readers)) {
  dds::Topic* t = bus.topic(topic_name, dds::TypeSupport(new CheckedPubSubType<typename PubSubTypeOf<T>::type>()));
  dds::DataWriterQos qos;
  if (bus.publisher()->get_datawriter_qos_from_profile(profile, qos) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    detail::missing_profile("data_writer", profile);
  }
  if (qos.ownership().kind == dds::EXCLUSIVE_OWNERSHIP_QOS) qos.ownership_strength().value = ownership_strength;
  writer_ = bus.publisher()->create_datawriter(t, qos, this, dds::StatusMask::all());
  if (writer_ == nullptr) detail::endpoint_refused(bus, "DataWriter", topic_name);
}

template <class T>
Writer<T>::~Writer() {
  detail::delete_writer(bus_.publisher(), writer_);
}

template <class T>
bool Writer<T>::wait_for_acknowledgments(std::chrono::milliseconds timeout) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
  const eprosima::fastrtps::Duration_t d(static_cast<std::int32_t>(ns / 1000000000),
                                         static_cast<std::uint32_t>(ns % 1000000000));
  return writer_->wait_for_acknowledgments(d) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
}

template <class T>
bool Writer<T>::exclusive_ownership() const {
  return writer_->get_qos().ownership().kind == dds::EXCLUSIVE_OWNERSHIP_QOS;
}

template <class T>
double Writer<T>::deadline_s() const {
  return detail::seconds_of(writer_->get_qos().deadline().period);
}

template <class T>
void Writer<T>::on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) {
  match_changed(s.last_subscription_handle, s.current_count_change);
}

template <class T>
void Writer<T>::on_offered_deadline_missed(dds::DataWriter*, const dds::OfferedDeadlineMissedStatus& s) {
  deadline_misses_.fetch_add(static_cast<std::uint64_t>(s.total_count_change));
  bus_.events().post([this] {
    if (deadline_handler_) deadline_handler_();
  });
}

template <class T>
void Writer<T>::on_offered_incompatible_qos(dds::DataWriter*, const dds::OfferedIncompatibleQosStatus& s) {
  spdlog::warn("writer {}: a reader requested QoS incompatible with ours (policy id {}); it will not match", topic_,
               s.last_policy_id);
}

template <class T>
Reader<T>::Reader(Bus& bus, const char* topic_name, const char* profile, std::vector<std::string> expected_writers,
                  Dispatch dispatch, Handler handler)
    : Endpoint(bus, topic_name, "reader", std::move(expected_writers)),
      dispatch_(dispatch),
      handler_(std::move(handler)) {
  dds::Topic* t = bus.topic(topic_name, dds::TypeSupport(new CheckedPubSubType<typename PubSubTypeOf<T>::type>()));
  dds::DataReaderQos qos;
  if (bus.subscriber()->get_datareader_qos_from_profile(profile, qos) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    detail::missing_profile("data_reader", profile);
  }
  reader_ = bus.subscriber()->create_datareader(t, qos, this, dds::StatusMask::all());
  if (reader_ == nullptr) detail::endpoint_refused(bus, "DataReader", topic_name);
}

template <class T>
Reader<T>::~Reader() {
  detail::delete_reader(bus_.subscriber(), reader_);
}

template <class T>
double Reader<T>::deadline_s() const {
  return detail::seconds_of(reader_->get_qos().deadline().period);
}

template <class T>
void Reader<T>::on_data_available(dds::DataReader* reader) {
  T sample = blank<T>();
  T newest = blank<T>();  // Dispatch::kInlineNewest: the last sample taken so far
  SampleMeta newest_meta{};
  std::uint64_t taken = 0;
  dds::SampleInfo info;
  while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;  // instance disposal/unregistration notices carry no sample
    const SampleMeta meta{Clock::now(), info.publication_handle};
    if (dispatch_ == Dispatch::kInlineNewest) {
      newest = sample;
      newest_meta = meta;
      ++taken;
      continue;
    }
    deliver(sample, meta);
  }
  if (taken == 0) return;
  superseded_.fetch_add(taken - 1);
  deliver(newest, newest_meta);
}

template <class T>
void Reader<T>::deliver(const T& sample, const SampleMeta& meta) {
  auto handle = [&] { handler_(sample, meta); };
  if (dispatch_ != Dispatch::kQueued && bus_.run_inline(handle)) return;
  bus_.events().post([this, sample, meta] { handler_(sample, meta); });
}

template <class T>
void Reader<T>::on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) {
  match_changed(s.last_publication_handle, s.current_count_change);
}

template <class T>
void Reader<T>::on_requested_deadline_missed(dds::DataReader*, const dds::RequestedDeadlineMissedStatus& s) {
  deadline_misses_.fetch_add(static_cast<std::uint64_t>(s.total_count_change));
  bus_.events().post([this] {
    if (deadline_handler_) deadline_handler_();
  });
}

template <class T>
void Reader<T>::on_liveliness_changed(dds::DataReader*, const dds::LivelinessChangedStatus& s) {
  const bool alive = s.not_alive_count_change <= 0 && s.alive_count_change > 0;
  const InstanceHandle handle = s.last_publication_handle;
  bus_.events().post([this, handle, alive] {
    if (liveliness_handler_) liveliness_handler_(handle, alive);
  });
}

template <class T>
void Reader<T>::on_requested_incompatible_qos(dds::DataReader*, const dds::RequestedIncompatibleQosStatus& s) {
  spdlog::warn("reader {}: a writer offers QoS incompatible with ours (policy id {}); it will not match", topic_,
               s.last_policy_id);
}

}  // namespace fcs::service
