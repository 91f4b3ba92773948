#include "fcs/config/inventory.hpp"

#include "binding.hpp"
#include "fcs/bus/bus_table.hpp"
#include "validate.hpp"
#include "yaml_doc.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>

#include <algorithm>
#include <cctype>

namespace fcs::config {

namespace {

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

const InventoryHost* find_host(const Inventory& inv, const std::string& name) {
  for (const auto& h : inv.hosts)
    if (h.name == name) return &h;
  return nullptr;
}

// Each host and address once and well formed, each service on one host, the five services all placed.
void check_hosts(const detail::Values& v, const Inventory& inv) {
  std::vector<std::string> names, addresses, placed;
  for (std::size_t i = 0; i < inv.hosts.size(); ++i) {
    const InventoryHost& h = inv.hosts[i];
    const std::string at = "hosts[" + std::to_string(i) + "]";
    if (!is_name(h.name)) v.fail(at + ".name", "a name of letters, digits, '-', '_' or '.'");
    if (!is_ipv4(h.address)) v.fail(at + ".address", "an IPv4 address such as 10.0.0.1");
    if (std::find(names.begin(), names.end(), h.name) != names.end())
      v.doc().fail_msg(at + ".name", "host '" + h.name + "' is listed twice");
    if (std::find(addresses.begin(), addresses.end(), h.address) != addresses.end())
      v.doc().fail_msg(at + ".address", h.address + " is the address of another host too");
    names.push_back(h.name);
    addresses.push_back(h.address);
    for (const auto& s : h.services) {
      if (std::find(placed.begin(), placed.end(), s) != placed.end())
        v.doc().fail_msg(at + ".services", s + " is placed on two hosts");
      placed.push_back(s);
    }
  }
  for (std::string_view s : bus::kServiceNames) {
    if (std::find(placed.begin(), placed.end(), s) == placed.end())
      v.doc().fail_msg("hosts", std::string(s) + " is on no host (every service needs one)");
  }
}

}  // namespace

Inventory load_inventory(const std::string& path) {
  const detail::YamlDoc doc(path);
  const detail::Values v = detail::validate(doc, schema::file_schema(schema::FileKind::kHosts));
  Inventory inv = detail::read_as<Inventory>(v);
  check_hosts(v, inv);
  if (v.has("discovery_server.host") && find_host(inv, inv.server_host) == nullptr)
    v.fail("discovery_server.host", "the name of a host of the list");
  if (v.has("recorder")) {
    if (find_host(inv, inv.recorder_host) == nullptr) v.fail("recorder", "the name of a host of the list");
  } else {
    for (const auto& h : inv.hosts)
      if (std::find(h.services.begin(), h.services.end(), bus::name::kPlant) != h.services.end())
        inv.recorder_host = h.name;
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
