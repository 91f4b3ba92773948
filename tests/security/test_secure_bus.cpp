// Real Fast DDS participants secured with apply_security from the test keystores, on the FCS QoS
// profiles (UDP loopback) and the run partition fcs.run.<ID>, domains 180-189: operator's fault
// command reaches actuator_bank (ENCRYPT and SIGN governance); monitor may read fault commands but
// not write them; a plain participant and an identity of a foreign CA never match the secure ones;
// an endpoint outside the run partitions is refused. Every wait is bounded.
#include "fcs/dds/bus.hpp"
#include "fcs/dds/security.hpp"
#include "fcs/dds/topics.hpp"
#include "fcs/dds/type_support.hpp"
#include "fcs/idl/fcsPubSubTypes.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace fcs::dds {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using eprosima::fastrtps::types::ReturnCode_t;

const fs::path kKeystores = FCS_TEST_KEYSTORES;
constexpr auto kMatchTimeout = 30s;  // discovery and the authentication handshakes, on a loaded 2-core machine
constexpr auto kSilence = 3s;        // how long a refused peer is watched for a match or a sample

// Polls `done` every 20 ms until it holds or `timeout` passes.
bool wait_for(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

// One participant with a publisher and a subscriber on `partition` (none: the default partition)
// and the fcs/fault_command topic; `keystore` empty for plain DDS.
class Peer {
 public:
  Peer(int domain, const std::string& keystore, const std::string& identity, const std::string& partition) {
    auto* factory = fastdds::DomainParticipantFactory::get_instance();
    fastdds::DomainParticipantQos qos;
    if (factory->get_participant_qos_from_profile(profile::kParticipant, qos) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("no participant profile");
    }
    const SecurityOptions sec{keystore.empty() ? "" : (kKeystores / keystore).string(), identity};
    check_enclave(sec);
    apply_security(qos, sec);
    qos.name(identity.empty() ? "plain" : identity);
    participant_ = factory->create_participant(static_cast<fastdds::DomainId_t>(domain), qos);
    if (participant_ == nullptr) throw std::runtime_error("create_participant failed for " + identity);
    fastdds::PublisherQos pq;
    fastdds::SubscriberQos sq;
    if (!partition.empty()) {
      pq.partition().push_back(partition.c_str());
      sq.partition().push_back(partition.c_str());
    }
    publisher_ = participant_->create_publisher(pq);
    subscriber_ = participant_->create_subscriber(sq);
    fastdds::TypeSupport type(new msg::FaultCommandPubSubType());
    if (publisher_ == nullptr || subscriber_ == nullptr ||
        fcs::dds::register_type(participant_, type) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot set up " + identity);
    }
    topic_ = participant_->create_topic(topic::kFaultCommand, type.get_type_name(), fastdds::TOPIC_QOS_DEFAULT);
    if (topic_ == nullptr) throw std::runtime_error("cannot create the topic for " + identity);
  }
  ~Peer() {
    participant_->delete_contained_entities();
    fastdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Peer(const Peer&) = delete;
  Peer& operator=(const Peer&) = delete;

  // nullptr when the permissions refuse it.
  fastdds::DataWriter* writer() {
    fastdds::DataWriterQos q;
    if (publisher_->get_datawriter_qos_from_profile(profile::kSurfaceKeyedWriter, q) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("no keyed writer profile");
    }
    return publisher_->create_datawriter(topic_, q);
  }
  fastdds::DataReader* reader() {
    fastdds::DataReaderQos q;
    if (subscriber_->get_datareader_qos_from_profile(profile::kSurfaceKeyedReader, q) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("no keyed reader profile");
    }
    return subscriber_->create_datareader(topic_, q);
  }

 private:
  fastdds::DomainParticipant* participant_ = nullptr;
  fastdds::Publisher* publisher_ = nullptr;
  fastdds::Subscriber* subscriber_ = nullptr;
  fastdds::Topic* topic_ = nullptr;
};

int matched(fastdds::DataWriter* w) {
  fastdds::PublicationMatchedStatus s;
  w->get_publication_matched_status(s);
  return s.current_count;
}
int matched(fastdds::DataReader* r) {
  fastdds::SubscriptionMatchedStatus s;
  r->get_subscription_matched_status(s);
  return s.current_count;
}

msg::FaultCommand command(std::uint64_t id) {
  msg::FaultCommand c;
  c.surface("left_elevon");
  c.command_id(id);
  c.type(msg::FAULT_BIAS);
  c.bias_rad(0.01);
  return c;
}

// The command ids `reader` takes within `timeout` (stops early once `want` is among them).
std::vector<std::uint64_t> take_ids(fastdds::DataReader* r, std::chrono::milliseconds timeout, std::uint64_t want = 0) {
  std::vector<std::uint64_t> ids;
  wait_for(
      [&] {
        msg::FaultCommand c;
        fastdds::SampleInfo info;
        while (r->take_next_sample(&c, &info) == ReturnCode_t::RETCODE_OK) {
          if (info.valid_data) ids.push_back(c.command_id());
        }
        return want != 0 && std::find(ids.begin(), ids.end(), want) != ids.end();
      },
      timeout);
  return ids;
}

class SecureBus : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    load_qos_profiles(std::string(FCS_SOURCE_DIR) + "/config/qos/fcs_profiles.xml");
    // Every sample over the (loopback) wire, as between the services' processes: within one process
    // Fast DDS would hand it from writer to reader directly, past the crypto plugin.
    eprosima::fastrtps::LibrarySettingsAttributes library;
    library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
    register_idl_type_objects();  // before any participant (see bus.hpp)
  }
  static std::string partition() { return "fcs.run.security-test-" + std::to_string(::getpid()); }
};

class SecureBusByProtection : public SecureBus, public ::testing::WithParamInterface<const char*> {};

TEST_P(SecureBusByProtection, OperatorFaultCommandReachesActuatorBank) {
  const int domain = std::string(GetParam()) == "keystore" ? 180 : 181;
  Peer bank(domain, GetParam(), "actuator_bank", partition());
  Peer op(domain, GetParam(), "operator", partition());
  fastdds::DataReader* r = bank.reader();
  fastdds::DataWriter* w = op.writer();
  ASSERT_NE(r, nullptr);
  ASSERT_NE(w, nullptr);
  ASSERT_TRUE(wait_for([&] { return matched(w) == 1 && matched(r) == 1; }, kMatchTimeout))
      << "writer matched " << matched(w) << ", reader " << matched(r);
  msg::FaultCommand c = command(7);
  ASSERT_TRUE(w->write(&c));
  const auto ids = take_ids(r, kMatchTimeout, 7);
  EXPECT_EQ(ids, std::vector<std::uint64_t>{7});
}
INSTANTIATE_TEST_SUITE_P(Governance, SecureBusByProtection, ::testing::Values("keystore", "keystore-sign"),
                         [](const auto& p) { return std::string(p.param) == "keystore" ? "Encrypt" : "Sign"; });

TEST_F(SecureBus, MonitorReadsButMayNotWriteFaultCommands) {
  constexpr int kDomain = 182;
  Peer bank(kDomain, "keystore", "actuator_bank", partition());
  Peer op(kDomain, "keystore", "operator", partition());
  Peer monitor(kDomain, "keystore", "monitor", partition());
  fastdds::DataReader* r = bank.reader();
  fastdds::DataReader* monitor_reader = monitor.reader();
  fastdds::DataWriter* w = op.writer();
  ASSERT_TRUE(r != nullptr && w != nullptr && monitor_reader != nullptr);
  // The monitor is authenticated and allowed to listen: its reader matches the operator's writer.
  ASSERT_TRUE(wait_for([&] { return matched(w) == 2 && matched(monitor_reader) == 1; }, kMatchTimeout))
      << "operator's writer matched " << matched(w);
  fastdds::DataWriter* rogue = monitor.writer();
  if (rogue != nullptr) {  // refused remotely at least: never matched, nothing delivered
    msg::FaultCommand c = command(666);
    EXPECT_FALSE(wait_for([&] { return matched(rogue) > 0; }, kSilence)) << "monitor's writer matched";
    rogue->write(&c);
  }
  EXPECT_EQ(rogue, nullptr) << "Fast DDS let monitor create a fault_command writer";
  const auto ids = take_ids(r, kSilence);
  EXPECT_TRUE(ids.empty()) << "actuator_bank took " << ids.size() << " samples";
  EXPECT_EQ(matched(r), 1);  // the operator's writer only
}

// An outsider's writer and reader match each other (one participant) and nothing else.
TEST_F(SecureBus, PlainParticipantNeverMatches) {
  constexpr int kDomain = 183;
  Peer bank(kDomain, "keystore", "actuator_bank", partition());
  Peer op(kDomain, "keystore", "operator", partition());
  Peer plain(kDomain, "", "", partition());
  fastdds::DataReader* r = bank.reader();
  fastdds::DataWriter* w = op.writer();
  fastdds::DataWriter* plain_writer = plain.writer();
  fastdds::DataReader* plain_reader = plain.reader();
  ASSERT_TRUE(r != nullptr && w != nullptr && plain_writer != nullptr && plain_reader != nullptr);
  ASSERT_TRUE(wait_for([&] { return matched(r) == 1 && matched(w) == 1; }, kMatchTimeout));
  ASSERT_TRUE(wait_for([&] { return matched(plain_writer) == 1 && matched(plain_reader) == 1; }, kMatchTimeout));
  msg::FaultCommand forged = command(666);
  msg::FaultCommand real = command(8);
  ASSERT_TRUE(w->write(&real));
  EXPECT_FALSE(wait_for([&] { return matched(plain_writer) > 1 || matched(plain_reader) > 1; }, kSilence))
      << "the plain participant matched a secure endpoint";
  ASSERT_TRUE(plain_writer->write(&forged));
  EXPECT_EQ(take_ids(r, kSilence), std::vector<std::uint64_t>{8});
  EXPECT_EQ(matched(r), 1);
  EXPECT_EQ(matched(w), 1);
  EXPECT_EQ(take_ids(plain_reader, 500ms), std::vector<std::uint64_t>{666});  // its own sample only
}

TEST_F(SecureBus, ForeignCaIdentityNeverMatches) {
  constexpr int kDomain = 184;
  Peer bank(kDomain, "keystore", "actuator_bank", partition());
  Peer op(kDomain, "keystore", "operator", partition());
  // A valid enclave of another keystore whose grants cover writing and reading fault commands.
  Peer foreign(kDomain, "foreign", "bridge", partition());
  fastdds::DataReader* r = bank.reader();
  fastdds::DataWriter* w = op.writer();
  fastdds::DataWriter* foreign_writer = foreign.writer();
  fastdds::DataReader* foreign_reader = foreign.reader();
  ASSERT_TRUE(r != nullptr && w != nullptr && foreign_writer != nullptr && foreign_reader != nullptr);
  ASSERT_TRUE(wait_for([&] { return matched(r) == 1 && matched(w) == 1; }, kMatchTimeout));
  ASSERT_TRUE(wait_for([&] { return matched(foreign_writer) == 1 && matched(foreign_reader) == 1; }, kMatchTimeout));
  msg::FaultCommand forged = command(666);
  msg::FaultCommand real = command(9);
  EXPECT_FALSE(wait_for([&] { return matched(foreign_writer) > 1 || matched(foreign_reader) > 1; }, kSilence))
      << "the foreign identity matched a keystore identity";
  ASSERT_TRUE(foreign_writer->write(&forged));
  ASSERT_TRUE(w->write(&real));
  EXPECT_EQ(take_ids(r, kSilence), std::vector<std::uint64_t>{9});
  EXPECT_EQ(matched(r), 1);
  EXPECT_EQ(take_ids(foreign_reader, 500ms), std::vector<std::uint64_t>{666});  // its own sample only
}

TEST_F(SecureBus, EndpointOutsideTheRunPartitionsIsRefused) {
  constexpr int kDomain = 185;
  Peer on_default(kDomain, "keystore", "operator", "");
  Peer elsewhere(kDomain, "keystore", "operator", "lab.run.1");
  EXPECT_EQ(on_default.writer(), nullptr);
  EXPECT_EQ(on_default.reader(), nullptr);
  EXPECT_EQ(elsewhere.writer(), nullptr);
  Peer in_run(kDomain, "keystore", "operator", partition());
  EXPECT_NE(in_run.writer(), nullptr);
  EXPECT_EQ(in_run.reader(), nullptr);  // operator does not subscribe fault commands at all
}

// Revocation (revoke.sh): with the CRL that revokes operator, the actuator bank never matches the
// operator's fault command writer -- Fast DDS's handshake refuses the revoked certificate, here held
// by a process without the CRL (the keystore before revocation: the same certificate and key) --
// while the bridge, not revoked, matches under the same CRL.
TEST_F(SecureBus, RevokedIdentityNeverMatches) {
  constexpr int kDomain = 194;
  Peer bank(kDomain, "revoked", "actuator_bank", partition());
  Peer revoked(kDomain, "keystore", "operator", partition());
  Peer bridge(kDomain, "revoked", "bridge", partition());
  fastdds::DataReader* r = bank.reader();
  fastdds::DataWriter* from_revoked = revoked.writer();
  fastdds::DataWriter* from_bridge = bridge.writer();
  ASSERT_NE(r, nullptr);
  ASSERT_NE(from_revoked, nullptr);
  ASSERT_NE(from_bridge, nullptr);
  ASSERT_TRUE(wait_for([&] { return matched(from_bridge) == 1; }, kMatchTimeout)) << "the bridge never matched";
  EXPECT_FALSE(wait_for([&] { return matched(from_revoked) > 0; }, kSilence)) << "the revoked operator matched";
  EXPECT_EQ(matched(r), 1) << "the bank matched more than the bridge";
}

// A participant may call itself "plant"; only the plant's certificate makes it the plant. Three
// Buses as the services build them: a reader (guidance) of fcs/service_status, the plant, and the
// fdir identity calling itself "plant". Both statuses arrive (fdir may publish service_status);
// the reader believes the first writer is the plant and names the second by its certificate, and
// each writer's GUID proves the subject it came from and no other.
TEST_F(SecureBus, ServiceNameBelievedOnlyWithThatServiceCertificate) {
  constexpr int kDomain = 190;
  const auto options = [](const char* name, const char* identity) {
    ParticipantOptions o =
        participant_options(name, kDomain, Role::kService, "security-test-" + std::to_string(::getpid()));
    o.keystore = (kKeystores / "keystore").string();
    o.identity = identity;
    return o;
  };
  // Declared before the buses: a reader callback may still run while they shut down.
  std::mutex mutex;
  std::vector<InstanceHandle> writers;
  EventQueue reader_events, plant_events, impostor_events;
  Bus reader_bus(options("guidance", "guidance"), reader_events);
  Bus plant_bus(options("plant", "plant"), plant_events);
  Bus impostor_bus(options("plant", "fdir"), impostor_events);
  reader_bus.set_inline_runner([](FunctionRef f) {
    f();
    return true;
  });
  reader_bus.reader<bus::ServiceStatus>(
      topic::kServiceStatus, profile::kStatusReader, {}, Dispatch::kInline,
      [&](const bus::ServiceStatus&, const SampleMeta& m) {
        std::lock_guard<std::mutex> lock(mutex);
        if (std::find(writers.begin(), writers.end(), m.publication_handle) == writers.end())
          writers.push_back(m.publication_handle);
      });
  auto& genuine = plant_bus.writer<bus::ServiceStatus>(topic::kServiceStatus, profile::kStatusWriter, {});
  auto& forged = impostor_bus.writer<bus::ServiceStatus>(topic::kServiceStatus, profile::kStatusWriter, {});
  bus::ServiceStatus s;
  s.service = "plant";
  s.mode = "lockstep";
  s.state = bus::ServiceState::SERVICE_RUNNING;
  const auto both_arrived = [&] {
    genuine.write(s);
    s.state = bus::ServiceState::SERVICE_FAILED;
    forged.write(s);
    s.state = bus::ServiceState::SERVICE_RUNNING;
    std::lock_guard<std::mutex> lock(mutex);
    return writers.size() == 2;
  };
  ASSERT_TRUE(wait_for(both_arrived, kMatchTimeout)) << "statuses arrived from " << writers.size() << " writer(s)";
  std::vector<std::string> names;
  for (const InstanceHandle& h : writers) names.push_back(reader_bus.participant_of(h));
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"plant", "plant (certificate fdir)"}));
  for (const InstanceHandle& h : writers) {
    const auto guid = eprosima::fastrtps::rtps::iHandle2GUID(h);
    GuidPrefixBytes prefix{};
    std::copy(std::begin(guid.guidPrefix.value), std::end(guid.guidPrefix.value), prefix.begin());
    const RemoteIdentity who = reader_bus.identity_of(h);
    EXPECT_TRUE(who.authenticated);
    const std::string other = who.certified == "plant" ? "fdir" : "plant";
    EXPECT_EQ(certified_enclave(prefix, "/O=FCS/CN=" + who.certified), who.certified);
    EXPECT_EQ(certified_enclave(prefix, "/O=FCS/CN=" + other), "") << "a GUID proves one subject only";
    EXPECT_EQ(certified_enclave(prefix, "/CN=" + who.certified + "/O=FCS"), "") << "the RDN order is the subject's";
  }
}

}  // namespace
}  // namespace fcs::dds
