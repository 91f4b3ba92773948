#include "bus.hpp"

#include "fcs/idl/type_support.hpp"
#include "fcs/recording/raw_type.hpp"
#include "fcs/recording/topics.hpp"
#include "fcs/service/bus.hpp"
#include "fcs/service/topics.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <mutex>
#include <stdexcept>

namespace fcs::bridge {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using recording::RawSample;
using recording::TopicInfo;

namespace {

// The profiles of the XML as they are: the keyed state topics transient-local, keep-last per instance,
// with no liveliness asked of the writers (a late bridge still gets every surface's health and every
// service's status, and a service that stops is the services' business), the events so far, and the
// loop topics with the lockstep profile (no deadline; fcs/virtual_command's keeps EXCLUSIVE ownership,
// as its writers ask).
const char* reader_profile(const TopicInfo& t) {
  namespace topic = service::topic;
  namespace profile = service::profile;
  if (t.name == topic::kEvent) return profile::kEventReader;
  if (t.transient_local) return profile::kSurfaceKeyedReader;
  return profile::loop_reader(t.name, service::Mode::kLockstep);
}

// Copies each sample's bytes into the bus queue: a lock and a move, nothing that waits.
class Listener final : public dds::DataReaderListener {
 public:
  Listener(const TopicInfo& topic, SharedDropOldestQueue<BusSample>& queue) : topic_(topic), queue_(queue) {}
  void on_data_available(dds::DataReader* reader) override {
    std::lock_guard<std::mutex> lock(mutex_);  // one sample buffer per reader
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) queue_.push(BusSample{&topic_, sample_.bytes});
    }
  }

 private:
  const TopicInfo& topic_;
  SharedDropOldestQueue<BusSample>& queue_;
  std::mutex mutex_;
  RawSample sample_;
};

}  // namespace

struct Bus::Impl {
  dds::DomainParticipant* participant = nullptr;
  dds::Subscriber* subscriber = nullptr;
  dds::Publisher* publisher = nullptr;
  std::vector<dds::Topic*> topics;
  std::vector<dds::DataReader*> readers;
  std::vector<std::unique_ptr<Listener>> listeners;
  dds::DataWriter* fault_writer = nullptr;
  RawSample fault_sample;

  ~Impl() {
    if (participant == nullptr) return;
    // Readers first, so that no listener runs while the rest goes away.
    for (auto* r : readers) subscriber->delete_datareader(r);
    if (fault_writer != nullptr) publisher->delete_datawriter(fault_writer);
    if (subscriber != nullptr) participant->delete_subscriber(subscriber);
    if (publisher != nullptr) participant->delete_publisher(publisher);
    for (auto* t : topics) participant->delete_topic(t);
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
};

Bus::Bus(const service::ParticipantOptions& p, SharedDropOldestQueue<BusSample>& queue, bool fault_writer)
    : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  // It takes every loop topic, as fcs-record does: the same larger receive buffers.
  d.participant = service::create_participant(p, nullptr, recording::enlarge_receive_buffers);
  dds::SubscriberQos sq = dds::SUBSCRIBER_QOS_DEFAULT;
  dds::PublisherQos pq = dds::PUBLISHER_QOS_DEFAULT;
  service::apply_run_partition(sq.partition(), p);
  service::apply_run_partition(pq.partition(), p);
  d.subscriber = d.participant->create_subscriber(sq);
  d.publisher = d.participant->create_publisher(pq);
  if (d.subscriber == nullptr || d.publisher == nullptr)
    throw std::runtime_error("cannot create a DDS subscriber/publisher");
  recording::register_type_objects();
  for (const TopicInfo& t : recording::topics()) {
    dds::TypeSupport type(new recording::RawTopicType(t.make_type()));
    if (fcs::idl::register_type(d.participant, type) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot register type " + t.type_name);
    }
    dds::Topic* topic = d.participant->create_topic(t.name, t.type_name, dds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) throw std::runtime_error("cannot create topic " + t.name);
    d.topics.push_back(topic);
    dds::DataReaderQos qos;
    if (d.subscriber->get_datareader_qos_from_profile(reader_profile(t), qos) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error(std::string("QoS profile ") + reader_profile(t) + " is missing");
    }
    d.listeners.push_back(std::make_unique<Listener>(t, queue));
    dds::DataReader* reader =
        d.subscriber->create_datareader(topic, qos, d.listeners.back().get(), dds::StatusMask::data_available());
    if (reader == nullptr) throw std::runtime_error("cannot create a reader for " + t.name);
    d.readers.push_back(reader);
    if (fault_writer && t.name == service::topic::kFaultCommand) {
      dds::DataWriterQos wqos;
      if (d.publisher->get_datawriter_qos_from_profile(service::profile::kSurfaceKeyedWriter, wqos) !=
          ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error(std::string("QoS profile ") + service::profile::kSurfaceKeyedWriter + " is missing");
      }
      d.fault_writer = d.publisher->create_datawriter(topic, wqos);
      if (d.fault_writer == nullptr) throw std::runtime_error("cannot create the writer of " + t.name);
    }
  }
}

Bus::~Bus() = default;

bool Bus::write_fault_command(const std::vector<std::uint8_t>& bytes, std::string& why) {
  if (impl_->fault_writer == nullptr) {
    why = "fcs-bridge has no fault command writer (started without --allow-fault-commands)";
    return false;
  }
  impl_->fault_sample.bytes = bytes;
  if (!impl_->fault_writer->write(&impl_->fault_sample)) {
    why = "the DDS writer of fcs/fault_command refused the sample";
    return false;
  }
  return true;
}

}  // namespace fcs::bridge
