#pragma once
// Little-endian encoding into a growable byte buffer (writer) and bounds-checked decoding from a
// byte range (reader). Internal to fcs_mcap.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <string_view>

namespace fcs::mcap::detail {

// Growable byte buffer that never value-initialises what it grows into and keeps its capacity
// across clear(): appending to it allocates only while it grows past its largest size so far.
class ByteBuffer {
 public:
  std::uint8_t* data() { return data_.get(); }
  const std::uint8_t* data() const { return data_.get(); }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  void clear() { size_ = 0; }
  void reserve(std::size_t capacity) {
    if (capacity <= capacity_) return;
    std::size_t grown = capacity_ < 4096 ? 4096 : capacity_;
    while (grown < capacity) grown *= 2;
    std::unique_ptr<std::uint8_t[]> bigger(new std::uint8_t[grown]);
    if (size_ > 0) std::memcpy(bigger.get(), data_.get(), size_);
    data_ = std::move(bigger);
    capacity_ = grown;
  }
  // Grows by n bytes and returns where they start (uninitialised).
  std::uint8_t* extend(std::size_t n) {
    reserve(size_ + n);
    std::uint8_t* p = data_.get() + size_;
    size_ += n;
    return p;
  }
  void resize(std::size_t n) {
    reserve(n);
    size_ = n;
  }

  void u8(std::uint8_t v) { *extend(1) = v; }
  void u16(std::uint16_t v) { put_le(extend(2), v, 2); }
  void u32(std::uint32_t v) { put_le(extend(4), v, 4); }
  void u64(std::uint64_t v) { put_le(extend(8), v, 8); }
  void raw(const void* p, std::size_t n) {
    if (n > 0) std::memcpy(extend(n), p, n);
  }
  void str(std::string_view s) {  // MCAP String: uint32 length + bytes
    u32(static_cast<std::uint32_t>(s.size()));
    raw(s.data(), s.size());
  }
  void string_map(const std::map<std::string, std::string>& m) {  // Map<string, string>
    std::size_t n = 0;
    for (const auto& [k, v] : m) n += 8 + k.size() + v.size();
    u32(static_cast<std::uint32_t>(n));
    for (const auto& [k, v] : m) {
      str(k);
      str(v);
    }
  }
  // Record framing: opcode + uint64 content length placeholder; returns the position to patch.
  std::size_t begin_record(std::uint8_t opcode) {
    u8(opcode);
    const std::size_t at = size_;
    u64(0);
    return at;
  }
  void end_record(std::size_t length_at) { patch_u64(length_at, size_ - length_at - 8); }
  void patch_u64(std::size_t at, std::uint64_t v) { put_le(data_.get() + at, v, 8); }
  void patch_u32(std::size_t at, std::uint32_t v) { put_le(data_.get() + at, v, 4); }

  static void put_le(std::uint8_t* p, std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
  }

 private:
  std::unique_ptr<std::uint8_t[]> data_;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
};

inline std::uint64_t get_le(const std::uint8_t* p, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

// Bounds-checked cursor over one record's content. Every read sets ok() false instead of reading
// past the end; callers check ok() once after parsing a record.
class Cursor {
 public:
  Cursor(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  bool ok() const { return ok_; }
  std::size_t remaining() const { return n_ - pos_; }
  std::size_t position() const { return pos_; }
  const std::uint8_t* here() const { return p_ + pos_; }

  std::uint8_t u8() { return static_cast<std::uint8_t>(take(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(take(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(take(4)); }
  std::uint64_t u64() { return take(8); }
  // Returns a view of n bytes and advances, or an empty view (ok() false) past the end.
  std::string_view bytes(std::uint64_t n) {
    if (!ok_ || n > remaining()) {
      ok_ = false;
      return {};
    }
    std::string_view v(reinterpret_cast<const char*>(p_ + pos_), static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return v;
  }
  std::string str() { return std::string(bytes(u32())); }
  std::map<std::string, std::string> string_map() {
    std::map<std::string, std::string> m;
    const std::uint32_t len = u32();
    std::string_view body = bytes(len);
    Cursor c(reinterpret_cast<const std::uint8_t*>(body.data()), body.size());
    while (ok_ && c.ok() && c.remaining() > 0) {
      std::string k = c.str();
      std::string v = c.str();
      if (c.ok()) m.emplace(std::move(k), std::move(v));
    }
    if (!c.ok()) ok_ = false;
    return m;
  }

 private:
  std::uint64_t take(int n) {
    if (!ok_ || static_cast<std::size_t>(n) > remaining()) {
      ok_ = false;
      return 0;
    }
    const std::uint64_t v = get_le(p_ + pos_, n);
    pos_ += static_cast<std::size_t>(n);
    return v;
  }

  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace fcs::mcap::detail
