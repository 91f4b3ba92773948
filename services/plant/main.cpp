// fcs-plant: fcs/surface_state (gamma_k) -> PlantNode (RK4, eq. 45-49; the run's conductor) -> fcs/aircraft_state
// (x_{k+1})
//   writes t, x, r, v, u, gamma of every step -> trace.csv, and the run's report -> metrics.json;
//   realtime: each loop latency as measured -> loop_latency.csv
#include "fcs/io/metrics_json.hpp"
#include "fcs/io/trace_csv.hpp"
#include "fcs/node/plant.hpp"
#include "fcs/service/service.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>

namespace fcs::service {
namespace {

class PlantService final : public Service {
 public:
  PlantService(RunContext ctx, EventQueue& events)
      : Service(name::kPlant, std::move(ctx), events), node_(scenario_, mode_, settings_, *this) {
    const std::string& out = ctx_.options.out_dir;
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec) throw std::runtime_error("cannot create output directory " + out + ": " + ec.message());
    trace_ = std::make_unique<io::TraceCsvWriter>(out + "/trace.csv");
    attach(node_);
    node_.write_row = [this](const TraceRow& row) { trace_->write(row); };
    if (mode_ == Mode::kRealtime) {
      latency_ = std::make_unique<io::LoopLatencyCsvWriter>(out + "/loop_latency.csv");
      node_.write_latency = [this](std::int64_t k, double us) { latency_->write(k, us); };
    }
    node_.write_report = [this](const node::RunReport& r) { write_report(r); };
    node_.describe_unmatched = [this] { return bus_.unmatched(); };
  }

  // The trace is complete whatever ends the run.
  void finish(int code, const std::string& detail) override {
    if (trace_) trace_->close();
    if (latency_) latency_->close();
    Service::finish(code, detail);
  }

 private:
  void on_ready() override { node_.on_ready(); }
  void on_peer_status(const bus::ServiceStatus& s) override {
    node_.on_peer_status(s.service, node::peer_status_of(s));
  }
  void on_peer_silent(const std::string& service) override { node_.on_peer_silent(service); }
  std::optional<Clock::time_point> next_wakeup() const override { return node_.next_wakeup(); }
  void on_wakeup(Clock::time_point now) override { node_.on_wakeup(now); }

  void write_report(node::RunReport r) {
    trace_->close();
    if (latency_) latency_->close();
    for (const std::string& line : r.peer_reports) spdlog::info("plant: {}", line);
    spdlog::info("plant final: deadline misses {}, rejected {} ({})", deadline_misses(), rejections().total(),
                 rejections().summary());
    r.metrics.deadline_misses += static_cast<std::int64_t>(deadline_misses());
    const std::string& out = ctx_.options.out_dir;
    io::write_metrics_json(out + "/metrics.json", r.metrics, scenario_.name, r.extra);
    if (mode_ == Mode::kRealtime) {
      spdlog::info("plant: wrote {0}/trace.csv, {0}/metrics.json and {0}/loop_latency.csv", out);
    } else {
      spdlog::info("plant: wrote {0}/trace.csv and {0}/metrics.json", out);
    }
  }

  node::PlantNode node_;
  std::unique_ptr<io::TraceCsvWriter> trace_;
  std::unique_ptr<io::LoopLatencyCsvWriter> latency_;  // realtime
};

}  // namespace
}  // namespace fcs::service

int main(int argc, char** argv) {
  using namespace fcs::service;
  const ServiceInfo info{name::kPlant, "fcs-plant",
                         "the aircraft (RK4, eq. 45-49); conducts the run and writes trace.csv and metrics.json", true};
  return service_main(argc, argv, info, [](RunContext ctx, EventQueue& events) {
    return std::make_unique<PlantService>(std::move(ctx), events);
  });
}
