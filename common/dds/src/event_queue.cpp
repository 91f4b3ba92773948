#include "fcs/dds/event_queue.hpp"

#include <pthread.h>

#include <csignal>
#include <cstdlib>
#include <thread>

namespace fcs::dds {

void EventQueue::post(Event e) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_) return;
    events_.push_back(std::move(e));
  }
  ready_.notify_one();
}

bool EventQueue::pop_until(Clock::time_point until, Event& event) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!ready_.wait_until(lock, until, [this] { return closed_ || !events_.empty(); })) return false;
  if (closed_) return false;
  event = std::move(events_.front());
  events_.pop_front();
  return true;
}

void EventQueue::close() {
  std::deque<Event> dropped;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    dropped.swap(events_);
  }
  ready_.notify_all();
}

struct SignalWatcher::State {
  sigset_t set{};
  std::thread thread;
  std::mutex mutex;
  EventQueue* queue = nullptr;
  std::function<void(int)> handler;
  int first_signal = 0;  // 0: none yet
  bool delivered = false;

  void deliver_locked() {
    if (queue == nullptr || first_signal == 0 || delivered) return;
    delivered = true;
    auto h = handler;
    const int sig = first_signal;
    queue->post([h, sig] { h(sig); });
  }
};

SignalWatcher::SignalWatcher() : state_(std::make_unique<State>()) {
  sigemptyset(&state_->set);
  sigaddset(&state_->set, SIGINT);
  sigaddset(&state_->set, SIGTERM);
  sigaddset(&state_->set, SIGUSR1);  // internal: wakes the watcher thread to end it
  pthread_sigmask(SIG_BLOCK, &state_->set, nullptr);
  State* s = state_.get();
  s->thread = std::thread([s] {
    for (;;) {
      int sig = 0;
      if (sigwait(&s->set, &sig) != 0) continue;
      if (sig == SIGUSR1) return;
      std::lock_guard<std::mutex> lock(s->mutex);
      if (s->first_signal != 0) std::_Exit(128 + sig);  // second signal: the clean shutdown hangs
      s->first_signal = sig;
      s->deliver_locked();
    }
  });
}

SignalWatcher::~SignalWatcher() {
  pthread_kill(state_->thread.native_handle(), SIGUSR1);
  state_->thread.join();
}

void SignalWatcher::deliver_to(EventQueue& queue, std::function<void(int)> handler) {
  std::lock_guard<std::mutex> lock(state_->mutex);
  state_->queue = &queue;
  state_->handler = std::move(handler);
  state_->deliver_locked();
}

void SignalWatcher::stop_delivering() {
  std::lock_guard<std::mutex> lock(state_->mutex);
  state_->queue = nullptr;
  state_->handler = nullptr;
}

}  // namespace fcs::dds
