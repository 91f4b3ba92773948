// Every node declares the ports the bus table gives its service, in every mode and run shape: an input
// for each topic the table says the service reads in that run, an output for each topic it produces.
// The service skeleton refuses to start on a mismatch; this holds the two together without DDS.
#include "fcs/node/actuator_bank.hpp"
#include "fcs/node/allocator.hpp"
#include "fcs/node/controller.hpp"
#include "fcs/node/fdir.hpp"
#include "fcs/node/guidance.hpp"
#include "fcs/node/plant.hpp"

#include "node_harness.hpp"

#include <memory>
#include <set>

namespace fcs::test {
namespace {

using Topics = std::set<std::string>;

// What the table gives `service` in a run of `scenario` (status and events are the skeleton's own,
// but a node may read fcs/event).
Topics table_inputs(const std::string& service, const Scenario& scenario, bus::Mode mode, bool standby) {
  Topics t;
  const bus::RunShape shape = node::run_shape(scenario, standby);
  for (const bus::TopicInfo& info : bus::bus_table()) {
    if (std::string(info.name) == bus::topic::kServiceStatus) continue;
    const auto readers = bus::topic_readers(info.name, mode, shape);
    if (std::find(readers.begin(), readers.end(), service) != readers.end()) t.insert(info.name);
  }
  return t;
}

Topics table_outputs(const std::string& service) {
  Topics t;
  for (const bus::TopicInfo& info : bus::bus_table()) {
    const std::string name = info.name;
    if (name == bus::topic::kServiceStatus || name == bus::topic::kEvent) continue;
    if (bus::produced_by(info, service)) t.insert(name);
  }
  return t;
}

Topics inputs_of(const node::LoopNode& n) {
  Topics t;
  for (const node::Ports::Input& i : n.ports().inputs()) EXPECT_TRUE(t.insert(i.topic).second) << i.topic << " twice";
  return t;
}

Topics outputs_of(const node::LoopNode& n) {
  Topics t;
  for (const node::Ports::Output& o : n.ports().outputs()) EXPECT_TRUE(t.insert(o.topic).second) << o.topic;
  return t;
}

std::unique_ptr<node::LoopNode> make_node(const std::string& service, const Scenario& s, bus::Mode mode,
                                          node::NodeIo& io) {
  const node::NodeSettings& settings = shipped_settings();
  if (service == "plant") return std::make_unique<node::PlantNode>(s, mode, settings, io);
  if (service == "guidance") return std::make_unique<node::GuidanceNode>(s, mode, settings, io);
  if (service == "controller" || service == "controller_standby")
    return std::make_unique<node::ControllerNode>(service, s, mode, settings, io);
  if (service == "allocator") return std::make_unique<node::AllocatorNode>(s, mode, settings, io);
  if (service == "actuator_bank") return std::make_unique<node::ActuatorBankNode>(s, mode, settings, io);
  return std::make_unique<node::FdirNode>(s, mode, settings, io);
}

TEST(Ports, EveryNodesPortsAreTheBusTablesEndpointsOfItsServiceInEveryRun) {
  // Plain; reconfiguring from the truth; FDIR reconfiguring from detection; FDIR whose watch table reads
  // aircraft_state; a standby.
  Scenario watching = load("fault-stuck-left-elevon-wls-detected");
  watching.fdir = config::load_fdir((config_dir() / "fdir" / "limit-watches.yaml").string());
  ASSERT_TRUE(node::run_shape(watching, false).fdir_reads_aircraft_state);
  const std::vector<std::pair<Scenario, bool>> runs = {
      {load("paper-deadzone"), false},
      {load("fault-stuck-left-elevon-wls-reconfig"), false},
      {load("fault-stuck-left-elevon-wls-detected"), false},
      {watching, false},
      {load("paper-deadzone"), true},
  };
  for (const auto& [scenario, standby] : runs) {
    for (bus::Mode mode : {bus::Mode::kLockstep, bus::Mode::kRealtime}) {
      std::vector<std::string> services(bus::kServiceNames.begin(), bus::kServiceNames.end());
      if (scenario.fdir.enabled()) services.emplace_back(bus::name::kFdir);
      if (standby) services.emplace_back(bus::name::kControllerStandby);
      for (const std::string& service : services) {
        FakeIo io;
        const std::unique_ptr<node::LoopNode> n = make_node(service, scenario, mode, io);
        const std::string where = service + " in " + scenario.name + " (" + std::string(bus::mode_name(mode)) +
                                  (standby ? ", with a standby)" : ")");
        EXPECT_EQ(inputs_of(*n), table_inputs(service, scenario, mode, standby)) << where;
        EXPECT_EQ(outputs_of(*n), table_outputs(service)) << where;
      }
    }
  }
}

// An input port hands the node the sample it was given, and an output port is the node's publisher.
TEST(Ports, AnInputPortCallsTheNodeAndAnOutputPortIsItsPublisher) {
  const Scenario s = load("paper-deadzone");
  FakeIo io;
  node::GuidanceNode g(s, bus::Mode::kLockstep, shipped_settings(), io);
  std::vector<bus::Reference> out;
  std::function<void(const bus::Reference&)>* publisher = g.ports().output_of<bus::Reference>(bus::topic::kReference);
  ASSERT_NE(publisher, nullptr);
  *publisher = [&](const bus::Reference& r) { out.push_back(r); };
  const node::Ports::Input* in = g.ports().find_input(bus::topic::kAircraftState);
  ASSERT_NE(in, nullptr);
  EXPECT_EQ(in->type, std::type_index(typeid(bus::AircraftState)));
  const bus::AircraftState x = state_sample(s, 0);
  in->on_sample(&x, io.now());
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].step, 0);
  EXPECT_THROW(g.ports().output_of<bus::AircraftState>(bus::topic::kReference), std::logic_error);
  EXPECT_EQ(g.ports().output_of<bus::SurfaceState>(bus::topic::kSurfaceState), nullptr);
}

}  // namespace
}  // namespace fcs::test
