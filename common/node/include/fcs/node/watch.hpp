// The watch table of an fdir preset, stepped once per loop step: each watch's field against its
// limit, persistence, staleness and its action's cooldown. What fired (or cleared, or went stale) is
// returned; FdirNode raises the events and applies the reconfigurations.
#pragma once

#include "fcs/node/fields.hpp"
#include "fcs/scenario.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace fcs::node {

struct WatchOutcome {
  enum Kind { kFired, kSuppressed, kCleared, kStale };
  Kind kind = kFired;
  int watch = 0;
  double value = 0.0;  // the field's value this step (kFired, kSuppressed)
};

class WatchTable {
 public:
  WatchTable(std::vector<FdirWatch> watches, std::vector<FdirAction> actions, double step_s);
  // Step k at sim time t_s. A watch whose topic has no sample in `step`, or one older than its
  // stale age, is stale.
  std::vector<WatchOutcome> step(std::int64_t k, double t_s, const WatchedStep& step);
  bool reads(std::string_view topic_name) const;
  // The watches' limits and persistence changed at run time: from the next step on, their counts kept.
  void retune(const std::vector<FdirWatch>& watches);
  const FdirWatch& watch(int i) const { return watches_[static_cast<std::size_t>(i)]; }
  const FdirAction& action_of(int watch) const;
  // "watch NAME: fcs/aircraft_state x[0] = 0.3721 rad > 0.3491 rad for 50 steps"
  std::string describe(const WatchOutcome& o) const;

 private:
  struct State {
    int failing = 0;
    bool fired = false;  // fired in this failing episode
    bool stale = false;
  };
  std::vector<FdirWatch> watches_;
  std::vector<FdirAction> actions_;
  std::vector<State> state_;
  std::vector<std::int64_t> last_fired_;  // per action, -1: never
  double step_s_;
};

}  // namespace fcs::node
