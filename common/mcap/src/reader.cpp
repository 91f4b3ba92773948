#include "fcs/mcap/reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <set>
#include <utility>

#include "bytes.hpp"
#include "compression.hpp"

namespace fcs::mcap {

namespace {

// The largest uncompressed chunk this reader agrees to allocate for (a corrupt size field must
// not make it ask for exabytes).
constexpr std::uint64_t kMaxChunkSize = std::uint64_t{4} << 30;
constexpr std::size_t kReadBlock = 4 << 20;

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", v);
  return buf;
}

std::string record_name(std::uint8_t opcode) {
  std::string_view n = opcode_name(opcode);
  if (n == "unknown") {
    char buf[24];
    std::snprintf(buf, sizeof buf, "record 0x%02x", opcode);
    return buf;
  }
  return std::string(n) + " record";
}

// Positional reads through one block buffer: sequential scans cost one pread per 4 MiB, random
// chunk reads one pread per chunk.
class FileSource {
 public:
  FileSource(int fd, std::uint64_t size) : fd_(fd), size_(size) {}
  std::uint64_t size() const { return size_; }
  // n bytes at offset (offset + n <= size()), valid until the next call; nullptr on an I/O error.
  const std::uint8_t* read(std::uint64_t offset, std::size_t n) {
    if (offset >= start_ && offset + n <= start_ + length_) return buffer_.data() + (offset - start_);
    const std::uint64_t want = std::min<std::uint64_t>(std::max<std::size_t>(n, kReadBlock), size_ - offset);
    buffer_.resize(static_cast<std::size_t>(want));
    std::size_t done = 0;
    while (done < want) {
      const ssize_t r =
          ::pread(fd_, buffer_.data() + done, static_cast<std::size_t>(want) - done, static_cast<off_t>(offset + done));
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) {
        length_ = 0;
        return nullptr;
      }
      done += static_cast<std::size_t>(r);
    }
    start_ = offset;
    length_ = static_cast<std::size_t>(want);
    return buffer_.data();
  }

 private:
  int fd_;
  std::uint64_t size_;
  detail::ByteBuffer buffer_;
  std::uint64_t start_ = 0;
  std::size_t length_ = 0;
};

bool parse_schema(detail::Cursor& c, Schema& s) {
  s.id = c.u16();
  s.name = c.str();
  s.encoding = c.str();
  s.data = std::string(c.bytes(c.u32()));
  return c.ok();
}

bool parse_channel(detail::Cursor& c, Channel& ch) {
  ch.id = c.u16();
  ch.schema_id = c.u16();
  ch.topic = c.str();
  ch.message_encoding = c.str();
  ch.metadata = c.string_map();
  return c.ok();
}

bool parse_u16_u64_map(detail::Cursor& c, std::map<std::uint16_t, std::uint64_t>& m) {
  const std::uint32_t len = c.u32();
  std::string_view body = c.bytes(len);
  if (!c.ok() || len % 10 != 0) return false;
  detail::Cursor e(reinterpret_cast<const std::uint8_t*>(body.data()), body.size());
  while (e.remaining() > 0) {
    const std::uint16_t k = e.u16();
    m[k] = e.u64();
  }
  return e.ok();
}

bool parse_statistics(detail::Cursor& c, Statistics& s) {
  s.message_count = c.u64();
  s.schema_count = c.u16();
  s.channel_count = c.u32();
  s.attachment_count = c.u32();
  s.metadata_count = c.u32();
  s.chunk_count = c.u32();
  s.message_start_time = c.u64();
  s.message_end_time = c.u64();
  return c.ok() && parse_u16_u64_map(c, s.channel_message_counts);
}

bool parse_chunk_index(detail::Cursor& c, ChunkIndex& ci) {
  ci.message_start_time = c.u64();
  ci.message_end_time = c.u64();
  ci.chunk_start_offset = c.u64();
  ci.chunk_length = c.u64();
  if (!c.ok() || !parse_u16_u64_map(c, ci.message_index_offsets)) return false;
  ci.message_index_length = c.u64();
  ci.compression = c.str();
  ci.compressed_size = c.u64();
  ci.uncompressed_size = c.u64();
  return c.ok();
}

bool parse_attachment_index(detail::Cursor& c, AttachmentIndex& a) {
  a.offset = c.u64();
  a.length = c.u64();
  a.log_time = c.u64();
  a.create_time = c.u64();
  a.data_size = c.u64();
  a.name = c.str();
  a.media_type = c.str();
  return c.ok();
}

bool parse_metadata_index(detail::Cursor& c, MetadataIndex& m) {
  m.offset = c.u64();
  m.length = c.u64();
  m.name = c.str();
  return c.ok();
}

// An Attachment record's content; `computed` is the CRC of the fields before the stored one.
bool parse_attachment(const std::uint8_t* p, std::size_t n, Attachment& a, std::uint32_t& stored,
                      std::uint32_t& computed) {
  detail::Cursor c(p, n);
  a.log_time = c.u64();
  a.create_time = c.u64();
  a.name = c.str();
  a.media_type = c.str();
  a.data = std::string(c.bytes(c.u64()));
  const std::size_t covered = c.position();
  stored = c.u32();
  if (!c.ok()) return false;
  computed = crc32(p, covered);
  return true;
}

bool parse_metadata(detail::Cursor& c, Metadata& m) {
  m.name = c.str();
  m.metadata = c.string_map();
  return c.ok();
}

}  // namespace

std::string ReadResult::describe() const {
  std::string s;
  for (const auto& p : problems) {
    if (!s.empty()) s += '\n';
    s += p.message;
  }
  return s;
}

struct Reader::Impl {
  std::string path;
  int fd = -1;
  std::uint64_t size = 0;
  std::unique_ptr<FileSource> source;
  Header header;
  std::uint64_t header_end = 0;  // offset just past the Header record

  bool indexed = false;
  std::optional<Problem> summary_problem;
  bool summary_damaged = false;
  std::uint64_t data_end_offset = 0;  // offset of Data End (indexed files)
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::optional<Statistics> statistics;
  std::vector<ChunkIndex> chunk_indexes;
  std::vector<AttachmentIndex> attachment_indexes;
  std::vector<MetadataIndex> metadata_indexes;
  std::vector<Attachment> attachments;  // what the last sequential pass or read_attachments() found
  std::vector<Metadata> metadata;

  detail::Decompressor decompressor;
  detail::ByteBuffer chunk_buffer;

  // State of one read().
  ReadResult* result = nullptr;
  const MessageCallback* callback = nullptr;
  const ReadOptions* options = nullptr;
  std::set<std::uint16_t> wanted;  // channel ids passing the topic filter (when filtering by topic)
  bool filter_topics = false;
  bool records_only = false;  // read_attachments(): chunks and messages skipped
  std::map<std::uint16_t, std::uint64_t> delivered_per_channel;

  Problem problem(ProblemKind kind, std::uint64_t offset, const std::string& what) const {
    return Problem{kind, offset, path + ": " + what};
  }
  [[noreturn]] void fail(ProblemKind kind, std::uint64_t offset, const std::string& what) const {
    throw ReadError(problem(kind, offset, what));
  }
  void report(ProblemKind kind, std::uint64_t offset, const std::string& what) {
    result->problems.push_back(problem(kind, offset, what));
  }
  std::string delivered_note() const {
    if (records_only)
      return "; the " + std::to_string(attachments.size()) + " attachments and " + std::to_string(metadata.size()) +
             " metadata records before it were read";
    return "; the " + std::to_string(result->messages) + " messages before it were delivered";
  }

  void open(const std::string& p) {
    path = p;
    fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail(ProblemKind::Io, 0, std::string("cannot open: ") + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0) fail(ProblemKind::Io, 0, std::string("cannot stat: ") + std::strerror(errno));
    size = static_cast<std::uint64_t>(st.st_size);
    source = std::make_unique<FileSource>(fd, size);

    const std::size_t head = static_cast<std::size_t>(std::min<std::uint64_t>(size, kMagic.size()));
    const std::uint8_t* m = head > 0 ? source->read(0, head) : nullptr;
    if (head > 0 && m == nullptr) fail(ProblemKind::Io, 0, std::string("read failed: ") + std::strerror(errno));
    if (size < kMagic.size() || std::memcmp(m, kMagic.data(), kMagic.size()) != 0) {
      if (size >= 5 && std::memcmp(m, kMagic.data(), 5) == 0 && m[5] != '0')
        fail(ProblemKind::NotMcap, 5,
             "unsupported MCAP major version '" + std::string(1, static_cast<char>(m[5])) + "'");
      fail(ProblemKind::NotMcap, 0,
           size < kMagic.size() ? "not an MCAP file (bad magic: the file has only " + std::to_string(size) + " bytes)"
                                : "not an MCAP file (bad magic)");
    }
    // Header: the first record.
    const std::uint64_t at = kMagic.size();
    if (size < at + kRecordHeaderSize)
      fail(ProblemKind::Truncated, at, "truncated at byte " + std::to_string(size) + " inside the Header record");
    const std::uint8_t* h = source->read(at, kRecordHeaderSize);
    if (h == nullptr) fail(ProblemKind::Io, at, std::string("read failed: ") + std::strerror(errno));
    if (h[0] != static_cast<std::uint8_t>(Opcode::Header))
      fail(ProblemKind::NotMcap, at, "the first record (offset 8) is a " + record_name(h[0]) + ", not a Header");
    const std::uint64_t len = detail::get_le(h + 1, 8);
    if (len > size - at - kRecordHeaderSize)
      fail(ProblemKind::Truncated, at,
           "truncated at byte " + std::to_string(size) + " inside the Header record (offset 8, " + std::to_string(len) +
               " content bytes declared)");
    const std::uint8_t* body = source->read(at + kRecordHeaderSize, static_cast<std::size_t>(len));
    if (body == nullptr && len > 0) fail(ProblemKind::Io, at, std::string("read failed: ") + std::strerror(errno));
    detail::Cursor c(body, static_cast<std::size_t>(len));
    header.profile = c.str();
    header.library = c.str();
    if (!c.ok()) fail(ProblemKind::Corrupt, at, "malformed Header record at offset 8");
    header_end = at + kRecordHeaderSize + len;

    read_summary();
  }

  // damaged: the file should have had a usable summary (false: a valid file without one).
  void no_summary(ProblemKind kind, std::uint64_t offset, const std::string& what, bool damaged = true) {
    indexed = false;
    summary_damaged = damaged;
    schemas.clear();
    channels.clear();
    statistics.reset();
    chunk_indexes.clear();
    attachment_indexes.clear();
    metadata_indexes.clear();
    summary_problem = problem(kind, offset, what);
  }

  // The summary section as the Footer places it, from the Data End record before it to the Footer.
  struct SummarySpan {
    std::uint64_t start = 0;     // of the summary's first record
    std::uint64_t data_end = 0;  // offset of the Data End record
    std::size_t size = 0;        // bytes from data_end to the Footer
    std::uint32_t crc = 0;       // 0: none stored
    // The Footer up to its CRC field, which the CRC covers; a copy, as the next read reuses the buffer.
    std::uint8_t footer_prefix[kFooterRecordSize - 4] = {};
  };

  // Reads the Footer and checks where it places the summary; false when there is no usable summary
  // (no_summary() has said why).
  bool locate_summary(SummarySpan& span) {
    const std::uint64_t tail = kFooterRecordSize + kMagic.size();
    if (size < header_end + tail) {
      no_summary(
          ProblemKind::NotClosed, size,
          "no Footer (the file ends at byte " + std::to_string(size) + "): it was not closed; reading it sequentially");
      return false;
    }
    const std::uint64_t footer_offset = size - tail;
    const std::uint8_t* f = source->read(footer_offset, static_cast<std::size_t>(tail));
    if (f == nullptr) {
      no_summary(ProblemKind::Io, footer_offset, std::string("cannot read the Footer: ") + std::strerror(errno));
      return false;
    }
    if (std::memcmp(f + kFooterRecordSize, kMagic.data(), kMagic.size()) != 0 ||
        f[0] != static_cast<std::uint8_t>(Opcode::Footer) ||
        detail::get_le(f + 1, 8) != kFooterRecordSize - kRecordHeaderSize) {
      no_summary(ProblemKind::NotClosed, size,
                 "no Footer and closing magic at the end (byte " + std::to_string(size) +
                     "): the file was not closed; reading it sequentially");
      return false;
    }
    span.start = detail::get_le(f + 9, 8);
    const std::uint64_t summary_offset_start = detail::get_le(f + 17, 8);
    span.crc = static_cast<std::uint32_t>(detail::get_le(f + 25, 4));
    std::memcpy(span.footer_prefix, f, sizeof span.footer_prefix);
    if (span.start == 0) {
      no_summary(ProblemKind::Corrupt, footer_offset, "has no summary section; reading it sequentially", false);
      return false;
    }
    if (span.start < header_end + kDataEndRecordSize || span.start > footer_offset ||
        (summary_offset_start != 0 && (summary_offset_start < span.start || summary_offset_start > footer_offset))) {
      no_summary(ProblemKind::Corrupt, footer_offset,
                 "the Footer at offset " + std::to_string(footer_offset) + " points outside the file (summary start " +
                     std::to_string(span.start) + "); reading it sequentially");
      return false;
    }
    span.data_end = span.start - kDataEndRecordSize;
    span.size = static_cast<std::size_t>(footer_offset - span.data_end);
    return true;
  }

  // The summary's CRC (when stored) and the Data End record it must start with; s holds the span.
  bool check_summary(const SummarySpan& span, const std::uint8_t* s) {
    if (span.crc != 0) {
      std::uint32_t crc = crc32(s + kDataEndRecordSize, span.size - kDataEndRecordSize);
      crc = crc32_update(crc, span.footer_prefix, sizeof span.footer_prefix);
      if (crc != span.crc) {
        no_summary(ProblemKind::CrcMismatch, span.start,
                   "summary CRC mismatch at offset " + std::to_string(span.start) + " (stored " + hex32(span.crc) +
                       ", computed " + hex32(crc) + "); reading it sequentially");
        return false;
      }
    }
    if (s[0] != static_cast<std::uint8_t>(Opcode::DataEnd) || detail::get_le(s + 1, 8) != 4) {
      no_summary(ProblemKind::Corrupt, span.data_end,
                 "no Data End record right before the summary (offset " + std::to_string(span.data_end) +
                     "); reading it sequentially");
      return false;
    }
    return true;
  }

  // Keeps one summary record's schema, channel, statistics or chunk index (a chunk index must point
  // into the data section, before data_end); false when it is malformed.
  bool add_summary_record(std::uint8_t op, detail::Cursor& c, std::uint64_t data_end) {
    switch (static_cast<Opcode>(op)) {
      case Opcode::Schema: {
        Schema sc;
        const bool ok = parse_schema(c, sc);
        if (ok && sc.id != 0) schemas[sc.id] = std::move(sc);
        return ok;
      }
      case Opcode::Channel: {
        Channel ch;
        const bool ok = parse_channel(c, ch);
        if (ok) channels[ch.id] = std::move(ch);
        return ok;
      }
      case Opcode::Statistics: {
        Statistics st;
        const bool ok = parse_statistics(c, st);
        if (ok) statistics = std::move(st);
        return ok;
      }
      case Opcode::ChunkIndex: {
        ChunkIndex ci;
        const bool ok = parse_chunk_index(c, ci) && ci.chunk_start_offset >= header_end &&
                        ci.chunk_length >= kRecordHeaderSize && ci.chunk_start_offset + ci.chunk_length <= data_end;
        if (ok) chunk_indexes.push_back(std::move(ci));
        return ok;
      }
      case Opcode::AttachmentIndex: {
        AttachmentIndex a;
        const bool ok = parse_attachment_index(c, a) && a.offset >= header_end && a.length >= kRecordHeaderSize &&
                        a.offset + a.length <= data_end;
        if (ok) attachment_indexes.push_back(std::move(a));
        return ok;
      }
      case Opcode::MetadataIndex: {
        MetadataIndex m;
        const bool ok = parse_metadata_index(c, m) && m.offset >= header_end && m.length >= kRecordHeaderSize &&
                        m.offset + m.length <= data_end;
        if (ok) metadata_indexes.push_back(std::move(m));
        return ok;
      }
      default:
        return true;  // Summary Offset, future records: not needed
    }
  }

  void read_summary() {
    SummarySpan span;
    if (!locate_summary(span)) return;
    const std::uint64_t de = span.data_end;
    const std::size_t n = span.size;
    const std::uint8_t* s = source->read(de, n);
    if (s == nullptr) {
      no_summary(ProblemKind::Io, de, std::string("cannot read the summary: ") + std::strerror(errno));
      return;
    }
    if (!check_summary(span, s)) return;
    data_end_offset = de;
    std::size_t pos = kDataEndRecordSize;
    while (pos < n) {
      const std::uint64_t off = de + pos;
      if (n - pos < kRecordHeaderSize) {
        no_summary(ProblemKind::Corrupt, off,
                   "malformed summary record at offset " + std::to_string(off) + "; reading it sequentially");
        return;
      }
      const std::uint8_t op = s[pos];
      const std::uint64_t len = detail::get_le(s + pos + 1, 8);
      if (len > n - pos - kRecordHeaderSize) {
        no_summary(ProblemKind::Corrupt, off,
                   "summary " + record_name(op) + " at offset " + std::to_string(off) +
                       " overruns the summary; reading it sequentially");
        return;
      }
      detail::Cursor c(s + pos + kRecordHeaderSize, static_cast<std::size_t>(len));
      if (!add_summary_record(op, c, de)) {
        no_summary(
            ProblemKind::Corrupt, off,
            "malformed summary " + record_name(op) + " at offset " + std::to_string(off) + "; reading it sequentially");
        return;
      }
      pos += kRecordHeaderSize + static_cast<std::size_t>(len);
    }
    std::sort(chunk_indexes.begin(), chunk_indexes.end(),
              [](const ChunkIndex& a, const ChunkIndex& b) { return a.chunk_start_offset < b.chunk_start_offset; });
    indexed = true;
  }

  bool passes(std::uint16_t channel_id, std::uint64_t log_time) const {
    if (filter_topics && wanted.count(channel_id) == 0) return false;
    if (options->start_time && log_time < *options->start_time) return false;
    if (options->end_time && log_time > *options->end_time) return false;
    return true;
  }

  void add_schema(Schema s, std::uint64_t offset) {
    if (s.id == 0) return;
    auto it = schemas.find(s.id);
    if (it == schemas.end()) {
      schemas.emplace(s.id, std::move(s));
    } else if (it->second.name != s.name || it->second.encoding != s.encoding || it->second.data != s.data) {
      report(
          ProblemKind::IndexMismatch, offset,
          "Schema " + std::to_string(s.id) + " at offset " + std::to_string(offset) + " differs from an earlier one");
    }
  }

  void add_channel(Channel ch, std::uint64_t offset) {
    auto it = channels.find(ch.id);
    if (it == channels.end()) {
      if (filter_topics && std::find(options->topics.begin(), options->topics.end(), ch.topic) != options->topics.end())
        wanted.insert(ch.id);
      channels.emplace(ch.id, std::move(ch));
    } else if (it->second.topic != ch.topic || it->second.schema_id != ch.schema_id ||
               it->second.message_encoding != ch.message_encoding) {
      report(
          ProblemKind::IndexMismatch, offset,
          "Channel " + std::to_string(ch.id) + " at offset " + std::to_string(offset) + " differs from an earlier one");
    }
  }

  // A Message record's content. Returns false (and reports) when it is malformed.
  bool deliver(const std::uint8_t* p, std::size_t n, std::uint64_t record_offset, const std::string& where) {
    if (n < 22) {
      report(ProblemKind::Corrupt, record_offset, "malformed Message record " + where);
      return false;
    }
    const auto channel_id = static_cast<std::uint16_t>(detail::get_le(p, 2));
    const std::uint64_t log_time = detail::get_le(p + 6, 8);
    auto it = channels.find(channel_id);
    if (it == channels.end()) {
      report(ProblemKind::Corrupt, record_offset,
             "Message " + where + " is on channel " + std::to_string(channel_id) + ", which no Channel record defines");
      return false;
    }
    if (!passes(channel_id, log_time)) return true;
    Message m;
    m.channel = &it->second;
    auto sc = schemas.find(it->second.schema_id);
    m.schema = sc == schemas.end() ? nullptr : &sc->second;
    m.sequence = static_cast<std::uint32_t>(detail::get_le(p + 2, 4));
    m.log_time = log_time;
    m.publish_time = detail::get_le(p + 14, 8);
    m.data = p + 22;
    m.size = n - 22;
    m.record_offset = record_offset;
    ++result->messages;
    ++delivered_per_channel[channel_id];
    (*callback)(m);
    return true;
  }

  // A Chunk record's content (the record starts at `offset`): decompress, check, deliver.
  void process_chunk(const std::uint8_t* p, std::size_t n, std::uint64_t offset) {
    const std::string at = "at offset " + std::to_string(offset);
    detail::Cursor c(p, n);
    c.u64();  // message_start_time
    c.u64();  // message_end_time
    const std::uint64_t uncompressed_size = c.u64();
    const std::uint32_t stored_crc = c.u32();
    const std::string compression_str = c.str();
    const std::uint64_t records_size = c.u64();
    const std::string_view records = c.bytes(records_size);
    if (!c.ok()) {
      report(ProblemKind::Corrupt, offset, "malformed Chunk record " + at);
      return;
    }
    const std::optional<Compression> compression = parse_compression(compression_str);
    if (!compression || compression_str == "none") {
      report(ProblemKind::Unsupported, offset,
             "Chunk " + at + " uses unsupported compression '" + compression_str + "'; skipped");
      return;
    }
    if (uncompressed_size > kMaxChunkSize) {
      report(ProblemKind::Corrupt, offset,
             "Chunk " + at + " declares " + std::to_string(uncompressed_size) + " uncompressed bytes; skipped");
      return;
    }
    chunk_buffer.resize(static_cast<std::size_t>(uncompressed_size));
    std::string error;
    if (!decompressor.decompress(*compression, reinterpret_cast<const std::uint8_t*>(records.data()), records.size(),
                                 chunk_buffer.data(), chunk_buffer.size(), &error)) {
      report(ProblemKind::Corrupt, offset, "Chunk " + at + " cannot be decompressed (" + error + "); skipped");
      return;
    }
    if (stored_crc != 0) {
      const std::uint32_t crc = crc32(chunk_buffer.data(), chunk_buffer.size());
      if (crc != stored_crc) {
        report(ProblemKind::CrcMismatch, offset,
               "chunk CRC mismatch at offset " + std::to_string(offset) + " (stored " + hex32(stored_crc) +
                   ", computed " + hex32(crc) + "); its messages are skipped");
        return;
      }
    }
    ++result->chunks;
    const std::uint8_t* r = chunk_buffer.data();
    const std::size_t records_end = chunk_buffer.size();
    std::size_t pos = 0;
    while (pos < records_end) {
      if (records_end - pos < kRecordHeaderSize) {
        report(ProblemKind::Corrupt, offset,
               "Chunk " + at + ": record header cut at chunk byte " + std::to_string(pos));
        return;
      }
      const std::uint8_t op = r[pos];
      const std::uint64_t len = detail::get_le(r + pos + 1, 8);
      if (len > records_end - pos - kRecordHeaderSize) {
        report(
            ProblemKind::Corrupt, offset,
            "Chunk " + at + ": " + record_name(op) + " at chunk byte " + std::to_string(pos) + " overruns the chunk");
        return;
      }
      const std::uint8_t* body = r + pos + kRecordHeaderSize;
      detail::Cursor rc(body, static_cast<std::size_t>(len));
      const std::string where = "in the Chunk " + at + " (chunk byte " + std::to_string(pos) + ")";
      switch (static_cast<Opcode>(op)) {
        case Opcode::Message:
          if (!deliver(body, static_cast<std::size_t>(len), offset, where)) return;
          break;
        case Opcode::Schema: {
          Schema s;
          if (!parse_schema(rc, s)) {
            report(ProblemKind::Corrupt, offset, "malformed Schema record " + where);
            return;
          }
          add_schema(std::move(s), offset);
          break;
        }
        case Opcode::Channel: {
          Channel ch;
          if (!parse_channel(rc, ch)) {
            report(ProblemKind::Corrupt, offset, "malformed Channel record " + where);
            return;
          }
          add_channel(std::move(ch), offset);
          break;
        }
        default:
          break;  // other records do not belong in chunks; ignored as the spec asks for unknown ones
      }
      pos += kRecordHeaderSize + static_cast<std::size_t>(len);
    }
  }

  void sequential() {
    std::uint64_t pos = header_end;
    std::uint32_t crc = 0;
    {
      const std::uint8_t* p = source->read(0, static_cast<std::size_t>(header_end));
      if (p == nullptr) {
        report(ProblemKind::Io, 0, std::string("read failed: ") + std::strerror(errno));
        return;
      }
      crc = crc32(p, static_cast<std::size_t>(header_end));
    }
    for (;;) {
      if (pos == size) {
        report(ProblemKind::NotClosed, pos,
               "ends at byte " + std::to_string(pos) +
                   " without a Data End record: the file was not closed (writer killed?)" + delivered_note());
        return;
      }
      if (size - pos < kRecordHeaderSize) {
        report(ProblemKind::Truncated, pos,
               "truncated at byte " + std::to_string(size) + " inside a record header (offset " + std::to_string(pos) +
                   ")" + delivered_note());
        return;
      }
      const std::uint8_t* h = source->read(pos, kRecordHeaderSize);
      if (h == nullptr) {
        report(ProblemKind::Io, pos, std::string("read failed: ") + std::strerror(errno));
        return;
      }
      const std::uint8_t op = h[0];
      const std::uint64_t len = detail::get_le(h + 1, 8);
      std::uint8_t header_bytes[kRecordHeaderSize];
      std::memcpy(header_bytes, h, kRecordHeaderSize);
      if (op == 0) {
        report(ProblemKind::Corrupt, pos,
               "invalid record opcode 0x00 at offset " + std::to_string(pos) + delivered_note());
        return;
      }
      if (len > size - pos - kRecordHeaderSize) {
        if (indexed)
          report(ProblemKind::Corrupt, pos,
                 record_name(op) + " at offset " + std::to_string(pos) + " declares " + std::to_string(len) +
                     " content bytes, past the end of the file (corrupt length)" + delivered_note());
        else
          report(ProblemKind::Truncated, pos,
                 "truncated at byte " + std::to_string(size) + " inside a " + record_name(op) + " (offset " +
                     std::to_string(pos) + ", " + std::to_string(len) + " content bytes declared)" + delivered_note());
        return;
      }
      if (op == static_cast<std::uint8_t>(Opcode::Chunk) && len > kMaxChunkSize) {
        report(ProblemKind::Corrupt, pos,
               "Chunk at offset " + std::to_string(pos) + " is " + std::to_string(len) +
                   " bytes long, more than this reader accepts" + delivered_note());
        return;
      }
      const std::uint8_t* body = len > 0 ? source->read(pos + kRecordHeaderSize, static_cast<std::size_t>(len)) : h;
      if (body == nullptr) {
        report(ProblemKind::Io, pos, std::string("read failed: ") + std::strerror(errno));
        return;
      }
      const auto n = static_cast<std::size_t>(len);
      if (op == static_cast<std::uint8_t>(Opcode::DataEnd)) {
        detail::Cursor c(body, n);
        const std::uint32_t stored = c.u32();
        if (!c.ok()) {
          report(ProblemKind::Corrupt, pos, "malformed Data End record at offset " + std::to_string(pos));
        } else if (stored != 0 && stored != crc) {
          report(ProblemKind::CrcMismatch, pos,
                 "data section CRC mismatch (Data End at offset " + std::to_string(pos) + ": stored " + hex32(stored) +
                     ", computed " + hex32(crc) + ")");
        }
        if (indexed && pos != data_end_offset)
          report(ProblemKind::IndexMismatch, pos,
                 "Data End at offset " + std::to_string(pos) + ", the Footer says " + std::to_string(data_end_offset));
        result->reached_data_end = true;
        return;
      }
      crc = crc32_update(crc, header_bytes, kRecordHeaderSize);
      crc = crc32_update(crc, body, n);
      const std::string where = "at offset " + std::to_string(pos);
      detail::Cursor c(body, n);
      switch (static_cast<Opcode>(op)) {
        case Opcode::Chunk:
          if (!records_only) process_chunk(body, n, pos);
          break;
        case Opcode::Message:
          if (!records_only) deliver(body, n, pos, where);
          break;
        case Opcode::Attachment:
          add_attachment(body, n, pos);
          break;
        case Opcode::Metadata: {
          Metadata m;
          m.offset = pos;
          if (parse_metadata(c, m))
            metadata.push_back(std::move(m));
          else
            report(ProblemKind::Corrupt, pos, "malformed Metadata record " + where);
          break;
        }
        case Opcode::Schema: {
          Schema s;
          if (parse_schema(c, s))
            add_schema(std::move(s), pos);
          else
            report(ProblemKind::Corrupt, pos, "malformed Schema record " + where);
          break;
        }
        case Opcode::Channel: {
          Channel ch;
          if (parse_channel(c, ch))
            add_channel(std::move(ch), pos);
          else
            report(ProblemKind::Corrupt, pos, "malformed Channel record " + where);
          break;
        }
        case Opcode::Footer:
          report(ProblemKind::Corrupt, pos,
                 "Footer at offset " + std::to_string(pos) + " without a Data End record before it");
          return;
        case Opcode::Header:
          report(ProblemKind::Corrupt, pos, "second Header record at offset " + std::to_string(pos));
          break;
        default:
          break;  // Message Index, unknown records: nothing to deliver
      }
      pos += kRecordHeaderSize + len;
    }
  }

  // An Attachment record's content (the record starts at `offset`): kept when its CRC matches.
  bool add_attachment(const std::uint8_t* p, std::size_t n, std::uint64_t offset) {
    Attachment a;
    a.offset = offset;
    std::uint32_t stored = 0;
    std::uint32_t computed = 0;
    if (!parse_attachment(p, n, a, stored, computed)) {
      report(ProblemKind::Corrupt, offset, "malformed Attachment record at offset " + std::to_string(offset));
      return false;
    }
    if (stored != 0 && stored != computed) {
      report(ProblemKind::CrcMismatch, offset,
             "attachment '" + a.name + "' CRC mismatch at offset " + std::to_string(offset) + " (stored " +
                 hex32(stored) + ", computed " + hex32(computed) + "); it is left out");
      return false;
    }
    attachments.push_back(std::move(a));
    return true;
  }

  // The record an attachment or metadata index points at; nullptr (reported) when it is not one.
  const std::uint8_t* indexed_record(Opcode op, std::uint64_t offset, std::uint64_t length) {
    const std::uint8_t* p = source->read(offset, static_cast<std::size_t>(length));
    if (p == nullptr) {
      report(ProblemKind::Io, offset, std::string("read failed: ") + std::strerror(errno));
      return nullptr;
    }
    if (p[0] != static_cast<std::uint8_t>(op) || detail::get_le(p + 1, 8) != length - kRecordHeaderSize) {
      report(ProblemKind::IndexMismatch, offset,
             "the " + std::string(opcode_name(static_cast<std::uint8_t>(op))) + " Index points at offset " +
                 std::to_string(offset) + ", where there is no " + record_name(static_cast<std::uint8_t>(op)) + " of " +
                 std::to_string(length) + " bytes; skipped");
      return nullptr;
    }
    return p + kRecordHeaderSize;
  }

  void seek_attachments() {
    for (const AttachmentIndex& ai : attachment_indexes) {
      const std::uint8_t* p = indexed_record(Opcode::Attachment, ai.offset, ai.length);
      if (p != nullptr) add_attachment(p, static_cast<std::size_t>(ai.length - kRecordHeaderSize), ai.offset);
    }
    for (const MetadataIndex& mi : metadata_indexes) {
      const std::uint8_t* p = indexed_record(Opcode::Metadata, mi.offset, mi.length);
      if (p == nullptr) continue;
      detail::Cursor c(p, static_cast<std::size_t>(mi.length - kRecordHeaderSize));
      Metadata m;
      m.offset = mi.offset;
      if (parse_metadata(c, m))
        metadata.push_back(std::move(m));
      else
        report(ProblemKind::Corrupt, mi.offset, "malformed Metadata record at offset " + std::to_string(mi.offset));
    }
  }

  void seek_chunks() {
    for (const ChunkIndex& ci : chunk_indexes) {
      if (options->start_time && ci.message_end_time < *options->start_time) continue;
      if (options->end_time && ci.message_start_time > *options->end_time) continue;
      if (filter_topics && !ci.message_index_offsets.empty() &&
          std::none_of(ci.message_index_offsets.begin(), ci.message_index_offsets.end(),
                       [&](const auto& kv) { return wanted.count(kv.first) > 0; }))
        continue;
      const std::uint64_t off = ci.chunk_start_offset;
      const std::uint8_t* p = source->read(off, static_cast<std::size_t>(ci.chunk_length));
      if (p == nullptr) {
        report(ProblemKind::Io, off, std::string("read failed: ") + std::strerror(errno));
        return;
      }
      if (p[0] != static_cast<std::uint8_t>(Opcode::Chunk) ||
          detail::get_le(p + 1, 8) != ci.chunk_length - kRecordHeaderSize) {
        report(ProblemKind::IndexMismatch, off,
               "the Chunk Index points at offset " + std::to_string(off) + ", where there is no Chunk record of " +
                   std::to_string(ci.chunk_length) + " bytes; skipped");
        continue;
      }
      process_chunk(p + kRecordHeaderSize, static_cast<std::size_t>(ci.chunk_length - kRecordHeaderSize), off);
    }
  }

  void check_statistics() {
    if (!statistics) return;
    const Statistics& st = *statistics;
    if (st.message_count != result->messages)
      report(ProblemKind::IndexMismatch, data_end_offset,
             "the Statistics record counts " + std::to_string(st.message_count) + " messages, the data section holds " +
                 std::to_string(result->messages));
    for (const auto& [id, count] : st.channel_message_counts) {
      const auto it = delivered_per_channel.find(id);
      const std::uint64_t got = it == delivered_per_channel.end() ? 0 : it->second;
      if (got != count)
        report(ProblemKind::IndexMismatch, data_end_offset,
               "the Statistics record counts " + std::to_string(count) + " messages on channel " + std::to_string(id) +
                   ", the data section holds " + std::to_string(got));
    }
    if (st.attachment_count != attachments.size())
      report(ProblemKind::IndexMismatch, data_end_offset,
             "the Statistics record counts " + std::to_string(st.attachment_count) +
                 " attachments, the data section holds " + std::to_string(attachments.size()) + " intact ones");
    if (st.metadata_count != metadata.size())
      report(ProblemKind::IndexMismatch, data_end_offset,
             "the Statistics record counts " + std::to_string(st.metadata_count) +
                 " metadata records, the data section holds " + std::to_string(metadata.size()));
    if (st.chunk_count != 0 && st.chunk_count != result->chunks)
      report(ProblemKind::IndexMismatch, data_end_offset,
             "the Statistics record counts " + std::to_string(st.chunk_count) + " chunks, the data section holds " +
                 std::to_string(result->chunks));
  }
};

Reader::Reader(const std::string& path) : impl_(std::make_unique<Impl>()) { impl_->open(path); }

Reader::~Reader() {
  if (impl_ && impl_->fd >= 0) ::close(impl_->fd);
}

const std::string& Reader::path() const { return impl_->path; }
std::uint64_t Reader::file_size() const { return impl_->size; }
const Header& Reader::header() const { return impl_->header; }
bool Reader::indexed() const { return impl_->indexed; }
const std::optional<Problem>& Reader::summary_problem() const { return impl_->summary_problem; }
const std::map<std::uint16_t, Schema>& Reader::schemas() const { return impl_->schemas; }
const std::map<std::uint16_t, Channel>& Reader::channels() const { return impl_->channels; }
const std::optional<Statistics>& Reader::statistics() const { return impl_->statistics; }
const std::vector<ChunkIndex>& Reader::chunk_indexes() const { return impl_->chunk_indexes; }
const std::vector<AttachmentIndex>& Reader::attachment_indexes() const { return impl_->attachment_indexes; }
const std::vector<MetadataIndex>& Reader::metadata_indexes() const { return impl_->metadata_indexes; }
const std::vector<Attachment>& Reader::attachments() const { return impl_->attachments; }
const std::vector<Metadata>& Reader::metadata() const { return impl_->metadata; }

ReadResult Reader::read(const MessageCallback& on_message, const ReadOptions& options) {
  Impl& r = *impl_;
  ReadResult result;
  result.indexed = r.indexed;
  r.result = &result;
  r.callback = &on_message;
  r.options = &options;
  r.filter_topics = !options.topics.empty();
  r.wanted.clear();
  r.delivered_per_channel.clear();
  for (const auto& [id, ch] : r.channels)
    if (r.filter_topics && std::find(options.topics.begin(), options.topics.end(), ch.topic) != options.topics.end())
      r.wanted.insert(id);

  const bool filtered = r.filter_topics || options.start_time || options.end_time;
  // The chunk indexes locate every message only in files that chunk them (the spec asks indexed
  // files to put all messages in chunks); an indexed file without chunks is read sequentially.
  if (r.indexed && filtered && !r.chunk_indexes.empty()) {
    r.seek_chunks();
  } else {
    r.attachments.clear();
    r.metadata.clear();
    r.sequential();
    if (r.indexed && result.reached_data_end && !filtered) r.check_statistics();
    // A damaged summary matters only if the data itself is intact (otherwise the damage found in
    // the data is the story, and explains the missing footer).
    if (!r.indexed && r.summary_damaged && result.reached_data_end && result.problems.empty())
      result.problems.push_back(*r.summary_problem);
  }
  r.result = nullptr;
  r.callback = nullptr;
  r.options = nullptr;
  return result;
}

ReadResult Reader::read_attachments() {
  Impl& r = *impl_;
  ReadResult result;
  result.indexed = r.indexed;
  r.result = &result;
  r.attachments.clear();
  r.metadata.clear();
  const bool index_complete = r.indexed && r.statistics &&
                              r.statistics->attachment_count == r.attachment_indexes.size() &&
                              r.statistics->metadata_count == r.metadata_indexes.size();
  if (index_complete) r.seek_attachments();
  // An index that points elsewhere has been reported; the records themselves may still be intact,
  // and the pass reports again what is wrong with them.
  auto& problems = result.problems;
  const auto misplaced = [](const Problem& p) { return p.kind == ProblemKind::IndexMismatch; };
  const bool index_wrong = std::any_of(problems.begin(), problems.end(), misplaced);
  if (!index_complete || index_wrong) {
    problems.erase(std::remove_if(problems.begin(), problems.end(), [&](const Problem& p) { return !misplaced(p); }),
                   problems.end());
    r.attachments.clear();
    r.metadata.clear();
    r.filter_topics = false;  // a channel found on the way is not matched against an earlier read's topics
    r.records_only = true;
    r.sequential();  // throws only from a message callback, which this pass has none of
    r.records_only = false;
    if (!r.indexed && r.summary_damaged && result.reached_data_end && problems.empty())
      problems.push_back(*r.summary_problem);
  }
  r.result = nullptr;
  return result;
}

}  // namespace fcs::mcap
