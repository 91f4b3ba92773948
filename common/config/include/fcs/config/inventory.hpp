// A host inventory (deploy/launch.sh --hosts FILE, docs/DEPLOY.md): which host runs which service, at
// which address, through which command prefix, and optionally where the discovery server and the
// recorder run. Validated with the file/key/expectation errors of every config file.
#pragma once

#include <string>
#include <vector>

namespace fcs::config {

struct InventoryHost {
  std::string name;                   // e.g. "flight-computer"
  std::string address;                // its IPv4 address (the services' --interface)
  std::string prefix;                 // runs a program there: "ip netns exec NS", "ssh HOST"; "" = here
  std::vector<std::string> services;  // plant, guidance, controller, controller_standby, allocator, actuator_bank, fdir
};

struct Inventory {
  std::vector<InventoryHost> hosts;
  std::string server_host;  // discovery server's host ("" = static peers)
  int server_port = 0;
  std::string recorder_host;  // where fcs-record runs (default: the plant's host)
};

// Loads and checks FILE: every host named once with a distinct IPv4 address, each of the five services
// on exactly one host (controller_standby and fdir optional, at most one host each), server and recorder
// naming hosts of the list.
// Throws ConfigError.
Inventory load_inventory(const std::string& path);

// The launcher's view, one tab-separated line each: "host NAME ADDRESS SERVICE,SERVICE PREFIX" (services
// "-" for none; the prefix last, possibly empty or with spaces),
// "server HOST ADDRESS:PORT" when a discovery server is configured, "recorder HOST".
std::string inventory_table(const Inventory& inventory);

}  // namespace fcs::config
