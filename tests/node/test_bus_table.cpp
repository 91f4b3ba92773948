// The bus table: every topic once, each loop topic with one producer and its consumers in each mode,
// the profiles the QoS file defines, and the chain the lockstep loop runs.
#include "fcs/bus/bus_table.hpp"

#include "test_support.hpp"

#include <fstream>
#include <set>
#include <sstream>

namespace fcs::test {
namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(BusTable, EveryTopicOnceWithAProducerAndItsProfilesDefinedInTheQosFile) {
  const std::string qos = read(config_dir() / "qos" / "fcs_profiles.xml");
  const std::string idl = read(source_dir() / "idl" / "fcs.idl");
  std::set<std::string> names;
  for (const bus::TopicInfo& t : bus::bus_table()) {
    EXPECT_TRUE(names.insert(t.name).second) << t.name << " twice";
    EXPECT_FALSE(t.producer.empty()) << t.name;
    for (const char* p : {t.writer_lockstep, t.writer_realtime, t.reader_lockstep, t.reader_realtime}) {
      EXPECT_NE(qos.find(std::string("profile_name=\"") + p + "\""), std::string::npos) << t.name << ": " << p;
    }
    const std::string type = std::string(t.type).substr(std::string("fcs::msg::").size());
    EXPECT_NE(idl.find("struct " + type + " {"), std::string::npos) << t.name << ": " << t.type;
  }
  EXPECT_EQ(names.size(), 13u);
}

TEST(BusTable, LoopTopicsFormTheLockstepChain) {
  using namespace bus;
  // x -> r -> v -> u -> gamma -> x: each loop topic's producer consumes the one before it.
  const std::vector<const char*> chain = {topic::kAircraftState, topic::kReference, topic::kVirtualCommand,
                                          topic::kSurfaceCommand, topic::kSurfaceState};
  for (std::size_t i = 0; i < chain.size(); ++i) {
    const TopicInfo& t = topic_info(chain[i]);
    EXPECT_TRUE(t.loop);
    const std::string_view next_producer = topic_info(chain[(i + 1) % chain.size()]).producer;
    for (Mode m : {Mode::kLockstep, Mode::kRealtime}) {
      const auto& c = t.consumers(m);
      EXPECT_TRUE(std::any_of(c.begin(), c.end(), [&](const Consumer& x) { return x.service == next_producer; }))
          << t.name << " must reach " << next_producer;
    }
  }
  EXPECT_EQ(topic_readers(topic::kAircraftState, Mode::kLockstep),
            (std::vector<std::string>{"guidance", "controller"}));
  EXPECT_EQ(topic_readers(topic::kAircraftState, Mode::kRealtime), (std::vector<std::string>{"guidance", "controller"}))
      << "the bank's fail-safe keeps its own clock";
  EXPECT_EQ(topic_readers(topic::kReference, Mode::kRealtime, RunShape{true, false, false}),
            (std::vector<std::string>{"controller", "controller_standby"}));
  EXPECT_THROW(topic_info("fcs/nothing"), std::invalid_argument);
}

// Who reads what in a run with FDIR: the plant takes the FDIR's events and the bank's surface health
// for metrics.json (so its DDS-Security grants include them), fdir the surface states.
TEST(BusTable, AnFdirRunsPlantReadsTheEventsAndTheSurfaceHealth) {
  using namespace bus;
  RunShape fdir;
  fdir.fdir = true;
  for (Mode m : {Mode::kLockstep, Mode::kRealtime}) {
    EXPECT_EQ(topic_readers(topic::kSurfaceHealth, m, fdir), std::vector<std::string>{"plant"});
    EXPECT_EQ(topic_readers(topic::kEvent, m, fdir), std::vector<std::string>{"plant"});
    EXPECT_TRUE(topic_readers(topic::kSurfaceHealth, m).empty()) << "without fdir: observers only";
  }
  EXPECT_EQ(topic_readers(topic::kSurfaceState, Mode::kRealtime, fdir),
            (std::vector<std::string>{"plant", "allocator", "fdir"}));
  EXPECT_EQ(topic_readers(topic::kSurfaceState, Mode::kLockstep, fdir), (std::vector<std::string>{"plant", "fdir"}))
      << "lockstep: the allocator reads the surface states only for the truth's health";
  fdir.truth_reconfiguration = true;
  EXPECT_EQ(topic_readers(topic::kSurfaceState, Mode::kLockstep, fdir),
            (std::vector<std::string>{"plant", "allocator", "fdir"}));
  EXPECT_TRUE(topic_info(topic::kSurfaceHealth).ever_consumed_by("plant"));
  EXPECT_NE(bus_table_markdown().find("plant (with fdir)"), std::string::npos);
}

TEST(BusTable, OnlyVirtualCommandHasTheExclusiveOwnershipProfiles) {
  for (const bus::TopicInfo& t : bus::bus_table()) {
    const bool exclusive = std::string(t.writer_realtime).find("command") != std::string::npos;
    EXPECT_EQ(exclusive, std::string(t.name) == bus::topic::kVirtualCommand) << t.name;
  }
}

TEST(BusTable, InstanceNamesMatchTheirService) {
  EXPECT_TRUE(bus::is_instance_of("controller", "controller"));
  EXPECT_TRUE(bus::is_instance_of("controller_standby", "controller"));
  EXPECT_FALSE(bus::is_instance_of("controllers", "controller"));
  EXPECT_FALSE(bus::is_instance_of("plant", "controller"));
}

}  // namespace
}  // namespace fcs::test
