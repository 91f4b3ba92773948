#include "fcs/config/inventory.hpp"

#include "yaml_doc.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>

#include <algorithm>
#include <array>
#include <cctype>

namespace fcs::config {

namespace {

// The five every run has, then those only some runs have (a hot standby, FDIR): at most one host each.
constexpr std::array<const char*, 7> kPlaceable = {"plant",         "guidance",           "controller", "allocator",
                                                   "actuator_bank", "controller_standby", "fdir"};
constexpr std::size_t kRequired = 5;

// The rule the services apply to --interface (inet_pton), so an inventory never passes what they refuse.
bool is_ipv4(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

bool is_name(const std::string& s) {
  return !s.empty() && s.size() <= 64 && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) != 0 || c == '-' || c == '_' || c == '.';
  });
}

InventoryHost load_host(const detail::YamlDoc& doc, const YAML::Node& n, const std::string& at) {
  if (!n.IsMap()) doc.fail(at, "a mapping with name, address, services (and prefix)", n);
  doc.only_keys(n, at, {"name", "address", "prefix", "services"});
  InventoryHost h;
  h.name = doc.string(n, at, "name");
  if (!is_name(h.name)) doc.fail(at + ".name", "a name of letters, digits, '-', '_' or '.'", n["name"]);
  h.address = doc.string(n, at, "address");
  if (!is_ipv4(h.address)) doc.fail(at + ".address", "an IPv4 address such as 10.0.0.1", n["address"]);
  if (n["prefix"].IsDefined()) {
    if (!n["prefix"].IsScalar()) doc.fail(at + ".prefix", "a command prefix such as 'ip netns exec fcs1'", n["prefix"]);
    h.prefix = n["prefix"].Scalar();
  }
  const YAML::Node list = doc.child(n, at, "services");
  if (!list.IsSequence()) doc.fail(at + ".services", "a list of service names", list);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = at + ".services[" + std::to_string(i) + "]";
    const YAML::Node s = list[i];
    const bool known = s.IsScalar() && std::find_if(kPlaceable.begin(), kPlaceable.end(),
                                                    [&](const char* p) { return s.Scalar() == p; }) != kPlaceable.end();
    if (!known) {
      doc.fail(key, "one of plant, guidance, controller, allocator, actuator_bank, controller_standby, fdir", s);
    }
    h.services.push_back(s.Scalar());
  }
  return h;
}

const InventoryHost* find_host(const Inventory& inv, const std::string& name) {
  for (const auto& h : inv.hosts)
    if (h.name == name) return &h;
  return nullptr;
}

// Each host and address once, each service on one host, the five services all placed.
void check_placement(const detail::YamlDoc& doc, const Inventory& inv) {
  std::vector<std::string> names, addresses, placed;
  for (std::size_t i = 0; i < inv.hosts.size(); ++i) {
    const InventoryHost& h = inv.hosts[i];
    const std::string at = "hosts[" + std::to_string(i) + "]";
    if (std::find(names.begin(), names.end(), h.name) != names.end())
      doc.fail_msg(at + ".name", "host '" + h.name + "' is listed twice");
    if (std::find(addresses.begin(), addresses.end(), h.address) != addresses.end())
      doc.fail_msg(at + ".address", h.address + " is the address of another host too");
    names.push_back(h.name);
    addresses.push_back(h.address);
    for (const auto& s : h.services) {
      if (std::find(placed.begin(), placed.end(), s) != placed.end())
        doc.fail_msg(at + ".services", s + " is placed on two hosts");
      placed.push_back(s);
    }
  }
  for (std::size_t i = 0; i < kRequired; ++i) {
    if (std::find(placed.begin(), placed.end(), kPlaceable[i]) == placed.end())
      doc.fail_msg("hosts", std::string(kPlaceable[i]) + " is on no host (every service needs one)");
  }
}

}  // namespace

Inventory load_inventory(const std::string& path) {
  const detail::YamlDoc doc(path);
  const YAML::Node& root = doc.root();
  doc.only_keys(root, "", {"hosts", "discovery_server", "recorder"});
  const YAML::Node hosts = doc.child(root, "", "hosts");
  if (!hosts.IsSequence() || hosts.size() == 0) doc.fail("hosts", "a non-empty list of hosts", hosts);
  Inventory inv;
  for (std::size_t i = 0; i < hosts.size(); ++i)
    inv.hosts.push_back(load_host(doc, hosts[i], "hosts[" + std::to_string(i) + "]"));
  check_placement(doc, inv);
  if (root["discovery_server"].IsDefined()) {
    const YAML::Node ds = doc.mapping(root, "", "discovery_server");
    doc.only_keys(ds, "discovery_server", {"host", "port"});
    inv.server_host = doc.string(ds, "discovery_server", "host");
    if (find_host(inv, inv.server_host) == nullptr)
      doc.fail("discovery_server.host", "the name of a host of the list", ds["host"]);
    inv.server_port = doc.integer(ds, "discovery_server", "port", 1, 65535);
  }
  if (root["recorder"].IsDefined()) {
    inv.recorder_host = doc.string(root, "", "recorder");
    if (find_host(inv, inv.recorder_host) == nullptr)
      doc.fail("recorder", "the name of a host of the list", root["recorder"]);
  } else {
    for (const auto& h : inv.hosts)
      if (std::find(h.services.begin(), h.services.end(), "plant") != h.services.end()) inv.recorder_host = h.name;
  }
  return inv;
}

std::string inventory_table(const Inventory& inv) {
  std::string out;
  for (const auto& h : inv.hosts) {
    std::string services;
    for (const auto& s : h.services) services += (services.empty() ? "" : ",") + s;
    out += "host\t" + h.name + "\t" + h.address + "\t" + (services.empty() ? "-" : services) + "\t" + h.prefix + "\n";
  }
  if (!inv.server_host.empty()) {
    out += "server\t" + inv.server_host + "\t" + find_host(inv, inv.server_host)->address + ":" +
           std::to_string(inv.server_port) + "\n";
  }
  out += "recorder\t" + inv.recorder_host + "\n";
  return out;
}

}  // namespace fcs::config
