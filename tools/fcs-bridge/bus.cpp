#include "bus.hpp"

#include "fcs/dds/bus.hpp"
#include "fcs/dds/raw.hpp"
#include "fcs/dds/topics.hpp"
#include "fcs/recording/topics.hpp"

#include <stdexcept>

#include <functional>

namespace fcs::bridge {

using recording::TopicInfo;

namespace {

// A writer's GUID as one number (its step sequence is kept per writer).
std::uint64_t writer_id(const eprosima::fastrtps::rtps::GUID_t& g) {
  std::uint64_t h = 1469598103934665603ull;
  for (const auto b : g.guidPrefix.value) h = (h ^ b) * 1099511628211ull;
  for (const auto b : g.entityId.value) h = (h ^ b) * 1099511628211ull;
  return h == 0 ? 1 : h;
}

// The profiles of the XML as they are: the state topics, the events and the parameter topics with
// their readers' profiles (bus table), the statuses with no liveliness asked of the writers (a late
// bridge still gets every service's status, and a service that stops is the services' business), and
// the loop topics with the lockstep profile (no deadline; fcs/virtual_command's keeps EXCLUSIVE
// ownership, as its writers ask).
const char* reader_profile(const TopicInfo& t) {
  namespace topic = dds::topic;
  namespace profile = dds::profile;
  if (t.name == topic::kServiceStatus) return profile::kSurfaceKeyedReader;  // no liveliness asked
  if (t.transient_local) return bus::topic_info(t.name).reader_profile(dds::Mode::kLockstep);
  return profile::loop_reader(t.name, dds::Mode::kLockstep);
}

}  // namespace

struct Bus::Impl {
  dds::EventQueue events;  // closed: the bus's match and discovery notices are not acted on, dropped
  std::unique_ptr<dds::Bus> bus;
  dds::RawWriter* fault_writer = nullptr;
  dds::RawWriter* parameter_writer = nullptr;
  std::vector<std::pair<const TopicInfo*, dds::RawReader*>> readers;
  dds::RawSample sample;  // the one being written

  ~Impl() {
    if (bus) bus->shutdown();  // no handler runs afterwards
  }
};

Bus::Bus(const dds::ParticipantOptions& p, SharedDropOldestQueue<BusSample>& queue, bool fault_writer,
         bool parameter_writer)
    : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.events.close();
  // It takes every loop topic, as fcs-record does: the same larger receive buffers.
  d.bus = std::make_unique<dds::Bus>(p, d.events, recording::enlarge_receive_buffers);
  for (const TopicInfo& t : recording::topics()) {
    const TopicInfo* topic = &t;
    dds::Bus* bus = d.bus.get();
    auto& r = d.bus->raw_reader(t.name.c_str(), reader_profile(t), {},
                                [topic, &queue, bus](const dds::RawSample& s, const dds::RawSampleInfo& info) {
                                  // A writer of no run (this bridge's own fault commands, heard by its reader) belongs
                                  // to none.
                                  std::string run = bus->identity_of(info.publication_handle).run;
                                  if (run == dds::kAnyRun) run.clear();
                                  queue.push(BusSample{topic, s.bytes, std::move(run), writer_id(info.writer)});
                                });
    d.readers.emplace_back(topic, &r);
    if (fault_writer && t.name == dds::topic::kFaultCommand) {
      d.fault_writer = &d.bus->raw_writer(t.name.c_str(), dds::profile::kSurfaceKeyedWriter, {});
    }
    if (parameter_writer && t.name == dds::topic::kParameterRequest) {
      d.parameter_writer = &d.bus->raw_writer(t.name.c_str(), dds::profile::kEventWriter, {});
    }
  }
}

Bus::~Bus() = default;

std::string Bus::dds_losses() const {
  std::string out;
  for (const auto& [topic, r] : impl_->readers) {
    const std::int32_t lost = r->lost(), rejected = r->rejected();
    if (lost == 0 && rejected == 0) continue;
    out += (out.empty() ? "" : ", ") + topic->name + " " + std::to_string(lost) + " lost" +
           (rejected > 0 ? " " + std::to_string(rejected) + " rejected" : "");
  }
  return out;
}

namespace {

// Publishes bytes on `writer` (nullptr: the bridge was started without `flag`).
bool write_raw(dds::RawWriter* writer, dds::RawSample& sample, const std::vector<std::uint8_t>& bytes,
               const char* topic, const char* flag, std::string& why) {
  if (writer == nullptr) {
    why = std::string("fcs-bridge has no writer of ") + topic + " (started without " + flag + ")";
    return false;
  }
  sample.bytes = bytes;
  if (!writer->write(sample)) {
    why = std::string("the DDS writer of ") + topic + " refused the sample";
    return false;
  }
  return true;
}

}  // namespace

bool Bus::write_fault_command(const std::vector<std::uint8_t>& bytes, std::string& why) {
  return write_raw(impl_->fault_writer, impl_->sample, bytes, dds::topic::kFaultCommand, "--allow-fault-commands", why);
}

bool Bus::write_parameter_request(const std::vector<std::uint8_t>& bytes, std::string& why) {
  return write_raw(impl_->parameter_writer, impl_->sample, bytes, dds::topic::kParameterRequest,
                   "--allow-parameter-changes", why);
}

}  // namespace fcs::bridge
