// A node's run-time parameters (docs/PARAMETERS.md): the keys its service owns (Scenario::parameters),
// the changes its scenario schedules (parameter_changes) and those fcs/parameter_request brings. A
// request is checked when it arrives (refused on fcs/parameter_ack with the reason, nothing changed)
// and every change is applied at the boundary before its step, all of a step's at once; lockstep
// applies a request at the step it names, realtime at the next step. Each change is an event and
// is acknowledged with its step; the values in force go out on fcs/parameter_value, one per key.
// The node rebuilds what a change tunes from tuned() when at_boundary() says something changed.
#pragma once

#include "fcs/bus/types.hpp"
#include "fcs/node/node.hpp"
#include "fcs/node/ports.hpp"
#include "fcs/scenario.hpp"

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace fcs::node {

// A value as the bus carries it, and back (entries beyond the IDL's bound are not read).
bus::ParameterSetting setting_sample(const TunableValue& v);
TunableValue tunable_value_of(const bus::ParameterSetting& s);

class Tunables {
 public:
  // service: the node's name (a hot standby answers for its twin's keys as "controller_standby").
  Tunables(std::string service, const Scenario& scenario, Mode mode, NodeIo& io);
  std::function<void(const bus::ParameterAck&)> publish_ack;
  std::function<void(const bus::ParameterValue&)> publish_value;
  // Why a change of `key` cannot apply now although the schema accepts it ("" when it can): the
  // node's own state (the allocator while the FDIR's response allocator is in force).
  std::function<std::string(const std::string& key)> veto;

  // fcs/parameter_request (also the requests the transport's value check refused: answered, refused)
  // and the two outputs.
  void declare(Ports& ports);
  // Every key of the service with its value (call once the outputs are connected).
  void start();
  void on_request(const bus::ParameterRequest& r, const std::optional<Verdict>& invalid = std::nullopt);
  // The boundary before step k: every change due applied to tuned(), in order; true when one was.
  bool at_boundary(std::int64_t k);
  const Scenario& tuned() const { return tuned_; }
  // The service's keys in this run.
  std::vector<TunableKey> keys() const;

 private:
  bool owns(const std::string& key) const;
  void refuse(const bus::ParameterRequest& r, const std::string& why, Rejection reason = Rejection::kOutOfRange);
  void ack(const ParameterChange& c, bus::ParameterOutcome outcome, std::int64_t step, const std::string& text);
  void publish_values();
  bool apply(const ParameterChange& c, std::int64_t k);

  std::string service_;
  Scenario tuned_;
  Mode mode_;
  NodeIo& io_;
  std::vector<ParameterChange> scheduled_;  // by step, in arrival order within a step
  std::vector<ParameterChange> next_;       // at the next boundary
  std::set<std::uint64_t> seen_;            // request ids answered (a redelivered one is ignored)
  std::map<std::string, std::pair<std::int64_t, std::uint64_t>> since_;  // key -> step and request in force
  std::int64_t boundary_ = -1;                                           // the last boundary passed
};

}  // namespace fcs::node
