// The two bounded queues between the bus and the clients. Neither ever makes its producer wait: a
// full queue drops its oldest entries and counts them, because the newest sample is the one a live
// view wants and the loop must never wait for a viewer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <utility>

namespace fcs::bridge {

// FIFO bounded in entries and in bytes (each entry's size given on push). Not thread-safe: one
// client's outbox, used on the websocket thread only. Entries pushed with `keep` (the rare ones
// that carry state or answers: statuses, health) are passed over while an older entry without it
// can go instead.
template <class T>
class DropOldestQueue {
 public:
  DropOldestQueue(std::size_t max_entries, std::size_t max_bytes) : max_entries_(max_entries), max_bytes_(max_bytes) {}

  // Appends, then drops the oldest entries (the oldest without `keep` first) until both bounds
  // hold; a single entry larger than max_bytes is kept on its own. Returns how many were dropped.
  std::size_t push(T item, std::size_t bytes, bool keep = false) {
    q_.push_back(Entry{std::move(item), bytes, keep});
    bytes_ += bytes;
    if (keep) ++kept_;
    std::size_t dropped = 0;
    while (q_.size() > max_entries_ || (bytes_ > max_bytes_ && q_.size() > 1)) {
      auto victim = q_.begin();
      if (kept_ < q_.size()) {
        while (victim->keep) ++victim;  // there is an entry without keep: the oldest of them goes
      }
      bytes_ -= victim->bytes;
      if (victim->keep) --kept_;
      q_.erase(victim);
      ++dropped;
    }
    dropped_ += dropped;
    return dropped;
  }
  bool empty() const { return q_.empty(); }
  const T& front() const { return q_.front().item; }
  void pop() {
    bytes_ -= q_.front().bytes;
    if (q_.front().keep) --kept_;
    q_.pop_front();
  }
  std::size_t size() const { return q_.size(); }
  std::size_t bytes() const { return bytes_; }
  std::uint64_t dropped() const { return dropped_; }  // since construction
  std::size_t max_entries() const { return max_entries_; }
  std::size_t max_bytes() const { return max_bytes_; }

 private:
  struct Entry {
    T item;
    std::size_t bytes;
    bool keep;
  };
  std::size_t max_entries_;
  std::size_t max_bytes_;
  std::deque<Entry> q_;
  std::size_t bytes_ = 0;
  std::size_t kept_ = 0;  // entries with keep
  std::uint64_t dropped_ = 0;
};

// Samples from the DDS listener threads to the websocket thread: push takes a lock for a move and
// never waits for the consumer; take_all hands over everything queued at once.
template <class T>
class SharedDropOldestQueue {
 public:
  explicit SharedDropOldestQueue(std::size_t max_entries) : max_entries_(max_entries) {}

  void push(T item) {
    std::lock_guard<std::mutex> lock(mutex_);
    q_.push_back(std::move(item));
    if (q_.size() > max_entries_) {
      q_.pop_front();
      ++dropped_;
    }
  }
  // Everything queued, oldest first (the queue is left empty); `dropped` gets the entries dropped
  // since the previous take.
  std::deque<T> take_all(std::uint64_t& dropped) {
    std::deque<T> out;
    std::lock_guard<std::mutex> lock(mutex_);
    out.swap(q_);
    dropped = dropped_ - dropped_reported_;
    dropped_reported_ = dropped_;
    return out;
  }
  std::uint64_t dropped() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return dropped_;
  }

 private:
  const std::size_t max_entries_;
  mutable std::mutex mutex_;
  std::deque<T> q_;
  std::uint64_t dropped_ = 0;
  std::uint64_t dropped_reported_ = 0;
};

}  // namespace fcs::bridge
