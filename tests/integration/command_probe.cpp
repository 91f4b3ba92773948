// fcs-test-command-probe: what a reader of fcs/virtual_command receives, and what the allocator makes of it
// (the hot-standby test, test_standby_controller.sh).
//   Joins the domain as participant "command-probe" with the allocator's realtime QoS on
//   fcs/virtual_command (EXCLUSIVE ownership, the loop deadline), so it takes the samples the
//   allocator takes: the primary's, then the standby's once the primary's deadline or liveliness
//   lapses. It also reads fcs/surface_command, which the allocator writes once per virtual command it
//   allocates. Until SIGINT/SIGTERM or --duration-s, then writes one CSV row per sample:
//     topic,received_ns,step,writer,weight_norm,v0,v1,v2
//   (received_ns on the steady clock; writer: the writing participant's name; weight_norm and v
//   only for virtual_command).
#include "fcs/config/loader.hpp"
#include "fcs/config/services.hpp"
#include "fcs/dds/bus.hpp"
#include "fcs/dds/topics.hpp"

#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace fcs::dds {
namespace {

using namespace std::chrono_literals;

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }

struct Row {
  const char* topic;
  std::int64_t received_ns;
  std::int64_t step;
  std::string writer;
  double weight_norm;
  double v[3];
};

int run(int domain, double duration_s, const std::string& out_path) {
  EventQueue events;
  Bus bus(participant_options("command-probe", domain, Role::kTool, kAnyRun), events);
  std::vector<Row> rows;
  rows.reserve(120000);
  std::mutex rows_mutex;
  // Handlers run on the listener thread, at once.
  bus.set_inline_runner([&](FunctionRef f) {
    std::lock_guard<std::mutex> lock(rows_mutex);
    f();
    return true;
  });
  bus.reader<msg::VirtualCommand>(topic::kVirtualCommand, profile::loop_reader(topic::kVirtualCommand, Mode::kRealtime),
                                  {}, Dispatch::kInline, [&](const msg::VirtualCommand& c, const SampleMeta& m) {
                                    rows.push_back(Row{topic::kVirtualCommand,
                                                       to_ns(m.received),
                                                       c.step(),
                                                       bus.participant_of(m.publication_handle),
                                                       c.weight_norm(),
                                                       {c.v()[0], c.v()[1], c.v()[2]}});
                                  });
  bus.reader<msg::SurfaceCommand>(topic::kSurfaceCommand, profile::loop_reader(topic::kSurfaceCommand, Mode::kRealtime),
                                  {}, Dispatch::kInline, [&](const msg::SurfaceCommand& u, const SampleMeta& m) {
                                    rows.push_back(Row{topic::kSurfaceCommand,
                                                       to_ns(m.received),
                                                       u.step(),
                                                       bus.participant_of(m.publication_handle),
                                                       0.0,
                                                       {0.0, 0.0, 0.0}});
                                  });
  std::printf("command-probe: listening on domain %d\n", domain);
  std::fflush(stdout);
  const auto until =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(duration_s));
  while (!g_stop && Clock::now() < until) {
    EventQueue::Event e;
    if (events.pop_until(std::min(until, Clock::now() + 50ms), e)) e();
  }
  bus.shutdown();
  std::ofstream out(out_path);
  out << "topic,received_ns,step,writer,weight_norm,v0,v1,v2\n";
  out.precision(17);
  for (const Row& r : rows) {
    out << r.topic << ',' << r.received_ns << ',' << r.step << ',' << r.writer << ',' << r.weight_norm << ',' << r.v[0]
        << ',' << r.v[1] << ',' << r.v[2] << '\n';
  }
  std::printf("command-probe: %zu samples to %s\n", rows.size(), out_path.c_str());
  return out ? 0 : 1;
}

}  // namespace
}  // namespace fcs::dds

int main(int argc, char** argv) {
  CLI::App app{"fcs-test-command-probe: records fcs/virtual_command and fcs/surface_command arrivals (tests)"};
  int domain = 0;
  double duration_s = 120.0;
  std::string services_config, out;
  app.add_option("--domain", domain)->required();
  app.add_option("--services-config", services_config, "services config (names the QoS profiles)")->required();
  app.add_option("--duration-s", duration_s, "stop after this long (or at SIGINT/SIGTERM)");
  app.add_option("--out", out, "CSV file")->required();
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, fcs::dds::on_stop_signal);
  std::signal(SIGTERM, fcs::dds::on_stop_signal);
  try {
    const auto config = fcs::config::load_services_config(services_config);
    fcs::dds::load_qos_profiles(config.qos_profiles_file);
    return fcs::dds::run(domain, duration_s, out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs-test-command-probe: %s\n", e.what());
    return 2;
  }
}
