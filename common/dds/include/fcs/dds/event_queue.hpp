// The service thread's work queue: status samples, matches, deadline misses, liveliness and signals
// are posted here by the threads that see them and run on the service thread.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>

namespace fcs::dds {

using Clock = std::chrono::steady_clock;  // CLOCK_MONOTONIC: comparable across processes on one host

// Nanoseconds on Clock, as carried in AircraftState.publish_time_ns.
inline std::int64_t to_ns(Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}
inline Clock::time_point from_ns(std::int64_t ns) { return Clock::time_point(std::chrono::nanoseconds(ns)); }
inline double to_seconds(Clock::time_point t) { return std::chrono::duration<double>(t.time_since_epoch()).count(); }

class EventQueue {
 public:
  using Event = std::function<void()>;

  // Thread-safe; dropped once the queue is closed.
  void post(Event e);
  // Takes the next event if one arrives before `until`. Returns false on timeout (or when closed).
  bool pop_until(Clock::time_point until, Event& event);
  // Stops accepting events and drops the pending ones (their captures may refer to torn-down state).
  void close();

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Event> events_;
  bool closed_ = false;
};

// SIGINT/SIGTERM become an event on the queue (a dedicated thread sigwait()s; every other thread has
// them blocked). Construct before any other thread starts (i.e. before DDS), so all inherit the mask.
// The first signal is delivered (kept until deliver_to() if it comes during startup); a second one
// ends the process at once with 128 + signal, for a shutdown that hangs.
class SignalWatcher {
 public:
  SignalWatcher();
  ~SignalWatcher();
  SignalWatcher(const SignalWatcher&) = delete;
  SignalWatcher& operator=(const SignalWatcher&) = delete;
  // From now on, a signal posts handler(signal number) to queue.
  void deliver_to(EventQueue& queue, std::function<void(int)> handler);
  void stop_delivering();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace fcs::dds
