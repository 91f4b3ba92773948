// fcs-record: records the FCS bus to an MCAP file (https://mcap.dev/spec).
//
//   fcs-record -o FILE.mcap [--scenario FILE [--mode lockstep|realtime]] [--domain N] [--topics LIST]
//              [--duration-s S] [--run ID] [network options]
//              [--compression zstd|lz4|none] [--chunk-size BYTES] [--chunk-interval-s S]
//              [--services-config FILE] [--stats-json FILE] [--batch-ms MS] [--quiet]
//
// With --scenario (deploy/launch.sh --record passes the run's), the file starts with the run
// manifest (fcs/recording/manifest.hpp, docs/RECORDING.md): metadata "fcs.run" (run id, code
// version, mode, paths) and one attachment per config file the run reads (the scenario, its
// presets, the services config, the QoS profile), so that fcs-export and fcs-refly need nothing
// but the recording. Without it the recording has no manifest, which fcs-record says once.
//
// One channel per topic (message encoding "cdr"; metadata: DDS type and the recorder's QoS), one
// schema per type (encoding "omgidl", data = idl/fcs.idl, name = the type's qualified name).
// Every sample is written as the exact serialized payload the publisher sent (a raw-bytes
// TopicDataType, no decode/re-encode), with log time = reception time and publish time = the
// DDS source timestamp (both ns since the Unix epoch), sequence = the publisher's sequence number.
//
// Readers: reliable, keep-all, room for 60 s of 1 kHz samples (1000 per instance of a keyed topic); loop topics
// volatile, the keyed state topics transient-local (so a fault commanded before the recorder started is recorded). One
// thread takes from every reader through a WaitSet and writes the file, every --batch-ms (the DDS receive threads only
// queue; batching spares the loop's CPUs a wake-up per sample). Loop samples DDS reports lost or rejected, gaps in a
// publisher's sequence numbers, and the samples it wrote before the recorder matched it (its first sequence number is
// not 1) are counted per topic and reported at the end (and in --stats-json). Services started
// with --await-recorder (deploy/launch.sh --record) wait for this recorder before step 0, so none
// are missed; without it, start the recorder first and expect the first steps may be missed.
// On the keyed state topics the writers keep
// the latest sample per instance only, so what DDS reports lost there was superseded; reported
// as such.
// Chunks close at --chunk-size or --chunk-interval-s, whichever comes first: a recorder killed
// with SIGKILL loses at most that much. SIGINT/SIGTERM close the file properly (summary, footer).
// Exit status: 0 recorded (lost samples are reported, not an error); 1 cannot record; 2 usage, or a bad services config
// or QoS profile file, or a scenario (--scenario) that does not load.
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "fcs/cli.hpp"
#include "fcs/config/services.hpp"
#include "fcs/dds/bus.hpp"
#include "fcs/dds/raw.hpp"
#include "fcs/dds/topics.hpp"
#include "fcs/idl_text.hpp"
#include "fcs/mcap/writer.hpp"
#include "fcs/recording/manifest.hpp"
#include "fcs/recording/topics.hpp"

namespace {

namespace dds = eprosima::fastdds::dds;
using fcs::dds::RawSample;
using fcs::recording::TopicInfo;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

std::uint64_t wall_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

// Per-topic bookkeeping.
struct Recorded {
  const TopicInfo* info = nullptr;
  std::string qos_profile;
  fcs::dds::RawReader* reader = nullptr;
  std::uint16_t channel = 0;
  std::uint64_t messages = 0;
  std::uint64_t bytes = 0;
  std::uint64_t not_valid = 0;  // dispose / unregister notifications (no data to record)
  std::uint64_t sequence_gaps = 0;
  std::uint64_t missed_at_start = 0;  // loop topics: samples a publisher wrote before the recorder matched it
  std::map<eprosima::fastrtps::rtps::GUID_t, std::int64_t> last_sequence;  // per publisher
  std::int32_t lost = 0;
  std::int32_t rejected = 0;
};

// The recorder's own profiles (config/qos/fcs_profiles.xml): keep-all, no deadline, automatic
// liveliness; transient-local on the keyed topics and those with the event profiles (fcs/event, the
// parameter requests and acknowledgements), EXCLUSIVE ownership on fcs/virtual_command.
const char* reader_profile(const TopicInfo& t) {
  const bool event_history =
      std::string_view(fcs::bus::topic_info(t.name).writer_lockstep) == fcs::dds::profile::kEventWriter;
  if (t.keyed != t.transient_local && !event_history) {
    throw std::runtime_error(t.name +
                             ": no recorder profile for a topic that is keyed but not transient-local, or "
                             "the other way round");
  }
  return fcs::dds::profile::recorder_reader(t.name);
}

class Recorder {
 public:
  // The services' --await-recorder waits for this participant name (p.name).
  Recorder(const fcs::dds::ParticipantOptions& p, const std::vector<const TopicInfo*>& topics)
      : bus_(p, events_, fcs::recording::enlarge_receive_buffers) {
    events_.close();  // nothing here acts on the bus's match and discovery notices: dropped
    for (const TopicInfo* t : topics) {
      auto r = std::make_unique<Recorded>();
      r->info = t;
      r->qos_profile = reader_profile(*t);
      // Samples wait in the reader until the recording thread takes them (no handler).
      r->reader = &bus_.raw_reader(t->name.c_str(), r->qos_profile.c_str(), {});
      waitset_.attach_condition(r->reader->data_condition());
      recorded_.push_back(std::move(r));
    }
  }

  ~Recorder() {
    for (auto& r : recorded_) waitset_.detach_condition(r->reader->data_condition());
    bus_.shutdown();
  }

  std::vector<std::unique_ptr<Recorded>>& recorded() { return recorded_; }
  const std::vector<std::unique_ptr<Recorded>>& recorded() const { return recorded_; }

  // Adds the schemas and channels to the file.
  void add_channels(fcs::mcap::Writer& w) {
    const std::string idl(fcs::idl::fcs_idl_text());
    for (auto& r : recorded_) {
      const std::uint16_t schema = w.add_schema(r->info->type_name, "omgidl", idl);
      std::map<std::string, std::string> meta{
          {"dds_type", r->info->type_name},
          {"dds_topic", r->info->name},
          {"reliability", r->reader->reliable() ? "reliable" : "best_effort"},
          {"durability", r->reader->transient_local() ? "transient_local" : "volatile"},
          {"history", "keep_all"},
          {"qos_profile", r->qos_profile},
          {"keyed", r->info->keyed ? "true" : "false"},
      };
      r->channel = w.add_channel(schema, r->info->name, "cdr", meta);
    }
  }

  // Waits up to `timeout` for samples, then takes and writes every sample available.
  void pump(fcs::mcap::Writer& w, std::chrono::milliseconds timeout) {
    dds::ConditionSeq active;
    waitset_.wait(active, eprosima::fastrtps::Duration_t(0, static_cast<std::uint32_t>(timeout.count() * 1000000)));
    drain(w);
  }

  void drain(fcs::mcap::Writer& w) {
    fcs::dds::RawSampleInfo info;
    for (auto& r : recorded_) {
      while (r->reader->take(sample_, info)) {
        if (!info.valid) {
          ++r->not_valid;
          continue;
        }
        const std::uint64_t log_time = info.received_ns != 0 ? info.received_ns : wall_ns();
        const std::uint64_t source = info.source_ns;
        const std::int64_t seq = info.sequence;
        auto [it, first] = r->last_sequence.emplace(info.writer, seq);
        // Keyed topics keep one sample per instance at the writer, so their sequence numbers skip
        // superseded samples by design; only the loop topics' gaps are losses.
        if (!r->info->keyed) {
          if (first) {
            r->missed_at_start += static_cast<std::uint64_t>(seq - 1);  // RTPS sequence numbers start at 1
          } else {
            if (seq > it->second + 1) r->sequence_gaps += static_cast<std::uint64_t>(seq - it->second - 1);
            it->second = seq;
          }
        }
        w.write(r->channel, static_cast<std::uint32_t>(seq), log_time, source != 0 ? source : log_time,
                sample_.bytes.data(), sample_.bytes.size());
        ++r->messages;
        r->bytes += sample_.bytes.size();
      }
    }
  }

  void update_loss() {
    for (auto& r : recorded_) {
      r->lost = r->reader->lost();
      r->rejected = r->reader->rejected();
    }
  }

  std::uint64_t total_messages() const {
    std::uint64_t n = 0;
    for (const auto& r : recorded_) n += r->messages;
    return n;
  }
  // Loop-topic samples not recorded: lost or rejected by DDS, sequence gaps, missed before matching.
  // (Keyed state topics keep only the latest sample per instance at the writer: a sample DDS reports
  // lost there was superseded by a newer one of the same instance, which was recorded.)
  std::uint64_t total_lost() const {
    std::uint64_t n = 0;
    for (const auto& r : recorded_)
      if (!r->info->keyed)
        n += static_cast<std::uint64_t>(r->lost) + static_cast<std::uint64_t>(r->rejected) + r->sequence_gaps +
             r->missed_at_start;
    return n;
  }

 private:
  fcs::dds::EventQueue events_;
  fcs::dds::Bus bus_;
  dds::WaitSet waitset_;
  std::vector<std::unique_ptr<Recorded>> recorded_;
  RawSample sample_;
};

std::string human_bytes(double b) {
  char buf[32];
  if (b >= 1e9)
    std::snprintf(buf, sizeof buf, "%.2f GB", b / 1e9);
  else if (b >= 1e6)
    std::snprintf(buf, sizeof buf, "%.2f MB", b / 1e6);
  else
    std::snprintf(buf, sizeof buf, "%.1f kB", b / 1e3);
  return buf;
}

void write_stats_json(const std::string& path, Recorder& rec, const fcs::mcap::WriterStatistics& st, double seconds) {
  std::ofstream out(path);
  out << "{\n  \"file_bytes\": " << st.file_bytes << ",\n  \"chunks\": " << st.chunk_count
      << ",\n  \"messages\": " << st.message_count << ",\n  \"duration_s\": " << seconds << ",\n  \"topics\": {\n";
  bool first = true;
  for (const auto& r : rec.recorded()) {
    out << (first ? "" : ",\n") << "    \"" << r->info->name << "\": {\"messages\": " << r->messages
        << ", \"payload_bytes\": " << r->bytes << ", \"lost\": " << r->lost << ", \"rejected\": " << r->rejected
        << ", \"sequence_gaps\": " << r->sequence_gaps << ", \"missed_at_start\": " << r->missed_at_start
        << ", \"keyed\": " << (r->info->keyed ? "true" : "false") << ", \"publishers\": " << r->last_sequence.size()
        << "}";
    first = false;
  }
  out << "\n  }\n}\n";
  if (!out) throw std::runtime_error(path + ": cannot write");
}

struct Options {
  std::string output;
  int domain = -1;
  std::string topic_list;
  double duration_s = 0.0;
  std::string compression = "zstd";
  std::uint64_t chunk_size = 1024 * 1024;
  double chunk_interval_s = 1.0;
  std::string services_config = FCS_DEFAULT_SERVICES_CONFIG;
  std::string scenario;  // the run's: its manifest goes into the file
  std::string mode;      // the run's mode, for the manifest ("" unknown)
  std::string stats_json;
  bool quiet = false;
  double batch_ms = 50.0;
  // Every run on the domain unless --run (or FCS_RUN, which deploy/launch.sh sets) picks one.
  fcs::dds::ParticipantOptions participant = fcs::dds::participant_options(
      std::string(fcs::dds::name::kRecorder), 0, fcs::dds::Role::kObserver, fcs::dds::kAnyRun);
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("-o,--output", o.output, "MCAP file to write")->required();
  app.add_option("--domain", o.domain, "DDS domain id (default: default_domain_id of the services config)")
      ->check(CLI::Range(0, 232));
  app.add_option("--topics", o.topic_list, "comma-separated topics (default: every FCS topic)");
  app.add_option("--duration-s", o.duration_s, "stop after this many seconds (default: until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--compression", o.compression, "chunk compression: zstd | lz4 | none")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}));
  app.add_option("--chunk-size", o.chunk_size, "close a chunk at this many uncompressed bytes")
      ->check(CLI::PositiveNumber);
  app.add_option("--chunk-interval-s", o.chunk_interval_s, "and at least this often (bounds what SIGKILL loses)")
      ->check(CLI::PositiveNumber);
  app.add_option("--scenario", o.scenario,
                 "the run's scenario: the file starts with the run manifest (the scenario, every preset and "
                 "config the run reads, run id, code version)")
      ->check(CLI::ExistingFile);
  app.add_option("--mode", o.mode, "the run's mode, recorded in the manifest: lockstep | realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--services-config", o.services_config,
                 "services config (names the QoS profile file; default with --scenario: the scenario's "
                 "../services.yaml, as the services take it)");
  app.add_option("--stats-json", o.stats_json,
                 "write per-topic counts (messages, lost, rejected, gaps) here at the end");
  app.add_option("--batch-ms", o.batch_ms, "take the samples every this many ms (0: as each arrives)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  app.add_flag("-q,--quiet", o.quiet, "no progress line");
  o.participant.identity = "recorder";  // its enclave in a keystore, unless --identity
  fcs::dds::add_network_options(app, o.participant, true);
}

// Records until SIGINT/SIGTERM or --duration-s after `start`, closing a chunk at least every
// --chunk-interval-s; with `tty`, a progress line every half second.
void record(Recorder& rec, fcs::mcap::Writer& writer, const Options& o, bool tty,
            std::chrono::steady_clock::time_point start) {
  auto last_chunk = start;
  auto last_progress = start;
  std::uint64_t last_messages = 0;
  std::uint64_t chunks_seen = 0;
  while (!g_stop.load()) {
    rec.pump(writer, std::chrono::milliseconds(50));
    // Let samples gather (the readers keep them all) so that the recorder wakes ~1/batch times a
    // second instead of once per sample: it shares the loop's CPUs.
    if (o.batch_ms > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(o.batch_ms));
    const auto now = std::chrono::steady_clock::now();
    const auto st_chunks = writer.statistics().chunk_count;
    if (st_chunks != chunks_seen) {
      chunks_seen = st_chunks;
      last_chunk = now;
    } else if (std::chrono::duration<double>(now - last_chunk).count() >= o.chunk_interval_s) {
      writer.flush_chunk();
      chunks_seen = writer.statistics().chunk_count;
      last_chunk = now;
    }
    if (tty && now - last_progress >= std::chrono::milliseconds(500)) {
      rec.update_loss();
      const double dt = std::chrono::duration<double>(now - last_progress).count();
      const std::uint64_t n = rec.total_messages();
      std::fprintf(stderr, "\rfcs-record: %llu messages, %s, %.0f msg/s, %llu lost   ",
                   static_cast<unsigned long long>(n),
                   human_bytes(static_cast<double>(writer.statistics().file_bytes)).c_str(),
                   static_cast<double>(n - last_messages) / dt, static_cast<unsigned long long>(rec.total_lost()));
      last_messages = n;
      last_progress = now;
    }
    if (o.duration_s > 0 && std::chrono::duration<double>(now - start).count() >= o.duration_s) break;
  }
}

// The file's totals and each topic's counts, with what was not recorded.
void print_summary(const std::string& output, const Recorder& rec, const fcs::mcap::WriterStatistics& st,
                   double seconds) {
  std::fprintf(stderr, "fcs-record: %s: %llu messages in %llu chunks, %s, %.1f s\n", output.c_str(),
               static_cast<unsigned long long>(st.message_count), static_cast<unsigned long long>(st.chunk_count),
               human_bytes(static_cast<double>(st.file_bytes)).c_str(), seconds);
  for (const auto& r : rec.recorded()) {
    std::fprintf(stderr, "  %-22s %8llu messages", r->info->name.c_str(), static_cast<unsigned long long>(r->messages));
    if (r->info->keyed) {
      if (r->lost > 0 || r->rejected > 0)
        std::fprintf(stderr, "  (%d superseded at the keep-last writer, %d rejected)", r->lost, r->rejected);
    } else if (r->lost > 0 || r->rejected > 0 || r->sequence_gaps > 0 || r->missed_at_start > 0) {
      std::fprintf(stderr, "  LOST %d, rejected %d, sequence gaps %llu, missed before matching %llu", r->lost,
                   r->rejected, static_cast<unsigned long long>(r->sequence_gaps),
                   static_cast<unsigned long long>(r->missed_at_start));
    }
    std::fprintf(stderr, "\n");
  }
  if (rec.total_lost() > 0)
    std::fprintf(stderr, "fcs-record: WARNING: %llu loop samples were not recorded\n",
                 static_cast<unsigned long long>(rec.total_lost()));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fcs-record: record the FCS topics to an MCAP file"};
  Options o;
  add_options(app, o);
  if (const auto code = fcs::tools::parse_command_line(app, argc, argv, "fcs-record")) return *code;

  std::vector<const TopicInfo*> topics;
  try {
    if (o.topic_list.empty()) {
      for (const auto& t : fcs::recording::topics()) topics.push_back(&t);
    } else {
      topics = fcs::recording::parse_topic_list(o.topic_list);
    }
  } catch (const std::exception& e) {
    std::cerr << "fcs-record: --topics: " << e.what() << "\n";
    return 2;
  }
  try {
    fcs::dds::check_participant_options(o.participant);
  } catch (const std::exception& e) {
    std::cerr << "fcs-record: " << e.what() << "\n";
    return 2;
  }

  if (!o.scenario.empty() && app.count("--services-config") == 0)
    o.services_config = fcs::config::default_services_config_path(o.scenario);
  if (!o.mode.empty() && o.scenario.empty()) {
    std::cerr << "fcs-record: --mode is recorded in the run manifest, which needs --scenario FILE\n";
    return 2;
  }
  std::optional<fcs::recording::RunManifest> manifest;
  try {
    std::string qos_file;
    fcs::recording::join_bus_config(o.services_config, o.domain, &qos_file);
    if (!o.scenario.empty()) {
      const std::string run = o.participant.run == fcs::dds::kAnyRun ? "" : o.participant.run;
      manifest = fcs::recording::make_manifest(o.scenario, o.services_config, qos_file, run, o.mode);
    }
  } catch (const std::exception& e) {
    std::cerr << "fcs-record: " << e.what() << "\n";
    return 2;  // the services config, the QoS profiles or the scenario
  }
  if (!manifest)
    std::cerr << "fcs-record: no --scenario: the recording holds no run manifest (fcs-export will need "
                 "--scenario FILE for metrics.json)\n";
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    o.participant.domain_id = o.domain;
    Recorder rec(o.participant, topics);
    fcs::mcap::Writer writer;
    fcs::mcap::WriterOptions opt;
    opt.compression = *fcs::mcap::parse_compression(o.compression);
    opt.chunk_size = o.chunk_size;
    opt.library = "fcs-record (fcs_mcap)";
    writer.open(o.output, opt);
    if (manifest) fcs::recording::write_manifest(writer, *manifest);  // first, so a cut file keeps it
    rec.add_channels(writer);
    std::cerr << "fcs-record: recording " << topics.size() << " topics on domain " << o.domain << " to " << o.output;
    if (manifest)
      std::cerr << " (run manifest: " << manifest->scenario_path << " and " << manifest->config_files.size() - 1
                << " other config files, code version " << manifest->code_version << ")";
    std::cerr << std::endl;

    const bool tty = !o.quiet && ::isatty(STDERR_FILENO) == 1;
    const auto start = std::chrono::steady_clock::now();
    record(rec, writer, o, tty, start);
    rec.drain(writer);
    rec.update_loss();
    writer.close();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto st = writer.statistics();
    if (tty) std::fprintf(stderr, "\n");
    print_summary(o.output, rec, st, seconds);
    if (!o.stats_json.empty()) write_stats_json(o.stats_json, rec, st, seconds);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "fcs-record: " << e.what() << "\n";
    return 1;
  }
}
