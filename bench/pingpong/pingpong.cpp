#include "pingpong.hpp"

#include "fcs/dds/participant.hpp"
#include "fcs/dds/type_support.hpp"
#include "fcs/idl/fcsPubSubTypes.h"
#include "fcs/metrics.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <mutex>
#include <sched.h>
#include <spawn.h>
#include <sstream>
#include <stdexcept>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

namespace fcs::bench {
namespace {

namespace dds = eprosima::fastdds::dds;
using RC = eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;
constexpr const char* kPingTopic = "bench/pingpong/aircraft_state";
constexpr const char* kPongTopic = "bench/pingpong/surface_state";

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

template <class T>
struct Ps;
template <>
struct Ps<msg::AircraftState> {
  using type = msg::AircraftStatePubSubType;
};
template <>
struct Ps<msg::SurfaceState> {
  using type = msg::SurfaceStatePubSubType;
};

// A participant from the loop's fcs_participant profile with one writer of Out and one reader of In,
// both from the loop's realtime profiles. The reader's listener takes each sample on the listener
// thread (as the services do) and hands it to `on_sample`.
template <class Out, class In>
class Peer : private dds::DataReaderListener {
 public:
  using OnSample = void (*)(void* ctx, const In&);
  Peer(const PingPongOptions& o, const char* name, const char* out_topic, const char* in_topic, OnSample cb, void* ctx)
      : cb_(cb), ctx_(ctx) {
    auto* f = dds::DomainParticipantFactory::get_instance();
    if (f->load_XML_profiles_file(o.qos_file) != RC::RETCODE_OK) throw std::runtime_error("cannot load " + o.qos_file);
    // The services' participant: the fcs_participant profile, bound to o.interface across hosts.
    fcs::dds::ParticipantOptions po = fcs::dds::participant_options(name, o.domain, fcs::dds::Role::kTool);
    if (!o.interface.empty()) {
      po.network.interface = o.interface;
      po.network.peers = {o.ping_interface, o.echo_interface};
      fcs::dds::check_participant_options(po);
    }
    dds::DomainParticipantQos pq = fcs::dds::participant_qos(po);
    if (o.transport != "udp") {
      // In front of the profile's UDP transport: Fast DDS then reaches a peer on this host through
      // shared memory, and keeps UDP for the rest.
      pq.transport().user_transports.insert(pq.transport().user_transports.begin(),
                                            std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
    }
    participant_ = f->create_participant(static_cast<dds::DomainId_t>(o.domain), pq, nullptr, dds::StatusMask::none());
    if (!participant_) throw std::runtime_error("cannot create participant");
    dds::TypeSupport tout(new typename Ps<Out>::type());
    dds::TypeSupport tin(new typename Ps<In>::type());
    fcs::dds::register_type(participant_, tout);
    fcs::dds::register_type(participant_, tin);
    auto* topic_out = participant_->create_topic(out_topic, tout.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    auto* topic_in = participant_->create_topic(in_topic, tin.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    pub_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    sub_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    dds::DataWriterQos wq;
    dds::DataReaderQos rq;
    if (pub_->get_datawriter_qos_from_profile(o.writer_profile, wq) != RC::RETCODE_OK)
      throw std::runtime_error("no data_writer profile " + o.writer_profile);
    if (sub_->get_datareader_qos_from_profile(o.reader_profile, rq) != RC::RETCODE_OK)
      throw std::runtime_error("no data_reader profile " + o.reader_profile);
    if (o.transport == "datasharing") {
      wq.data_sharing().automatic();
      rq.data_sharing().automatic();
    }
    writer_ = pub_->create_datawriter(topic_out, wq, nullptr, dds::StatusMask::none());
    reader_ = sub_->create_datareader(topic_in, rq, this, dds::StatusMask::data_available());
    if (!writer_ || !reader_) throw std::runtime_error("cannot create writer/reader");
  }
  ~Peer() override {
    if (participant_) {
      participant_->delete_contained_entities();
      dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    }
  }
  bool matched() const {
    dds::PublicationMatchedStatus ps;
    dds::SubscriptionMatchedStatus ss;
    writer_->get_publication_matched_status(ps);
    reader_->get_subscription_matched_status(ss);
    return ps.current_count > 0 && ss.current_count > 0;
  }
  bool write(Out& s) { return writer_->write(&s); }

 private:
  void on_data_available(dds::DataReader* r) override {
    dds::SampleInfo info;
    while (r->take_next_sample(&in_, &info) == RC::RETCODE_OK) {
      if (info.valid_data) cb_(ctx_, in_);
    }
  }
  OnSample cb_;
  void* ctx_;
  In in_;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* pub_ = nullptr;
  dds::Subscriber* sub_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
  dds::DataReader* reader_ = nullptr;
};

struct PingState {
  std::mutex m;
  std::condition_variable cv;
  long long answered = -1;  // highest step answered
  Clock::time_point at;     // when it was taken
};

void ping_cb(void* ctx, const msg::SurfaceState& s) {
  auto* st = static_cast<PingState*>(ctx);
  const auto now = Clock::now();
  {
    std::lock_guard<std::mutex> l(st->m);
    if (s.step() > st->answered) {
      st->answered = s.step();
      st->at = now;
    }
  }
  st->cv.notify_one();
}

struct EchoState {
  Peer<msg::SurfaceState, msg::AircraftState>* peer = nullptr;
  msg::SurfaceState out;
};

void echo_cb(void* ctx, const msg::AircraftState& a) {
  auto* st = static_cast<EchoState*>(ctx);
  if (a.step() < 0) {
    g_stop = true;
    return;
  }
  st->out.step(a.step());
  st->out.sim_time_s(a.sim_time_s());
  for (std::size_t i = 0; i < 5; ++i) st->out.gamma()[i] = a.x()[i];
  st->peer->write(st->out);
}

}  // namespace

RttStats summarize_us(std::vector<double> v) {
  RttStats s;
  s.samples = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  // The plant's definition (nearest rank), so that loop and floor percentiles compare like with like.
  s.p50_us = percentile_nearest_rank(v, 50.0);
  s.p99_us = percentile_nearest_rank(v, 99.0);
  s.max_us = v.back();
  s.min_us = v.front();
  double sum = 0;
  for (double x : v) sum += x;
  s.mean_us = sum / static_cast<double>(v.size());
  return s;
}

const std::vector<std::string>& transports() {
  static const std::vector<std::string> t = {"udp", "shm", "datasharing"};
  return t;
}

std::string transport_description(const std::string& transport) {
  if (transport == "shm") return "shared memory (SHM transport) + UDPv4 loopback";
  if (transport == "datasharing") return "data sharing + shared memory + UDPv4 loopback";
  return "UDPv4 loopback (fcs_participant)";
}

namespace {
// SCHED_FIFO for this thread while it lives, set before any DDS entity (the threads Fast DDS creates
// inherit it) and undone at the end, so that fcs-bench-loop, which runs the ping side in-process,
// does not hand the policy to the services it starts next. Throws when refused: a floor measured
// under another scheduling than asked for is never reported.
class FifoScope {
 public:
  explicit FifoScope(int priority) {
    if (priority <= 0) return;
    old_policy_ = sched_getscheduler(0);
    sched_getparam(0, &old_param_);
    sched_param p{};
    p.sched_priority = priority;
    if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
      throw std::runtime_error("SCHED_FIFO priority " + std::to_string(priority) + " refused: " + std::strerror(errno));
    }
    active_ = true;
  }
  ~FifoScope() {
    if (active_) sched_setscheduler(0, old_policy_, &old_param_);
  }
  FifoScope(const FifoScope&) = delete;
  FifoScope& operator=(const FifoScope&) = delete;

 private:
  bool active_ = false;
  int old_policy_ = SCHED_OTHER;
  sched_param old_param_{};
};

double cpu_us(int who) {
  rusage u{};
  getrusage(who, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e6 +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
}  // namespace

std::string default_qos_file() { return std::string(FCS_SOURCE_DIR) + "/config/qos/fcs_profiles.xml"; }

int run_echo(const PingPongOptions& o) {
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  try {
    const FifoScope fifo(o.fifo_priority);
    EchoState st;
    PingPongOptions mine = o;
    mine.interface = o.echo_interface;
    Peer<msg::SurfaceState, msg::AircraftState> peer(mine, "bench_echo", kPongTopic, kPingTopic, echo_cb, &st);
    st.peer = &peer;
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs-bench-pingpong (echo): %s\n", e.what());
    return 1;
  }
  return 0;
}

PingPongResult run_pingpong(const PingPongOptions& o) {
  PingPongResult res;
  const std::string dom = std::to_string(o.domain);
  // The echo side with the same QoS and transport (it must match the ping side's endpoints).
  std::vector<std::string> args = {o.self_exe,
                                   "--role",
                                   "echo",
                                   "--domain",
                                   dom,
                                   "--qos",
                                   o.qos_file,
                                   "--writer-profile",
                                   o.writer_profile,
                                   "--reader-profile",
                                   o.reader_profile,
                                   "--transport",
                                   o.transport,
                                   "--fifo-priority",
                                   std::to_string(o.fifo_priority)};
  if (!o.echo_interface.empty()) {
    args.insert(args.end(), {"--ping-interface", o.ping_interface, "--echo-interface", o.echo_interface});
  }
  // Through the prefix's words ("ip netns exec NS"): posix_spawnp finds the prefix's program on PATH.
  std::vector<std::string> prefix;
  {
    std::istringstream words(o.echo_prefix);
    for (std::string w; words >> w;) prefix.push_back(w);
  }
  args.insert(args.begin(), prefix.begin(), prefix.end());
  const double cpu_self0 = cpu_us(RUSAGE_SELF), cpu_children0 = cpu_us(RUSAGE_CHILDREN);
  std::size_t round_trips = 0;
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t echo = -1;
  if (posix_spawnp(&echo, args.front().c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    res.error = "cannot start the echo side " + o.self_exe;
    return res;
  }
  auto stop_echo = [&] {
    if (echo > 0) {
      kill(echo, SIGTERM);
      int status = 0;
      waitpid(echo, &status, 0);
      echo = -1;
    }
  };
  try {
    const FifoScope fifo(o.fifo_priority);
    PingState st;
    PingPongOptions mine = o;
    mine.interface = o.ping_interface;
    Peer<msg::AircraftState, msg::SurfaceState> peer(mine, "bench_ping", kPingTopic, kPongTopic, ping_cb, &st);
    const auto t_match = Clock::now();
    while (!peer.matched()) {
      if (Clock::now() - t_match > std::chrono::seconds(20))
        throw std::runtime_error("echo side did not match in 20 s");
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let the echo's writer match too
    msg::AircraftState s;
    for (std::size_t i = 0; i < 5; ++i) s.x()[i] = 0.01 * static_cast<double>(i);
    long long step = 0;
    std::ofstream dump;
    if (!o.dump_file.empty()) {
      dump.open(o.dump_file);
      dump << "phase,rtt_us\n";
    }
    auto one = [&](std::vector<double>* out, std::size_t& lost) {
      const long long k = step++;
      ++round_trips;
      s.step(k);
      s.sim_time_s(static_cast<double>(k) * 1e-3);
      const auto t0 = Clock::now();
      s.publish_time_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(t0.time_since_epoch()).count());
      peer.write(s);
      std::unique_lock<std::mutex> l(st.m);
      if (!st.cv.wait_for(l, std::chrono::milliseconds(500), [&] { return st.answered >= k; })) {
        ++lost;
        return;
      }
      if (out) out->push_back(std::chrono::duration<double, std::micro>(st.at - t0).count());
    };
    auto phase = [&](double hz, RttStats& stats, const char* name) {
      std::vector<double> v;
      v.reserve(o.count);
      std::size_t lost = 0;
      for (std::size_t i = 0; i < o.warmup; ++i) one(nullptr, lost);
      lost = 0;
      const auto period =
          hz > 0 ? std::chrono::nanoseconds(static_cast<long long>(1e9 / hz)) : std::chrono::nanoseconds(0);
      const auto start = Clock::now();
      auto next = start;
      for (std::size_t i = 0; i < o.count; ++i) {
        if (hz > 0) {
          next += period;
          one(&v, lost);
          std::this_thread::sleep_until(next);
        } else {
          one(&v, lost);
        }
      }
      const double wall = std::chrono::duration<double>(Clock::now() - start).count();
      if (dump.is_open())
        for (double x : v) dump << name << ',' << x << '\n';
      stats = summarize_us(std::move(v));
      stats.wall_s = wall;
      stats.lost = lost;
    };
    phase(o.paced_hz, res.paced, "paced");
    phase(0.0, res.flat_out, "flat_out");
    s.step(-1);
    peer.write(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  } catch (const std::exception& e) {
    res.error = e.what();
  }
  stop_echo();
  // The echo side was waited for: its CPU time is in RUSAGE_CHILDREN now.
  const double cpu = cpu_us(RUSAGE_SELF) - cpu_self0 + cpu_us(RUSAGE_CHILDREN) - cpu_children0;
  if (round_trips > 0) res.cpu_us_per_round_trip = cpu / static_cast<double>(round_trips);
  return res;
}

}  // namespace fcs::bench
