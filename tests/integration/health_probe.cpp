// fcs-test-health-probe: publishes a faulted fcs/surface_health sample for one surface, as the
// actuator_bank would after a fault (test_monitor.sh: a stand-in until fault injection reaches the
// actuator_bank). Republishes every 100 ms for --duration-s, so it stays the latest sample.
#include "fcs/config/services.hpp"
#include "fcs/dds/bus.hpp"
#include "fcs/dds/topics.hpp"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <thread>

int main(int argc, char** argv) {
  using namespace fcs::dds;
  CLI::App app{"fcs-test-health-probe: publish a stuck fault on one surface's fcs/surface_health"};
  int domain = 0;
  std::string services_config;
  std::string surface;
  double duration_s = 5.0;
  app.add_option("--domain", domain, "DDS domain id")->required();
  app.add_option("--services-config", services_config, "services config (names the QoS profiles)")->required();
  app.add_option("--surface", surface, "surface name")->required();
  app.add_option("--duration-s", duration_s, "how long to keep publishing (s)");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto config = fcs::config::load_services_config(services_config);
    load_qos_profiles(config.qos_profiles_file);
    EventQueue events;
    Bus bus(participant_options("health_probe", domain, Role::kTool, kAnyRun), events);
    auto& w = bus.writer<fcs::msg::SurfaceHealth>(topic::kSurfaceHealth, profile::kSurfaceKeyedWriter, {});
    fcs::msg::SurfaceHealth h;
    h.surface(surface);
    h.active_fault(fcs::msg::FAULT_STUCK);
    h.fault_command_id(4242);
    h.effectiveness(1.0);
    h.position_fixed(true);
    h.fixed_position_rad(0.05);
    h.position_rad(0.05);
    h.detail("stuck (injected by fcs-test-health-probe)");
    const auto end =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(duration_s));
    while (Clock::now() < end) {
      if (!w.write(h)) std::fprintf(stderr, "fcs-test-health-probe: write failed\n");
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    bus.shutdown();
    events.close();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs-test-health-probe: %s\n", e.what());
    return 2;
  }
}
