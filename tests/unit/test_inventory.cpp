// The host inventory (deploy/launch.sh --hosts): where each service runs. The five on one host
// each, controller_standby and fdir optional; every refusal names the file and the key.
#include "fcs/config/inventory.hpp"
#include "fcs/config/loader.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>

namespace fcs::test {
namespace {

std::string write_inventory(const TempDir& dir, const std::string& text) {
  const std::string path = (dir.path() / "hosts.yaml").string();
  std::ofstream(path) << text;
  return path;
}

const char* const kHosts =
    "hosts:\n"
    "  - {name: a, address: 10.0.0.1, services: [plant, guidance]}\n"
    "  - {name: b, address: 10.0.0.2, services: [controller, allocator, SERVICE]}\n"
    "  - {name: c, address: 10.0.0.3, services: [actuator_bank]}\n";

std::string hosts_with(const std::string& service) {
  std::string s = kHosts;
  s.replace(s.find("SERVICE"), 7, service);
  return s;
}

std::string refusal(const std::string& path) {
  try {
    config::load_inventory(path);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Inventory, TheShippedInventoriesPlaceFdirOnTheFlightComputer) {
  for (const char* f : {"netns-three.yaml", "netns-three-discovery-server.yaml"}) {
    const config::Inventory inv = config::load_inventory((config_dir() / "hosts" / f).string());
    ASSERT_EQ(inv.hosts.size(), 3u) << f;
    const auto& services = inv.hosts[1].services;
    EXPECT_NE(std::find(services.begin(), services.end(), "fdir"), services.end()) << f;
  }
}

TEST(Inventory, FdirAndTheStandbyAreOptionalButPlacedOnce) {
  TempDir dir("inventory");
  EXPECT_EQ(refusal(write_inventory(dir, hosts_with("fdir"))), "");
  EXPECT_EQ(refusal(write_inventory(dir, hosts_with("controller_standby"))), "");
  std::string twice = hosts_with("fdir");
  twice.replace(twice.find("[actuator_bank]"), 15, "[actuator_bank, fdir]");
  const std::string path = write_inventory(dir, twice);
  EXPECT_EQ(refusal(path), path + ": key 'hosts[2].services': fdir is placed on two hosts");
}

TEST(Inventory, AnUnknownServiceOrAMissingOneIsRefusedNamingTheKey) {
  TempDir dir("inventory");
  std::string path = write_inventory(dir, hosts_with("fdri"));
  EXPECT_EQ(refusal(path), path +
                               ": key 'hosts[1].services[2]': expected one of plant, guidance, controller, allocator, "
                               "actuator_bank, controller_standby, fdir, got 'fdri'");
  std::string no_bank = hosts_with("fdir");
  no_bank.replace(no_bank.find("[actuator_bank]"), 15, "[]");
  path = write_inventory(dir, no_bank);
  EXPECT_EQ(refusal(path), path + ": key 'hosts': actuator_bank is on no host (every service needs one)");
}

}  // namespace
}  // namespace fcs::test
