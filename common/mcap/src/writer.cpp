#include "fcs/mcap/writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <utility>

#include "bytes.hpp"
#include "compression.hpp"

namespace fcs::mcap {

namespace {

constexpr std::size_t kMessageRecordOverhead = kRecordHeaderSize + 2 + 4 + 8 + 8;

struct SchemaEntry {
  std::uint16_t id;
  std::string name;
  std::string encoding;
  std::string data;
};

struct ChannelEntry {
  std::uint16_t id;
  std::uint16_t schema_id;
  std::string topic;
  std::string message_encoding;
  std::map<std::string, std::string> metadata;
  std::uint64_t message_count = 0;
  // This chunk's message index: (log time, offset in the uncompressed chunk records).
  std::vector<std::pair<std::uint64_t, std::uint64_t>> index;
};

struct ChunkIndexEntry {
  std::uint64_t message_start_time;
  std::uint64_t message_end_time;
  std::uint64_t chunk_start_offset;
  std::uint64_t chunk_length;
  std::vector<std::pair<std::uint16_t, std::uint64_t>> message_index_offsets;
  std::uint64_t message_index_length;
  std::uint64_t compressed_size;
  std::uint64_t uncompressed_size;
};

// Where an Attachment or Metadata record went, for its index record in the summary.
struct AttachmentIndexEntry {
  std::uint64_t offset;
  std::uint64_t length;
  std::uint64_t log_time;
  std::uint64_t create_time;
  std::uint64_t data_size;
  std::string name;
  std::string media_type;
};

struct MetadataIndexEntry {
  std::uint64_t offset;
  std::uint64_t length;
  std::string name;
};

void encode_schema(detail::ByteBuffer& b, const SchemaEntry& s) {
  const std::size_t at = b.begin_record(static_cast<std::uint8_t>(Opcode::Schema));
  b.u16(s.id);
  b.str(s.name);
  b.str(s.encoding);
  b.str(s.data);  // uint32 length-prefixed bytes: same encoding as a String
  b.end_record(at);
}

void encode_channel(detail::ByteBuffer& b, const ChannelEntry& c) {
  const std::size_t at = b.begin_record(static_cast<std::uint8_t>(Opcode::Channel));
  b.u16(c.id);
  b.u16(c.schema_id);
  b.str(c.topic);
  b.str(c.message_encoding);
  b.string_map(c.metadata);
  b.end_record(at);
}

}  // namespace

struct Writer::Impl {
  int fd = -1;
  std::string path;
  WriterOptions options;
  std::unique_ptr<detail::Compressor> compressor;

  std::uint64_t position = 0;  // bytes handed to the kernel
  std::uint32_t data_crc = 0;  // running CRC of everything written (the data section, until Data End)

  std::vector<SchemaEntry> schemas;
  std::vector<ChannelEntry> channels;  // channels[id - 1]

  detail::ByteBuffer chunk;                   // uncompressed records of the open chunk
  detail::ByteBuffer out;                     // the assembled Chunk + Message Index group
  std::vector<std::uint16_t> chunk_channels;  // channels with messages in the open chunk, first-seen order
  std::uint64_t chunk_start_time = 0;
  std::uint64_t chunk_end_time = 0;
  std::uint64_t chunk_messages = 0;
  std::vector<ChunkIndexEntry> chunk_indexes;
  std::vector<AttachmentIndexEntry> attachment_indexes;
  std::vector<MetadataIndexEntry> metadata_indexes;

  std::uint64_t message_count = 0;
  std::uint64_t message_bytes = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;

  [[noreturn]] void fail(const std::string& what) const { throw WriteError(path + ": " + what); }

  void write_out(const std::uint8_t* p, std::size_t n) {
    data_crc = crc32_update(data_crc, p, n);
    std::size_t done = 0;
    while (done < n) {
      const ssize_t w = ::write(fd, p + done, n - done);
      if (w < 0) {
        if (errno == EINTR) continue;
        fail(std::string("write failed: ") + std::strerror(errno));
      }
      done += static_cast<std::size_t>(w);
    }
    position += n;
  }

  void flush_chunk() {
    if (chunk_messages == 0) return;
    const std::size_t records_size = chunk.size();
    const std::uint32_t records_crc = crc32(chunk.data(), records_size);
    const std::string_view compression = compression_name(compressor->compression());

    // Chunk record: header fields, then the (compressed) records straight into `out`.
    out.clear();
    const std::size_t bound = compressor->bound(records_size);
    std::size_t index_bytes = 0;
    for (std::uint16_t id : chunk_channels) index_bytes += kRecordHeaderSize + 6 + 16 * channels[id - 1].index.size();
    out.reserve(kRecordHeaderSize + 8 + 8 + 8 + 4 + 4 + compression.size() + 8 + bound + index_bytes);
    const std::size_t length_at = out.begin_record(static_cast<std::uint8_t>(Opcode::Chunk));
    out.u64(chunk_start_time);
    out.u64(chunk_end_time);
    out.u64(records_size);
    out.u32(records_crc);
    out.str(compression);
    const std::size_t records_length_at = out.size();
    out.u64(0);
    const std::size_t records_at = out.size();
    out.resize(records_at + bound);
    const std::size_t compressed_size =
        compressor->compress(chunk.data(), records_size, out.data() + records_at, bound);
    out.resize(records_at + compressed_size);
    out.patch_u64(records_length_at, compressed_size);
    out.end_record(length_at);
    const std::size_t chunk_length = out.size();

    ChunkIndexEntry entry{};
    entry.message_start_time = chunk_start_time;
    entry.message_end_time = chunk_end_time;
    entry.chunk_start_offset = position;
    entry.chunk_length = chunk_length;
    entry.compressed_size = compressed_size;
    entry.uncompressed_size = records_size;
    entry.message_index_offsets.reserve(chunk_channels.size());

    // One Message Index per channel that has messages in the chunk, sorted by log time.
    std::vector<std::uint16_t> ids = chunk_channels;
    std::sort(ids.begin(), ids.end());
    for (std::uint16_t id : ids) {
      auto& index = channels[id - 1].index;
      if (!std::is_sorted(index.begin(), index.end(), [](const auto& a, const auto& b) { return a.first < b.first; }))
        std::stable_sort(index.begin(), index.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      entry.message_index_offsets.emplace_back(id, position + out.size());
      const std::size_t at = out.begin_record(static_cast<std::uint8_t>(Opcode::MessageIndex));
      out.u16(id);
      out.u32(static_cast<std::uint32_t>(16 * index.size()));
      std::uint8_t* p = out.extend(16 * index.size());
      for (const auto& [log_time, offset] : index) {
        detail::ByteBuffer::put_le(p, log_time, 8);
        detail::ByteBuffer::put_le(p + 8, offset, 8);
        p += 16;
      }
      out.end_record(at);
      index.clear();
    }
    entry.message_index_length = out.size() - chunk_length;

    write_out(out.data(), out.size());  // the whole group in one write(2)
    chunk_indexes.push_back(std::move(entry));

    chunk.clear();
    chunk_channels.clear();
    chunk_messages = 0;
    chunk_start_time = 0;
    chunk_end_time = 0;
  }

  void close() {
    try {
      finish();
    } catch (...) {
      if (fd >= 0) ::close(fd);
      fd = -1;
      throw;
    }
  }

  void finish() {
    flush_chunk();
    out.clear();
    // Data End: CRC of every byte before it.
    {
      const std::size_t at = out.begin_record(static_cast<std::uint8_t>(Opcode::DataEnd));
      out.u32(data_crc);
      out.end_record(at);
    }
    const std::uint64_t summary_start = position + out.size();
    const std::size_t summary_at = out.size();

    struct Group {
      Opcode opcode;
      std::uint64_t start;
      std::uint64_t length;
    };
    std::vector<Group> groups;
    auto group = [&](Opcode op, const auto& emit) {
      const std::size_t begin = out.size();
      emit();
      if (out.size() > begin) groups.push_back({op, position + begin, out.size() - begin});
    };
    group(Opcode::Schema, [&] {
      for (const auto& s : schemas) encode_schema(out, s);
    });
    group(Opcode::Channel, [&] {
      for (const auto& c : channels) encode_channel(out, c);
    });
    group(Opcode::Statistics, [&] {
      const std::size_t at = out.begin_record(static_cast<std::uint8_t>(Opcode::Statistics));
      out.u64(message_count);
      out.u16(static_cast<std::uint16_t>(schemas.size()));
      out.u32(static_cast<std::uint32_t>(channels.size()));
      out.u32(static_cast<std::uint32_t>(attachment_indexes.size()));
      out.u32(static_cast<std::uint32_t>(metadata_indexes.size()));
      out.u32(static_cast<std::uint32_t>(chunk_indexes.size()));
      out.u64(message_start_time);
      out.u64(message_end_time);
      out.u32(static_cast<std::uint32_t>(10 * channels.size()));
      for (const auto& c : channels) {
        out.u16(c.id);
        out.u64(c.message_count);
      }
      out.end_record(at);
    });
    group(Opcode::ChunkIndex, [&] {
      for (const auto& ci : chunk_indexes) {
        const std::size_t at = out.begin_record(static_cast<std::uint8_t>(Opcode::ChunkIndex));
        out.u64(ci.message_start_time);
        out.u64(ci.message_end_time);
        out.u64(ci.chunk_start_offset);
        out.u64(ci.chunk_length);
        out.u32(static_cast<std::uint32_t>(10 * ci.message_index_offsets.size()));
        for (const auto& [id, offset] : ci.message_index_offsets) {
          out.u16(id);
          out.u64(offset);
        }
        out.u64(ci.message_index_length);
        out.str(compression_name(compressor->compression()));
        out.u64(ci.compressed_size);
        out.u64(ci.uncompressed_size);
        out.end_record(at);
      }
    });
    group(Opcode::AttachmentIndex, [&] {
      for (const auto& a : attachment_indexes) {
        const std::size_t at = out.begin_record(static_cast<std::uint8_t>(Opcode::AttachmentIndex));
        out.u64(a.offset);
        out.u64(a.length);
        out.u64(a.log_time);
        out.u64(a.create_time);
        out.u64(a.data_size);
        out.str(a.name);
        out.str(a.media_type);
        out.end_record(at);
      }
    });
    group(Opcode::MetadataIndex, [&] {
      for (const auto& m : metadata_indexes) {
        const std::size_t at = out.begin_record(static_cast<std::uint8_t>(Opcode::MetadataIndex));
        out.u64(m.offset);
        out.u64(m.length);
        out.str(m.name);
        out.end_record(at);
      }
    });
    const std::uint64_t summary_offset_start = position + out.size();
    for (const auto& g : groups) {
      const std::size_t at = out.begin_record(static_cast<std::uint8_t>(Opcode::SummaryOffset));
      out.u8(static_cast<std::uint8_t>(g.opcode));
      out.u64(g.start);
      out.u64(g.length);
      out.end_record(at);
    }
    // Footer: its CRC covers the summary, the summary offsets and the footer up to the CRC field.
    out.u8(static_cast<std::uint8_t>(Opcode::Footer));
    out.u64(kFooterRecordSize - kRecordHeaderSize);
    out.u64(summary_start);
    out.u64(summary_offset_start);
    const std::uint32_t summary_crc = crc32(out.data() + summary_at, out.size() - summary_at);
    out.u32(summary_crc);
    out.raw(kMagic.data(), kMagic.size());
    write_out(out.data(), out.size());
    if (::close(fd) != 0) {
      fd = -1;
      fail(std::string("close failed: ") + std::strerror(errno));
    }
    fd = -1;
  }
};

Writer::Writer() = default;

Writer::~Writer() {
  try {
    close();
  } catch (...) {
    // Destructors do not throw; close() explicitly to see the error.
  }
}

bool Writer::is_open() const { return impl_ && impl_->fd >= 0; }

void Writer::open(const std::string& path, const WriterOptions& options) {
  if (is_open()) throw WriteError(path_ + ": already open");
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->options = options;
  if (impl->options.chunk_size == 0) impl->options.chunk_size = 1;
  impl->compressor = std::make_unique<detail::Compressor>(options.compression, options.compression_level);
  impl->fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (impl->fd < 0) throw WriteError(path + ": cannot create: " + std::strerror(errno));
  impl->chunk.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(options.chunk_size, 64U << 20)) + 4096);
  path_ = path;
  impl_ = std::move(impl);

  detail::ByteBuffer& b = impl_->out;
  b.clear();
  b.raw(kMagic.data(), kMagic.size());
  const std::size_t at = b.begin_record(static_cast<std::uint8_t>(Opcode::Header));
  b.str(options.profile);
  b.str(options.library);
  b.end_record(at);
  impl_->write_out(b.data(), b.size());
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  if (!is_open()) throw WriteError(path_ + ": add_schema on a closed writer");
  for (const auto& s : impl_->schemas)
    if (s.name == name && s.encoding == encoding && s.data == data) return s.id;
  if (impl_->schemas.size() >= 0xFFFF) impl_->fail("too many schemas");
  SchemaEntry s{static_cast<std::uint16_t>(impl_->schemas.size() + 1), name, encoding, data};
  detail::ByteBuffer b;
  encode_schema(b, s);
  impl_->write_out(b.data(), b.size());
  impl_->schemas.push_back(std::move(s));
  return impl_->schemas.back().id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic,
                                  const std::string& message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  if (!is_open()) throw WriteError(path_ + ": add_channel on a closed writer");
  if (schema_id > impl_->schemas.size())
    impl_->fail("add_channel '" + topic + "': unknown schema id " + std::to_string(schema_id));
  if (impl_->channels.size() >= 0xFFFF) impl_->fail("too many channels");
  ChannelEntry c;
  c.id = static_cast<std::uint16_t>(impl_->channels.size() + 1);
  c.schema_id = schema_id;
  c.topic = topic;
  c.message_encoding = message_encoding;
  c.metadata = metadata;
  detail::ByteBuffer b;
  encode_channel(b, c);
  impl_->write_out(b.data(), b.size());
  impl_->channels.push_back(std::move(c));
  return impl_->channels.back().id;
}

void Writer::add_attachment(const std::string& name, const std::string& media_type, const std::string& data,
                            std::uint64_t log_time, std::uint64_t create_time) {
  if (!is_open()) throw WriteError(path_ + ": add_attachment '" + name + "' on a closed writer");
  detail::ByteBuffer b;
  b.reserve(kRecordHeaderSize + 8 + 8 + 4 + name.size() + 4 + media_type.size() + 8 + data.size() + 4);
  const std::size_t at = b.begin_record(static_cast<std::uint8_t>(Opcode::Attachment));
  b.u64(log_time);
  b.u64(create_time);
  b.str(name);
  b.str(media_type);
  b.u64(data.size());  // Bytes with a uint64 length, unlike a String
  b.raw(data.data(), data.size());
  // The CRC covers every field before it: from log_time to the end of data.
  b.u32(crc32(b.data() + kRecordHeaderSize, b.size() - kRecordHeaderSize));
  b.end_record(at);
  const std::uint64_t offset = impl_->position;
  impl_->write_out(b.data(), b.size());
  impl_->attachment_indexes.push_back({offset, b.size(), log_time, create_time, data.size(), name, media_type});
}

void Writer::add_metadata(const std::string& name, const std::map<std::string, std::string>& entries) {
  if (!is_open()) throw WriteError(path_ + ": add_metadata '" + name + "' on a closed writer");
  detail::ByteBuffer b;
  const std::size_t at = b.begin_record(static_cast<std::uint8_t>(Opcode::Metadata));
  b.str(name);
  b.string_map(entries);
  b.end_record(at);
  const std::uint64_t offset = impl_->position;
  impl_->write_out(b.data(), b.size());
  impl_->metadata_indexes.push_back({offset, b.size(), name});
}

void Writer::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time, std::uint64_t publish_time,
                   const void* data, std::size_t size) {
  if (!impl_ || impl_->fd < 0) throw WriteError(path_ + ": write on a closed writer");
  Impl& w = *impl_;
  if (channel_id == 0 || channel_id > w.channels.size())
    w.fail("write: unknown channel id " + std::to_string(channel_id));
  ChannelEntry& channel = w.channels[channel_id - 1];

  const std::uint64_t offset = w.chunk.size();
  std::uint8_t* p = w.chunk.extend(kMessageRecordOverhead + size);
  p[0] = static_cast<std::uint8_t>(Opcode::Message);
  detail::ByteBuffer::put_le(p + 1, kMessageRecordOverhead - kRecordHeaderSize + size, 8);
  detail::ByteBuffer::put_le(p + 9, channel_id, 2);
  detail::ByteBuffer::put_le(p + 11, sequence, 4);
  detail::ByteBuffer::put_le(p + 15, log_time, 8);
  detail::ByteBuffer::put_le(p + 23, publish_time, 8);
  if (size > 0) std::memcpy(p + kMessageRecordOverhead, data, size);

  if (channel.index.empty()) w.chunk_channels.push_back(channel_id);
  channel.index.emplace_back(log_time, offset);
  ++channel.message_count;

  if (w.chunk_messages == 0) {
    w.chunk_start_time = log_time;
    w.chunk_end_time = log_time;
  } else {
    w.chunk_start_time = std::min(w.chunk_start_time, log_time);
    w.chunk_end_time = std::max(w.chunk_end_time, log_time);
  }
  ++w.chunk_messages;
  if (w.message_count == 0) {
    w.message_start_time = log_time;
    w.message_end_time = log_time;
  } else {
    w.message_start_time = std::min(w.message_start_time, log_time);
    w.message_end_time = std::max(w.message_end_time, log_time);
  }
  ++w.message_count;
  w.message_bytes += size;

  if (w.chunk.size() >= w.options.chunk_size ||
      (w.options.chunk_duration_ns > 0 && w.chunk_end_time - w.chunk_start_time >= w.options.chunk_duration_ns))
    w.flush_chunk();
}

void Writer::flush_chunk() {
  if (!is_open()) return;
  impl_->flush_chunk();
}

void Writer::close() {
  if (!is_open()) return;
  impl_->close();
}

WriterStatistics Writer::statistics() const {
  WriterStatistics s;
  if (!impl_) return s;
  s.message_count = impl_->message_count;
  s.message_bytes = impl_->message_bytes;
  s.chunk_count = impl_->chunk_indexes.size();
  s.file_bytes = impl_->position;
  s.message_start_time = impl_->message_start_time;
  s.message_end_time = impl_->message_end_time;
  for (const auto& c : impl_->channels) s.channel_message_counts[c.id] = c.message_count;
  return s;
}

}  // namespace fcs::mcap
