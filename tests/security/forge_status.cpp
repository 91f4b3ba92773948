// A forger for the security tests: joins the domain with a keystore's identity (KEYSTORE "-": plain
// DDS) as a loop service of run RUN under a participant name of its choosing, and publishes "plant
// FAILED" on fcs/service_status until SECONDS have passed, printing how many readers it reached at
// most; with --announce-only it publishes nothing and only announces itself (run, role, start).
// Once its participant is up (and its writer, when it writes) it prints "forge_status: announcing"
// or "forge_status: writing", which the tests wait for.
//   forge_status KEYSTORE IDENTITY NAME DOMAIN RUN SECONDS [--announce-only]
// Exit 0 after SECONDS; 3 when access control refuses the writer (the message says so); 2 usage.
#include "fcs/dds/bus.hpp"
#include "fcs/dds/event_queue.hpp"
#include "fcs/dds/topics.hpp"

#include <algorithm>
#include <chrono>
#include <iostream>
#include <string>
#include <thread>

int main(int argc, char** argv) {
  using namespace fcs::dds;
  const bool announce_only = argc == 8 && std::string(argv[7]) == "--announce-only";
  if (argc != 7 && !announce_only) {
    std::cerr << "usage: forge_status KEYSTORE IDENTITY NAME DOMAIN RUN SECONDS [--announce-only]\n";
    return 2;
  }
  ParticipantOptions o = participant_options(argv[3], std::stoi(argv[4]), Role::kService, argv[5]);
  if (std::string(argv[1]) != "-") o.keystore = argv[1];
  o.identity = argv[2];
  const double seconds = std::stod(argv[6]);
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  try {
    load_qos_profiles(std::string(FCS_SOURCE_DIR) + "/config/qos/fcs_profiles.xml");
    check_participant_options(o);
    EventQueue events;
    Bus bus(o, events);
    if (announce_only) {
      std::cout << "forge_status: announcing " << o.name << " of run " << o.run << std::endl;
      while (Clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(100));
      events.close();
      return 0;
    }
    Writer<fcs::bus::ServiceStatus>* writer = nullptr;
    try {
      writer = &bus.writer<fcs::bus::ServiceStatus>(topic::kServiceStatus, profile::kStatusWriter, {});
    } catch (const std::exception& e) {
      std::cerr << "forge_status: " << e.what() << "\n";
      return 3;
    }
    // The tests wait for this line before they start the run the forger is to reach.
    std::cout << "forge_status: writing as " << o.name << " of run " << o.run << std::endl;
    fcs::bus::ServiceStatus s;
    s.service = "plant";
    s.mode = "lockstep";
    s.state = fcs::bus::ServiceState::SERVICE_FAILED;
    s.detail = "forged by " + o.enclave() + " as " + o.name;
    int reached = 0;
    std::uint64_t written = 0;
    while (Clock::now() < until) {
      if (writer->write(s)) ++written;
      reached = std::max(reached, writer->matches());
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    std::cout << "forge_status: wrote " << written << " forged plant FAILED statuses as '" << o.name
              << "' with identity " << o.enclave() << "; matched up to " << reached << " readers\n";
    events.close();
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "forge_status: " << e.what() << "\n";
    return 1;
  }
}
