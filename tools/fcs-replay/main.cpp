// fcs-replay: republishes an MCAP recording of the FCS bus (fcs-record) with its recorded timing, so
// that live services, fcs-monitor or fcs-record run against it.
//
//   fcs-replay FILE.mcap [--domain N] [--rate R] [--topics LIST] [--start-s S] [--end-s E] [--run ID]
//              [--live SERVICES] [--compare] [--mode lockstep|realtime] [--settle-s S]
//              [--services-config FILE] [--quiet]
//
// Every sample goes out as the exact recorded CDR payload (a raw-bytes TopicDataType), in the order
// and with the spacing of the recorded publish times (the writers' source timestamps; see
// ReorderBuffer), divided by --rate. --start-s/--end-s select by log time, relative to the
// recording's first message (the time axis of MCAP tools).
//
// fcs-replay stands in for the services that are not live (plan_replay in tools/recording): one
// participant per service, named after it, publishing what that service published in the recording,
// and — for the services given with --live — reading the live services' loop outputs the way the
// missing services would, so the live services' start-up matching completes as in the full loop.
// It waits for the live services' readers before the first sample (at most match_timeout_s of the
// services config). Topics a live service publishes are not replayed, and neither are the live
// services' own recorded statuses. --compare checks each live output against the recorded output of
// the same step (decoded, field by field): the outputs of the replayed steps must all arrive, equal.
// In lockstep mode with --live, each step's inputs wait for the live services' answer to the
// previous step (as the plant paces the full loop): --rate is then an upper bound on the speed.
//
// Exit status: 0 replayed (and, with --compare, every output equal); 1 cannot replay (not an MCAP
// file, DDS error); 2 usage; 3 the file is damaged: everything before the damage was replayed, the
// damage is reported; 4 --compare found outputs that differ or are missing; 5 the live services'
// readers did not match within match_timeout_s, or (lockstep) did not answer a step within
// lockstep_step_timeout_ms; 130 interrupted.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "fcs/cli.hpp"
#include "fcs/config/services.hpp"
#include "fcs/dds/bus.hpp"
#include "fcs/dds/raw.hpp"
#include "fcs/dds/topics.hpp"
#include "fcs/mcap/reader.hpp"
#include "fcs/recording/replay.hpp"
#include "fcs/recording/topics.hpp"

namespace {

using fcs::dds::RawSample;
using fcs::recording::TopicInfo;
using Clock = std::chrono::steady_clock;

namespace exit_code {
constexpr int kOk = 0;
constexpr int kFailed = 1;
constexpr int kUsage = 2;
constexpr int kDamaged = 3;
constexpr int kCompareFailed = 4;
constexpr int kNotAnswered = 5;  // the live services' readers did not match, or (lockstep) a step got no answer
}  // namespace exit_code

// fcs-record writes each take of its readers topic by topic, at most one pump period (50 ms) of
// samples at a time; one second of reordering covers a recorder that lost the CPU for a while.
constexpr std::uint64_t kReorderWindowNs = 1'000'000'000;

std::atomic<int> g_signal{0};
extern "C" void on_signal(int s) { g_signal.store(s); }

struct Interrupted {};
struct Stalled {
  std::int64_t step;  // the live services did not answer it in time
};

// One stand-in participant with its writers and readers.
class Participant {
 public:
  Participant(const fcs::dds::ParticipantOptions& p, fcs::dds::Mode mode, fcs::recording::OutputComparison* compare,
              std::mutex* compare_mutex, std::condition_variable* compare_changed)
      : name_(p.name),
        mode_(mode),
        compare_(compare),
        compare_mutex_(compare_mutex),
        compare_changed_(compare_changed),
        bus_(p, events_) {
    events_.close();  // the bus's match and discovery notices are not acted on: dropped
  }

  ~Participant() {
    bus_.shutdown();  // no reader handler runs afterwards
  }
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  void add_writer(const TopicInfo& t) {
    namespace profile = fcs::dds::profile;
    // The keyed state topics as their own writers publish them; the others paced for a replay.
    const char* profile_name =
        t.keyed ? fcs::bus::topic_info(t.name).writer_profile(mode_) : profile::replay_writer(t.name, mode_);
    writers_[t.name] = &bus_.raw_writer(t.name.c_str(), profile_name, {});
  }

  // `collect`: this reader's samples go to the comparison (one reader per live output topic does);
  // the others' are taken and dropped, so that their keep-all histories never hold a writer back.
  void add_reader(const TopicInfo& t, bool collect) {
    const TopicInfo* topic = &t;
    auto handler = [this, topic, collect](const RawSample& sample, const fcs::dds::RawSampleInfo&) {
      if (!collect) return;
      const auto step = fcs::recording::loop_step(*topic, sample.bytes.data(), sample.bytes.size());
      if (!step) return;
      {
        std::lock_guard<std::mutex> lock(*compare_mutex_);
        compare_->received(*topic, *step, sample.bytes);
      }
      compare_changed_->notify_all();
    };
    readers_[&bus_.raw_reader(t.name.c_str(), fcs::dds::profile::recorder_reader(t.name), {}, handler)] = &t;
  }

  fcs::dds::RawWriter* writer(const std::string& topic_name) const {
    const auto it = writers_.find(topic_name);
    return it == writers_.end() ? nullptr : it->second;
  }
  const std::map<std::string, fcs::dds::RawWriter*>& writers() const { return writers_; }
  const std::map<fcs::dds::RawReader*, const TopicInfo*>& readers() const { return readers_; }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  fcs::dds::Mode mode_;
  fcs::recording::OutputComparison* compare_;
  std::mutex* compare_mutex_;
  std::condition_variable* compare_changed_;
  fcs::dds::EventQueue events_;
  fcs::dds::Bus bus_;
  std::map<std::string, fcs::dds::RawWriter*> writers_;
  std::map<fcs::dds::RawReader*, const TopicInfo*> readers_;
};

std::string join(const std::vector<const TopicInfo*>& v) {
  std::string s;
  for (const auto* t : v) s += (s.empty() ? "" : ", ") + t->name;
  return s.empty() ? "-" : s;
}

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

struct Options {
  std::string file;
  int domain = -1;
  double rate = 1.0;
  std::string topic_list;
  std::string live_list;
  double start_s = 0.0;
  double end_s = -1.0;
  bool compare = false;
  std::string mode_name = "lockstep";
  double settle_s = 2.0;
  std::string services_config = FCS_DEFAULT_SERVICES_CONFIG;
  bool quiet = false;
  fcs::dds::Mode mode = fcs::dds::Mode::kLockstep;
  // The stand-ins join this run (--run, FCS_RUN; default: DDS's default partition), named per service.
  fcs::dds::ParticipantOptions participant = fcs::dds::participant_options("", 0, fcs::dds::Role::kTool);
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("file", o.file, "MCAP file written by fcs-record")->required();
  app.add_option("--domain", o.domain, "DDS domain id (default: default_domain_id of the services config)")
      ->check(CLI::Range(0, 232));
  app.add_option("--rate", o.rate, "replay speed: 1 = recorded timing, 2 = twice as fast")->check(CLI::PositiveNumber);
  app.add_option("--topics", o.topic_list,
                 "comma-separated topics to replay (default: every recorded topic not "
                 "published by a --live service)");
  app.add_option("--start-s", o.start_s, "replay from this many seconds after the recording's first message")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--end-s", o.end_s, "and up to this many (default: the end)")->check(CLI::NonNegativeNumber);
  app.add_option("--live", o.live_list,
                 "services running live against the replay (e.g. allocator): their topics are "
                 "not replayed, fcs-replay reads their outputs as the missing services would");
  app.add_flag("--compare", o.compare, "check the --live services' outputs against the recorded ones, step by step");
  app.add_option("--mode", o.mode_name, "the live services' mode (which QoS profiles and readers they have)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--settle-s", o.settle_s,
                 "--compare: wait this long after the last sample for outputs still on the way")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--services-config", o.services_config, "services config (QoS profile file, match_timeout_s)");
  app.add_flag("-q,--quiet", o.quiet, "no progress line");
  fcs::dds::add_network_options(app, o.participant);
  // Not offered: fcs-replay has no identity of its own, and its stand-ins would act as the services.
  // Kept only to refuse it, and FCS_KEYSTORE, with the reason (options_consistent).
  app.get_option("--keystore")->group("");
}

// The option combinations CLI11 does not check; prints the first one that is wrong.
bool options_consistent(const Options& o) {
  if (o.participant.secure()) {
    std::cerr << "fcs-replay: --keystore (FCS_KEYSTORE) " << o.participant.keystore
              << ": fcs-replay does not join a secured bus: it has no identity of its own, and its stand-ins "
                 "would act as the services (docs/SECURITY.md); unset FCS_KEYSTORE or replay on a plain domain\n";
    return false;
  }
  try {
    fcs::dds::check_participant_options(o.participant);
  } catch (const std::exception& e) {
    std::cerr << "fcs-replay: " << e.what() << "\n";
    return false;
  }
  if (o.end_s >= 0 && o.end_s < o.start_s) {
    std::cerr << "fcs-replay: --end-s " << o.end_s << " is before --start-s " << o.start_s << "\n";
    return false;
  }
  if (o.compare && o.live_list.empty()) {
    std::cerr << "fcs-replay: --compare needs --live SERVICES (whose outputs to compare)\n";
    return false;
  }
  return true;
}

// The FCS topics the file has (from the summary; a file without one is scanned once).
struct RecordedTopics {
  std::vector<const TopicInfo*> topics;  // sorted
  std::map<std::uint16_t, const TopicInfo*> channel_topic;
};

RecordedTopics recorded_topics(fcs::mcap::Reader& reader) {
  RecordedTopics r;
  const auto note_channels = [&] {
    for (const auto& [id, ch] : reader.channels()) {
      const TopicInfo* t = fcs::recording::find_topic(ch.topic);
      if (t == nullptr || ch.message_encoding != "cdr") continue;
      r.channel_topic[id] = t;
      if (std::find(r.topics.begin(), r.topics.end(), t) == r.topics.end()) r.topics.push_back(t);
    }
  };
  note_channels();
  if (!reader.indexed()) {
    reader.read([](const fcs::mcap::Message&) {});
    note_channels();
  }
  std::sort(r.topics.begin(), r.topics.end());
  return r;
}

// The replay plan for the options; prints why there is none (a usage error) and returns nullopt.
std::optional<fcs::recording::ReplayPlan> make_plan(const Options& o, const std::vector<std::string>& live,
                                                    const std::vector<const TopicInfo*>& recorded) {
  fcs::recording::ReplayPlan plan;
  try {
    const auto requested =
        o.topic_list.empty() ? std::vector<const TopicInfo*>{} : fcs::recording::parse_topic_list(o.topic_list);
    plan = fcs::recording::plan_replay(live, recorded, requested, o.mode);
  } catch (const std::invalid_argument& e) {
    std::cerr << "fcs-replay: " << o.file << ": " << e.what() << "\n";
    return std::nullopt;
  }
  if (plan.replayed.empty()) {
    std::cerr << "fcs-replay: " << o.file << ": nothing to replay (recorded: " << join(recorded) << ")\n";
    return std::nullopt;
  }
  for (const auto& w : plan.warnings) std::cerr << "fcs-replay: warning: " << w << "\n";
  return plan;
}

// The comparison of the live outputs, shared by the replay thread and the stand-ins' readers.
struct SharedComparison {
  fcs::recording::OutputComparison comparison;
  std::mutex mutex;
  std::condition_variable changed;
};

struct StandIns {
  std::vector<std::unique_ptr<Participant>> participants;
  std::map<std::string, Participant*> by_name;       // stand-in participant -> it
  std::map<std::string, Participant*> publisher_of;  // topic (but service_status) -> its stand-in
};

StandIns make_stand_ins(const fcs::recording::ReplayPlan& plan, const fcs::dds::ParticipantOptions& base,
                        fcs::dds::Mode mode, SharedComparison& shared) {
  StandIns s;
  std::set<const TopicInfo*> collected;  // live output topics with a collecting reader
  for (const auto& stand_in : plan.stand_ins) {
    fcs::dds::ParticipantOptions options = base;
    options.name = stand_in.participant;
    fcs::dds::check_participant_options(options);  // its enclave, with a keystore
    auto p = std::make_unique<Participant>(options, mode, &shared.comparison, &shared.mutex, &shared.changed);
    for (const TopicInfo* t : stand_in.writes) p->add_writer(*t);
    for (const TopicInfo* t : stand_in.reads) p->add_reader(*t, collected.insert(t).second);
    std::cerr << "fcs-replay: as " << stand_in.participant << ": publishes " << join(stand_in.writes) << "; reads "
              << join(stand_in.reads) << "\n";
    s.by_name[stand_in.participant] = p.get();
    for (const TopicInfo* t : stand_in.writes)
      if (t->name != fcs::dds::topic::kServiceStatus) s.publisher_of[t->name] = p.get();
    s.participants.push_back(std::move(p));
  }
  return s;
}

// What the live services have not matched yet: each stand-in loop writer must be matched by every
// live service that reads its topic, each stand-in reader by its live writer. Empty when all have.
std::string unmatched(const StandIns& stand_ins, const std::vector<std::string>& live, fcs::dds::Mode mode) {
  std::string waiting;
  for (const auto& p : stand_ins.participants) {
    for (const auto& [topic_name, w] : p->writers()) {
      const TopicInfo* t = fcs::recording::find_topic(topic_name);
      if (t->keyed) continue;
      const auto readers = fcs::dds::topic_readers(topic_name, mode);
      const auto want = std::count_if(live.begin(), live.end(), [&](const std::string& l) {
        return std::find(readers.begin(), readers.end(), l) != readers.end();
      });
      if (w->matches() < want)
        waiting += " " + topic_name + " (" + p->name() + " writer: " + std::to_string(w->matches()) + " of " +
                   std::to_string(want) + " live readers)";
    }
    for (const auto& [r, t] : p->readers()) {
      if (r->matches() < 1) waiting += " " + t->name + " (" + p->name() + " reader: no live writer)";
    }
  }
  return waiting;
}

// Waits until the live services have matched the stand-ins (or a signal came); false after
// match_timeout_s, with what was still missing printed.
bool wait_for_live_match(const StandIns& stand_ins, const std::vector<std::string>& live, fcs::dds::Mode mode,
                         double match_timeout_s) {
  const auto deadline = Clock::now() + seconds(match_timeout_s);
  for (;;) {
    const std::string waiting = unmatched(stand_ins, live, mode);
    if (waiting.empty() || g_signal.load() != 0) return true;
    if (Clock::now() >= deadline) {
      std::cerr << "fcs-replay: the live services did not match within " << match_timeout_s << " s:" << waiting << "\n";
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// Republishes the recording's selected messages in publish-time order with the recorded spacing.
class Replayer {
 public:
  Replayer(const Options& o, const fcs::config::ServicesConfig& config, const fcs::recording::ReplayPlan& plan,
           const std::vector<std::string>& live, const StandIns& stand_ins, SharedComparison& shared)
      : o_(o),
        plan_(plan),
        live_(live),
        stand_ins_(stand_ins),
        shared_(shared),
        clock_(o.rate),
        status_period_(std::chrono::milliseconds(static_cast<int>(config.status_period_ms))),
        // Lockstep with live services: a step's inputs go out only once the live services have
        // answered the previous step (as the plant paces the full loop), so a fast replay cannot
        // overrun their readers and their step gates see every step in order; --rate only bounds
        // the speed then.
        paced_by_live_(o.mode == fcs::dds::Mode::kLockstep && !live.empty()),
        step_timeout_(std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double, std::milli>(config.lockstep_step_timeout_ms))),
        tty_(!o.quiet && ::isatty(STDERR_FILENO) == 1) {}

  // Reads the file and sends what the plan replays. Throws Interrupted or Stalled.
  fcs::mcap::ReadResult run(fcs::mcap::Reader& reader, const RecordedTopics& recorded) {
    // Recording start: the summary's first log time, else the first message's.
    if (reader.statistics() && reader.statistics()->message_count > 0)
      recording_start_ = reader.statistics()->message_start_time;
    t0_ = Clock::now();
    next_liveliness_ = t0_;
    last_progress_ = t0_;
    const fcs::mcap::ReadResult result = reader.read([&](const fcs::mcap::Message& msg) {
      const auto it = recorded.channel_topic.find(msg.channel->id);
      if (it != recorded.channel_topic.end()) on_message(msg, *it->second);
    });
    while (auto m = buffer_.pop(true)) send(*m);
    return result;
  }

  // Wait until every writer's samples are acknowledged, so the readers have the last ones before
  // the participants go.
  void drain() const {
    for (const auto& p : stand_ins_.participants)
      for (const auto& [topic_name, w] : p->writers()) w->wait_for_acknowledgments(std::chrono::seconds(2));
  }

  // Prints the counts; kFailed when some sample could not be written, else kOk.
  int report() const {
    std::fprintf(stderr, "fcs-replay: %llu samples replayed in %.1f s\n", static_cast<unsigned long long>(published_),
                 std::chrono::duration<double>(Clock::now() - t0_).count());
    for (const auto& [topic_name, n] : per_topic_)
      std::fprintf(stderr, "  %-22s %8llu\n", topic_name.c_str(), static_cast<unsigned long long>(n));
    if (skipped_live_status_ > 0)
      std::fprintf(stderr, "  (%llu recorded statuses of the live services not replayed)\n",
                   static_cast<unsigned long long>(skipped_live_status_));
    if (write_failures_ > 0) {
      std::fprintf(stderr, "fcs-replay: %llu samples could not be written\n",
                   static_cast<unsigned long long>(write_failures_));
      return exit_code::kFailed;
    }
    return exit_code::kOk;
  }

  bool tty() const { return tty_; }

 private:
  bool replayed(const TopicInfo* t) const {
    return std::find(plan_.replayed.begin(), plan_.replayed.end(), t) != plan_.replayed.end();
  }
  bool is_live_output(const TopicInfo* t) const {
    return std::find(plan_.live_outputs.begin(), plan_.live_outputs.end(), t) != plan_.live_outputs.end();
  }

  // One message of the file: within --start-s/--end-s, a live output becomes an expected output
  // (--compare), a replayed topic's sample goes through the reorder buffer.
  void on_message(const fcs::mcap::Message& msg, const TopicInfo& t) {
    if (!recording_start_) recording_start_ = msg.log_time;
    const double at_s =
        msg.log_time > *recording_start_ ? static_cast<double>(msg.log_time - *recording_start_) * 1e-9 : 0.0;
    if (at_s < o_.start_s || (o_.end_s >= 0 && at_s > o_.end_s)) return;
    if (o_.compare && is_live_output(&t)) {
      if (const auto step = fcs::recording::loop_step(t, msg.data, msg.size)) {
        std::lock_guard<std::mutex> lock(shared_.mutex);
        shared_.comparison.expect(t, *step, std::vector<std::uint8_t>(msg.data, msg.data + msg.size));
      }
      return;
    }
    if (!replayed(&t)) return;
    if (!t.keyed) {
      if (const auto step = fcs::recording::loop_step(t, msg.data, msg.size)) {
        std::lock_guard<std::mutex> lock(shared_.mutex);
        shared_.comparison.replayed_step(*step);
      }
    }
    buffer_.push({msg.publish_time, order_++, &t, std::vector<std::uint8_t>(msg.data, msg.data + msg.size)});
    while (auto m = buffer_.pop(false)) send(*m);
  }

  void assert_liveliness() const {
    for (const auto& p : stand_ins_.participants)
      if (auto* w = p->writer(fcs::dds::topic::kServiceStatus)) w->assert_liveliness();
  }

  // Sleeps until `due` (steady clock), keeping the stand-ins' status liveliness asserted.
  void wait_until(Clock::time_point due) {
    for (;;) {
      if (g_signal.load() != 0) throw Interrupted{};
      const auto now = Clock::now();
      if (now >= next_liveliness_) {
        assert_liveliness();
        next_liveliness_ = now + status_period_;
      }
      if (now >= due) return;
      std::this_thread::sleep_until(std::min(due, next_liveliness_));
    }
  }

  // Waits until the live services have answered `step`; throws Stalled after lockstep_step_timeout_ms.
  void wait_for_answer(std::int64_t step) {
    if (step <= answered_up_to_) return;
    const auto give_up = Clock::now() + step_timeout_;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(shared_.mutex);
        if (shared_.changed.wait_until(lock, std::min(give_up, next_liveliness_),
                                       [&] { return shared_.comparison.answered(step); }))
          break;
      }
      if (Clock::now() >= give_up) throw Stalled{step};
      wait_until(Clock::now());  // signals and status liveliness
    }
    answered_up_to_ = step;
  }

  // The stand-in that publishes `m`: a status goes out from the participant of the service that sent
  // it (nullptr: a live service's own status, not replayed).
  Participant* sender(const fcs::recording::TimedMessage& m) const {
    if (m.topic->name != fcs::dds::topic::kServiceStatus) return stand_ins_.publisher_of.at(m.topic->name);
    const std::string from = fcs::recording::status_sender(m.bytes.data(), m.bytes.size());
    if (std::find(live_.begin(), live_.end(), from) != live_.end()) return nullptr;
    const auto it = stand_ins_.by_name.find(from);
    return it != stand_ins_.by_name.end() && it->second->writer(m.topic->name)
               ? it->second
               : stand_ins_.by_name.at(fcs::recording::kReplayParticipant);
  }

  void send(fcs::recording::TimedMessage& m) {
    wait_until(t0_ + seconds(clock_.due_s(m.time_ns)));
    if (paced_by_live_ && !m.topic->keyed) {
      if (const auto step = fcs::recording::loop_step(*m.topic, m.bytes.data(), m.bytes.size()))
        wait_for_answer(*step - 1);
    }
    Participant* p = sender(m);
    if (p == nullptr) {
      ++skipped_live_status_;
      return;
    }
    RawSample sample{std::move(m.bytes), {}};
    if (!p->writer(m.topic->name)->write(sample)) {
      ++write_failures_;
      std::cerr << "fcs-replay: writing a " << m.topic->name << " sample failed (no reader took it within 1 s)\n";
      return;
    }
    ++published_;
    ++per_topic_[m.topic->name];
    if (tty_ && Clock::now() - last_progress_ >= std::chrono::milliseconds(500)) {
      std::fprintf(stderr, "\rfcs-replay: %llu samples, %.1f s   ", static_cast<unsigned long long>(published_),
                   std::chrono::duration<double>(Clock::now() - t0_).count());
      last_progress_ = Clock::now();
    }
  }

  const Options& o_;
  const fcs::recording::ReplayPlan& plan_;
  const std::vector<std::string>& live_;
  const StandIns& stand_ins_;
  SharedComparison& shared_;
  fcs::recording::ReorderBuffer buffer_{kReorderWindowNs};
  fcs::recording::ReplayClock clock_;
  const Clock::duration status_period_;
  const bool paced_by_live_;
  const Clock::duration step_timeout_;
  const bool tty_;
  std::optional<std::uint64_t> recording_start_;
  Clock::time_point t0_;
  Clock::time_point next_liveliness_;
  Clock::time_point last_progress_;
  std::int64_t answered_up_to_ = -1;
  std::uint64_t order_ = 0;
  std::uint64_t published_ = 0;
  std::uint64_t skipped_live_status_ = 0;
  std::uint64_t write_failures_ = 0;
  std::map<std::string, std::uint64_t> per_topic_;
};

// --compare, after the replay: waits up to --settle-s for outputs still on the way, then prints
// each live output topic's counts. kCompareFailed when one differs, misses or has none, else kOk.
int settle_and_compare(SharedComparison& shared, double settle_s) {
  const auto settle_until = Clock::now() + seconds(settle_s);
  while (Clock::now() < settle_until && g_signal.load() == 0) {
    {
      std::lock_guard<std::mutex> lock(shared.mutex);
      if (shared.comparison.complete()) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::lock_guard<std::mutex> lock(shared.mutex);
  int code = exit_code::kOk;
  for (const auto& r : shared.comparison.results()) {
    std::fprintf(stderr,
                 "fcs-replay: compare %s: %llu recorded outputs of the replayed steps, %llu received, %llu equal, "
                 "%llu differ, %llu missing, %llu for unrecorded steps, %llu repeated",
                 r.topic.c_str(), static_cast<unsigned long long>(r.expected),
                 static_cast<unsigned long long>(r.received), static_cast<unsigned long long>(r.equal),
                 static_cast<unsigned long long>(r.differ), static_cast<unsigned long long>(r.missing),
                 static_cast<unsigned long long>(r.unexpected), static_cast<unsigned long long>(r.repeated));
    if (r.first_difference_step >= 0)
      std::fprintf(stderr, " (first difference at step %lld)", static_cast<long long>(r.first_difference_step));
    std::fprintf(stderr, "\n");
    if (!r.ok() || r.expected == 0) code = exit_code::kCompareFailed;
  }
  if (shared.comparison.results().empty()) {
    std::fprintf(stderr, "fcs-replay: compare: the recording has no output of the live services to compare\n");
    code = exit_code::kCompareFailed;
  }
  return code;
}

// Joins the bus as the stand-ins, waits for the live services, replays and reports: the exit status.
int replay(Options& o, fcs::mcap::Reader& reader, const RecordedTopics& recorded,
           const fcs::recording::ReplayPlan& plan, const std::vector<std::string>& live) {
  const fcs::config::ServicesConfig config = fcs::recording::join_bus_config(o.services_config, o.domain);

  SharedComparison shared;
  o.participant.domain_id = o.domain;
  const StandIns stand_ins = make_stand_ins(plan, o.participant, o.mode, shared);
  std::cerr << "fcs-replay: " << o.file << " on domain " << o.domain << " at rate " << o.rate
            << (live.empty() ? std::string() : ", live: " + o.live_list) << "\n";
  if (!live.empty() && !wait_for_live_match(stand_ins, live, o.mode, config.match_timeout_s))
    return exit_code::kNotAnswered;

  Replayer replayer(o, config, plan, live, stand_ins, shared);
  fcs::mcap::ReadResult result;
  int code = exit_code::kOk;
  try {
    result = replayer.run(reader, recorded);
  } catch (const Interrupted&) {
    code = 128 + g_signal.load();
    std::cerr << "\nfcs-replay: interrupted\n";
  } catch (const Stalled& s) {
    code = exit_code::kNotAnswered;
    std::cerr << "\nfcs-replay: the live " << o.live_list << " did not answer step " << s.step << " within "
              << config.lockstep_step_timeout_ms << " ms (lockstep_step_timeout_ms): stopped the replay there\n";
  }
  if (replayer.tty()) std::fprintf(stderr, "\n");
  replayer.drain();

  const int written = replayer.report();
  if (code == exit_code::kOk) code = written;
  if (!result.ok()) {
    std::cerr << "fcs-replay: " << result.describe() << "\n"
              << "fcs-replay: replayed everything before the damage\n";
    if (code == exit_code::kOk) code = exit_code::kDamaged;
  }
  if (o.compare && code == exit_code::kOk) code = settle_and_compare(shared, o.settle_s);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fcs-replay: republish an MCAP recording of the FCS bus with its recorded timing"};
  Options o;
  add_options(app, o);
  if (const auto code = fcs::tools::parse_command_line(app, argc, argv, "fcs-replay")) return *code;
  o.mode = o.mode_name == "realtime" ? fcs::dds::Mode::kRealtime : fcs::dds::Mode::kLockstep;
  if (!options_consistent(o)) return exit_code::kUsage;

  std::unique_ptr<fcs::mcap::Reader> reader;
  try {
    reader = std::make_unique<fcs::mcap::Reader>(o.file);
  } catch (const fcs::mcap::ReadError& e) {
    std::cerr << "fcs-replay: " << e.what() << "\n";
    return exit_code::kFailed;
  }
  const RecordedTopics recorded = recorded_topics(*reader);

  std::vector<std::string> live;
  try {
    live = fcs::recording::parse_service_list(o.live_list);
  } catch (const std::invalid_argument& e) {
    std::cerr << "fcs-replay: " << o.file << ": " << e.what() << "\n";
    return exit_code::kUsage;
  }
  const auto plan = make_plan(o, live, recorded.topics);
  if (!plan) return exit_code::kUsage;

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    return replay(o, *reader, recorded, *plan, live);
  } catch (const fcs::config::ConfigError& e) {
    std::cerr << "fcs-replay: " << e.what() << "\n";  // the services config or the QoS profiles
    return exit_code::kUsage;
  } catch (const std::exception& e) {
    std::cerr << "fcs-replay: " << e.what() << "\n";
    return exit_code::kFailed;
  }
}
