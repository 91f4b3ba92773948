// What fcs-replay decides before and while it republishes a recording: which topics it
// replays, which services it stands in for, in which order and when each sample goes out, and how
// the live services' outputs compare with the recorded ones. No DDS here: tools/fcs-replay wires it
// to participants, so the rules are unit-tested on their own (tests/recording/test_replay.cpp).
#pragma once

#include "fcs/dds/topics.hpp"
#include "fcs/recording/topics.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <queue>
#include <string>
#include <vector>

namespace fcs::recording {

// The participant that republishes what no FCS service published (fault commands from fcs-fault,
// statuses of unknown senders).
inline constexpr const char* kReplayParticipant = "fcs-replay";

// One participant of fcs-replay, named after the service it stands in for: the live services'
// start-up matching (services/skeleton, SPEC §2) expects each loop topic from its producer and each
// of their loop writers to be read by the services SPEC §2 lists, so a stand-in has both.
struct StandIn {
  std::string participant;               // "plant", "controller", ... or kReplayParticipant
  std::vector<const TopicInfo*> writes;  // topics it republishes (service_status: its own statuses)
  std::vector<const TopicInfo*> reads;   // live services' outputs it takes (and compares, with --compare)
};

struct ReplayPlan {
  std::vector<const TopicInfo*> replayed;      // topics republished
  std::vector<const TopicInfo*> live_outputs;  // loop topics the live services publish instead
  std::vector<StandIn> stand_ins;
  std::vector<std::string> warnings;  // inputs of a live service that nothing will publish
};

// live: the services running against the replay ("allocator", ...; may be empty). recorded: the FCS
// topics the file has. requested: --topics (empty: every recorded topic except those a live service
// publishes). Throws std::invalid_argument for an unknown service, a requested topic that is not
// recorded, or a requested topic that a live service publishes.
ReplayPlan plan_replay(const std::vector<std::string>& live, const std::vector<const TopicInfo*>& recorded,
                       const std::vector<const TopicInfo*>& requested, dds::Mode mode);

// Comma-separated service names -> names; throws std::invalid_argument naming an unknown one.
std::vector<std::string> parse_service_list(const std::string& list);

// The service a service_status payload is from ("" when it does not decode).
std::string status_sender(const std::uint8_t* bytes, std::size_t size);
// The step of a loop-topic payload (none when it does not decode or the topic has no step).
std::optional<std::int64_t> loop_step(const TopicInfo& topic, const std::uint8_t* bytes, std::size_t size);
// Two loop-topic payloads decode to equal samples (field by field, doubles bit-exact).
bool same_sample(const TopicInfo& topic, const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b);

// Puts recorded messages back into publication order. fcs-record writes each take of its readers
// topic by topic, so the file is in order only within a topic and within one take. The order used
// is the publish time (the writer's source timestamp, one clock on one host): it is causal, where
// the log (reception) time is not — a sample repaired after a lost datagram is received late.
// A message is released once a later one is `window_ns` newer (or at flush).
struct TimedMessage {
  std::uint64_t time_ns = 0;  // publish time (ns)
  std::uint64_t order = 0;    // position in the file: ties keep file order
  const TopicInfo* topic = nullptr;
  std::vector<std::uint8_t> bytes;
};

class ReorderBuffer {
 public:
  explicit ReorderBuffer(std::uint64_t window_ns) : window_ns_(window_ns) {}
  void push(TimedMessage m);
  // The oldest message, once the buffer holds one `window_ns` newer than it (or always, when flushing).
  std::optional<TimedMessage> pop(bool flush);
  std::size_t size() const { return heap_.size(); }

 private:
  struct Later {
    bool operator()(const TimedMessage& a, const TimedMessage& b) const {
      return a.time_ns != b.time_ns ? a.time_ns > b.time_ns : a.order > b.order;
    }
  };
  std::uint64_t window_ns_;
  std::uint64_t newest_ns_ = 0;
  std::priority_queue<TimedMessage, std::vector<TimedMessage>, Later> heap_;
};

// When a message goes out: the first one released at once, each later one at its publish-time
// offset from it divided by the rate ("recorded timing", --rate R). Messages older than the first
// keep their place in the order and go at once.
class ReplayClock {
 public:
  explicit ReplayClock(double rate) : rate_(rate) {}
  // Seconds after the replay's start at which a message published at `time_ns` is due.
  double due_s(std::uint64_t time_ns);

 private:
  double rate_;
  std::optional<std::uint64_t> first_ns_;
};

// The live services' outputs against the recorded outputs of the same steps (--compare).
class OutputComparison {
 public:
  void expect(const TopicInfo& topic, std::int64_t step, std::vector<std::uint8_t> bytes);
  void received(const TopicInfo& topic, std::int64_t step, std::vector<std::uint8_t> bytes);
  // The replayed inputs covered these steps: a recorded output outside them is not expected.
  void replayed_step(std::int64_t step);

  struct TopicResult {
    std::string topic;
    std::uint64_t expected = 0;  // recorded outputs within the replayed steps
    std::uint64_t received = 0;  // live outputs (first one per step)
    std::uint64_t equal = 0;
    std::uint64_t differ = 0;
    std::uint64_t missing = 0;     // expected, never received
    std::uint64_t unexpected = 0;  // received for a step the recording has no output of
    std::uint64_t repeated = 0;    // a second output for the same step
    std::int64_t first_difference_step = -1;
    bool ok() const { return differ == 0 && missing == 0 && unexpected == 0 && repeated == 0; }
  };
  std::vector<TopicResult> results() const;
  // Every expected output has been received.
  bool complete() const;
  // Every output the recording has of `step` has been received (lockstep replay paces on it).
  bool answered(std::int64_t step) const;

 private:
  struct PerTopic {
    const TopicInfo* topic = nullptr;
    std::map<std::int64_t, std::vector<std::uint8_t>> recorded;
    std::map<std::int64_t, std::vector<std::uint8_t>> live;
    std::uint64_t repeated = 0;
  };
  std::map<std::string, PerTopic> topics_;
  std::optional<std::int64_t> first_step_;
  std::optional<std::int64_t> last_step_;
};

}  // namespace fcs::recording
