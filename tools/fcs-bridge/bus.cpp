#include "bus.hpp"

#include "fcs/dds/bus.hpp"
#include "fcs/dds/raw.hpp"
#include "fcs/dds/topics.hpp"
#include "fcs/recording/topics.hpp"

#include <stdexcept>

namespace fcs::bridge {

using recording::TopicInfo;

namespace {

// The profiles of the XML as they are: the keyed state topics transient-local, keep-last per instance,
// with no liveliness asked of the writers (a late bridge still gets every surface's health and every
// service's status, and a service that stops is the services' business), the events so far, and the
// loop topics with the lockstep profile (no deadline; fcs/virtual_command's keeps EXCLUSIVE ownership,
// as its writers ask).
const char* reader_profile(const TopicInfo& t) {
  namespace topic = dds::topic;
  namespace profile = dds::profile;
  if (t.name == topic::kEvent) return profile::kEventReader;
  if (t.transient_local) return profile::kSurfaceKeyedReader;
  return profile::loop_reader(t.name, dds::Mode::kLockstep);
}

}  // namespace

struct Bus::Impl {
  dds::EventQueue events;  // closed: the bus's match and discovery notices are not acted on, dropped
  std::unique_ptr<dds::Bus> bus;
  dds::RawWriter* fault_writer = nullptr;
  dds::RawSample fault_sample;

  ~Impl() {
    if (bus) bus->shutdown();  // no handler runs afterwards
  }
};

Bus::Bus(const dds::ParticipantOptions& p, SharedDropOldestQueue<BusSample>& queue, bool fault_writer)
    : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.events.close();
  // It takes every loop topic, as fcs-record does: the same larger receive buffers.
  d.bus = std::make_unique<dds::Bus>(p, d.events, recording::enlarge_receive_buffers);
  for (const TopicInfo& t : recording::topics()) {
    const TopicInfo* topic = &t;
    d.bus->raw_reader(t.name.c_str(), reader_profile(t), {},
                      [topic, &queue](const dds::RawSample& s, const dds::RawSampleInfo&) {
                        queue.push(BusSample{topic, s.bytes});
                      });
    if (fault_writer && t.name == dds::topic::kFaultCommand) {
      d.fault_writer = &d.bus->raw_writer(t.name.c_str(), dds::profile::kSurfaceKeyedWriter, {});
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
  if (!impl_->fault_writer->write(impl_->fault_sample)) {
    why = "the DDS writer of fcs/fault_command refused the sample";
    return false;
  }
  return true;
}

}  // namespace fcs::bridge
