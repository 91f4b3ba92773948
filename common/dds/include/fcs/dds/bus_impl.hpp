// Template definitions of bus.hpp (included at its end).
#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <spdlog/spdlog.h>

#include <stdexcept>

namespace fcs::dds {

namespace detail {
double seconds_of(const eprosima::fastrtps::Duration_t& d);  // +inf for an infinite duration
[[noreturn]] void missing_profile(const char* kind, const char* profile);
void delete_writer(fastdds::Publisher* p, fastdds::DataWriter* w);
void delete_reader(fastdds::Subscriber* s, fastdds::DataReader* r);
}  // namespace detail

template <class T>
Writer<T>::Writer(Bus& bus, const char* topic_name, const char* profile, std::vector<std::string> expected_readers,
                  std::uint32_t ownership_strength)
    : Endpoint(bus, topic_name, "writer", std::move(expected_readers)) {
  fastdds::Topic* t = bus.topic(
      topic_name,
      fastdds::TypeSupport(
          new CheckedPubSubType<typename DdsType<typename PlainOf<typename WireOf<T>::type>::type>::PubSub>()));
  fastdds::DataWriterQos qos;
  if (bus.publisher()->get_datawriter_qos_from_profile(profile, qos) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    detail::missing_profile("data_writer", profile);
  }
  if (qos.ownership().kind == fastdds::EXCLUSIVE_OWNERSHIP_QOS) qos.ownership_strength().value = ownership_strength;
  writer_ = bus.publisher()->create_datawriter(t, qos, this, fastdds::StatusMask::all());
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
  return writer_->get_qos().ownership().kind == fastdds::EXCLUSIVE_OWNERSHIP_QOS;
}

template <class T>
double Writer<T>::deadline_s() const {
  return detail::seconds_of(writer_->get_qos().deadline().period);
}

template <class T>
void Writer<T>::on_publication_matched(fastdds::DataWriter*, const fastdds::PublicationMatchedStatus& s) {
  match_changed(s.last_subscription_handle, s.current_count_change);
}

template <class T>
void Writer<T>::on_offered_deadline_missed(fastdds::DataWriter*, const fastdds::OfferedDeadlineMissedStatus& s) {
  deadline_misses_.fetch_add(static_cast<std::uint64_t>(s.total_count_change));
  bus_.events().post([this] {
    if (deadline_handler_) deadline_handler_();
  });
}

template <class T>
void Writer<T>::on_offered_incompatible_qos(fastdds::DataWriter*, const fastdds::OfferedIncompatibleQosStatus& s) {
  spdlog::warn("writer {}: a reader requested QoS incompatible with ours (policy id {}); it will not match", topic_,
               s.last_policy_id);
}

template <class T>
Reader<T>::Reader(Bus& bus, const char* topic_name, const char* profile, std::vector<std::string> expected_writers,
                  Dispatch dispatch, Handler handler)
    : Endpoint(bus, topic_name, "reader", std::move(expected_writers)),
      dispatch_(dispatch),
      handler_(std::move(handler)) {
  fastdds::Topic* t = bus.topic(
      topic_name,
      fastdds::TypeSupport(
          new CheckedPubSubType<typename DdsType<typename PlainOf<typename WireOf<T>::type>::type>::PubSub>()));
  fastdds::DataReaderQos qos;
  if (bus.subscriber()->get_datareader_qos_from_profile(profile, qos) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    detail::missing_profile("data_reader", profile);
  }
  reader_ = bus.subscriber()->create_datareader(t, qos, this, fastdds::StatusMask::all());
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
void Reader<T>::on_data_available(fastdds::DataReader* reader) {
  using Msg = typename WireOf<T>::type;
  constexpr bool plain = !std::is_same_v<Msg, T>;
  Msg sample = blank<Msg>();
  Msg newest = blank<Msg>();  // Dispatch::kInlineNewest: the last sample taken so far
  SampleMeta newest_meta{};
  std::uint64_t taken = 0;
  fastdds::SampleInfo info;
  // A plain sample converted from the fastddsgen one (a fastddsgen sample is handed over as it is).
  [[maybe_unused]] std::conditional_t<plain, T, char> converted{};
  const auto hand_over = [&](const Msg& m, const SampleMeta& meta) {
    if constexpr (plain) {
      WireOf<T>::from_wire(m, converted);
      deliver(converted, meta);
    } else {
      deliver(m, meta);
    }
  };
  while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;  // instance disposal/unregistration notices carry no sample
    const SampleMeta meta{Clock::now(), info.publication_handle};
    if (dispatch_ == Dispatch::kInlineNewest) {
      newest = sample;
      newest_meta = meta;
      ++taken;
      continue;
    }
    hand_over(sample, meta);
  }
  if (taken == 0) return;
  superseded_.fetch_add(taken - 1);
  hand_over(newest, newest_meta);
}

template <class T>
void Reader<T>::deliver(const T& sample, const SampleMeta& meta) {
  auto handle = [&] { handler_(sample, meta); };
  if (dispatch_ != Dispatch::kQueued && bus_.run_inline(handle)) return;
  bus_.events().post([this, sample, meta] { handler_(sample, meta); });
}

template <class T>
void Reader<T>::on_subscription_matched(fastdds::DataReader*, const fastdds::SubscriptionMatchedStatus& s) {
  match_changed(s.last_publication_handle, s.current_count_change);
}

template <class T>
void Reader<T>::on_requested_deadline_missed(fastdds::DataReader*, const fastdds::RequestedDeadlineMissedStatus& s) {
  deadline_misses_.fetch_add(static_cast<std::uint64_t>(s.total_count_change));
  bus_.events().post([this] {
    if (deadline_handler_) deadline_handler_();
  });
}

template <class T>
void Reader<T>::on_liveliness_changed(fastdds::DataReader*, const fastdds::LivelinessChangedStatus& s) {
  const LivelinessTransition t = liveliness_transition(s.alive_count_change, s.not_alive_count_change);
  if (t == LivelinessTransition::kNone) return;
  const bool alive = t == LivelinessTransition::kAlive;
  const InstanceHandle handle = s.last_publication_handle;
  bus_.events().post([this, handle, alive] {
    if (liveliness_handler_) liveliness_handler_(handle, alive);
  });
}

template <class T>
void Reader<T>::on_requested_incompatible_qos(fastdds::DataReader*, const fastdds::RequestedIncompatibleQosStatus& s) {
  spdlog::warn("reader {}: a writer offers QoS incompatible with ours (policy id {}); it will not match", topic_,
               s.last_policy_id);
}

}  // namespace fcs::dds
