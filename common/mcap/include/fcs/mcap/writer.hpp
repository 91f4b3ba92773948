#pragma once
// MCAP writer (https://mcap.dev/spec): chunked, indexed, CRC-protected files.
//
// Layout written:
//   Magic, Header,
//   { Schema | Channel | Attachment | Metadata }   written straight to the data section when added,
//   { Chunk, Message Index... }     one per chunk: a single write(2) of the whole group,
//   Data End (data section CRC),
//   Summary: Schema..., Channel..., Statistics, Chunk Index..., Attachment Index...,
//   Metadata Index..., Summary Offset... (one per group), Footer (summary CRC), Magic.
//
// Crash safety: every chunk, together with its message indexes, reaches the kernel in one write(2)
// when it is closed, and nothing is buffered in user space between chunks. A process killed with
// SIGKILL therefore leaves a file whose complete chunks a linear reader recovers (fcs::mcap::Reader
// does); only the messages of the chunk being filled are lost. Bound that loss with
// WriterOptions::chunk_duration_ns.
//
// Hot path: write() appends the Message record into a reused chunk buffer and a (log time,
// offset) pair into a reused per-channel index; no allocation per message once the buffers have
// grown to a chunk's size. Not thread-safe: serialise calls from several threads yourself.

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "fcs/mcap/format.hpp"

namespace fcs::mcap {

// I/O failure or misuse (unknown channel, write after close). what() names the file.
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct WriterOptions {
  std::string profile;               // Header profile; "" (no well-known profile) by default
  std::string library = "fcs_mcap";  // Header library string
  Compression compression = Compression::Zstd;
  int compression_level = 0;            // 0: the library's default (zstd 3, lz4 fast)
  std::uint64_t chunk_size = 1u << 20;  // close a chunk once its uncompressed records reach this (1 MiB)
  std::uint64_t chunk_duration_ns = 0;  // and/or once its log times span this (ns); 0: size only
};

// Totals of what has been written so far.
struct WriterStatistics {
  std::uint64_t message_count = 0;
  std::uint64_t message_bytes = 0;       // payload bytes of all messages
  std::uint64_t chunk_count = 0;         // chunks closed (written) so far
  std::uint64_t file_bytes = 0;          // bytes handed to the kernel so far
  std::uint64_t message_start_time = 0;  // earliest log time (ns), 0 without messages
  std::uint64_t message_end_time = 0;    // latest log time (ns)
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

class Writer {
 public:
  Writer();
  ~Writer();  // closes an open file (errors are swallowed there: call close() to see them)
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Creates (truncates) the file and writes Magic + Header. Throws WriteError.
  void open(const std::string& path, const WriterOptions& options = {});
  bool is_open() const;
  const std::string& path() const { return path_; }

  // Registers a schema (e.g. encoding "omgidl", data = IDL text); returns its id (1, 2, ...).
  // The same (name, encoding, data) registered twice returns the first id.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  // Registers a channel (e.g. message_encoding "cdr"); returns its id (1, 2, ...). schema_id 0:
  // no schema.
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});

  // An Attachment record (a file: name, media type, its bytes, with their CRC), written to the data
  // section at once in one write(2), so that a recorder killed later keeps it. Times in ns.
  void add_attachment(const std::string& name, const std::string& media_type, const std::string& data,
                      std::uint64_t log_time = 0, std::uint64_t create_time = 0);
  // A Metadata record (a name and string pairs), written like an attachment.
  void add_metadata(const std::string& name, const std::map<std::string, std::string>& entries);

  // Appends one message. log_time / publish_time in ns. sequence: the publisher's counter.
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time, std::uint64_t publish_time,
             const void* data, std::size_t size);

  // Closes the current chunk now (writes it and its indexes). No-op without buffered messages.
  void flush_chunk();
  // Closes the last chunk, writes Data End, the summary, the footer and the magic, and closes the
  // file. Throws WriteError. Idempotent.
  void close();

  // A snapshot (cheap: a few counters and one map entry per channel).
  WriterStatistics statistics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
};

}  // namespace fcs::mcap
