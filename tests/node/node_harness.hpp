// A node's world in a test: a fake clock moved by hand, and every log line, state, rejection,
// output, event and finish the node produced, in order.
#pragma once

#include "fcs/config/loader.hpp"
#include "fcs/node/node.hpp"
#include "fcs/node/samples.hpp"
#include "fcs/trace.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

namespace fcs::test {

class FakeIo final : public node::NodeIo {
 public:
  node::TimePoint now() const override { return now_; }
  void advance_ms(double ms) { now_ = node::after_ms(now_, ms); }
  void log(node::LogLevel level, const std::string& text) override { logs.push_back({level, text}); }
  node::ServiceState state() const override { return state_; }
  void set_state(node::ServiceState s, const std::string& detail) override {
    state_ = s;
    states.push_back({s, detail});
  }
  void finish(int code, const std::string& detail) override {
    if (!finished) finished = Finish{code, detail};
  }
  void reject(const char* topic_name, const bus::Verdict& v) override { rejections.push_back({topic_name, v}); }
  void output(std::int64_t step, double, node::TimePoint) override { outputs.push_back(step); }
  void event(const node::EventRecord& e) override { events.push_back(e); }

  // The log lines containing `text`.
  int logged(const std::string& text) const {
    int n = 0;
    for (const auto& l : logs) n += l.text.find(text) != std::string::npos ? 1 : 0;
    return n;
  }
  std::string all_logs() const {
    std::string s;
    for (const auto& l : logs) s += l.text + "\n";
    return s;
  }

  struct Log {
    node::LogLevel level;
    std::string text;
  };
  struct State {
    node::ServiceState state;
    std::string detail;
  };
  struct Rejected {
    std::string topic;
    bus::Verdict verdict;
  };
  struct Finish {
    int code;
    std::string detail;
  };
  std::vector<Log> logs;
  std::vector<State> states;
  std::vector<Rejected> rejections;
  std::vector<std::int64_t> outputs;
  std::vector<node::EventRecord> events;
  std::optional<Finish> finished;

 private:
  node::TimePoint now_ = node::TimePoint(std::chrono::seconds(1000));
  node::ServiceState state_ = node::ServiceState::kRunning;
};

// A virtual command v (roll, pitch, yaw moments) and a reference r that several node tests feed in.
inline AxisVector demand(double roll = 2.0) { return (AxisVector() << roll, -1.0, 0.5).finished(); }
inline AxisVector reference() { return (AxisVector() << 0.05, 0.0, 0.1).finished(); }

inline Scenario load(const std::string& name) { return config::load_scenario(scenario_path(name)); }

inline bus::AircraftState state_sample(const Scenario& s, std::int64_t k, const StateVector& x = StateVector::Zero()) {
  return node::state_sample(k, step_time(k, s.step_s), x);
}

// An array field of a sample as a vector (to compare with the core's).
template <std::size_t N>
Eigen::Matrix<double, static_cast<int>(N), 1> vec(const std::array<double, N>& a) {
  return to_vector<static_cast<int>(N)>(a);
}

}  // namespace fcs::test
