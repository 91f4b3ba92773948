#pragma once
// MCAP reader (https://mcap.dev/spec) for files from any conforming writer.
//
// Opening reads the Header and, when the file ends in a valid Footer, the summary (schemas,
// channels, statistics, chunk, attachment and metadata indexes; its CRC checked). read() then
// delivers the messages:
//   - without filters, by one sequential pass over the data section, checking the data section
//     CRC, every chunk's CRC and the counts against the summary's statistics;
//   - with topic / time filters on an indexed, chunked file, by seeking to the chunks that can
//     hold what is asked for (the chunk indexes), checking each chunk's CRC;
//   - on a file without a usable summary (a recorder killed mid-run, a truncated copy, a damaged
//     footer), by the sequential pass, up to the damage.
// Damage never loses what precedes it: read() delivers every message of every intact chunk
// before the damage (and after it, while the record framing holds), and reports each problem
// with the file, the byte offset and what is wrong, e.g.
//   "run.mcap: truncated at byte 1048580 inside a Chunk record (offset 1040000, 9000 content bytes declared)"
//   "run.mcap: chunk CRC mismatch at offset 2104 (stored 0x1a2b3c4d, computed 0x99aa0011)"
// A file that is not MCAP at all fails at construction with ReadError ("not an MCAP file (bad magic)").
//
// Attachments and Metadata records (files and string maps stored beside the messages) are kept by
// every sequential pass of read(), and read_attachments() reads just them; a damaged file yields
// those written before the damage.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fcs/mcap/format.hpp"

namespace fcs::mcap {

enum class ProblemKind {
  NotMcap,        // bad magic, no Header: not an MCAP file
  Io,             // cannot open / read the file
  Truncated,      // the file ends inside a record
  NotClosed,      // the file ends on a record boundary but without Data End (writer did not close it)
  CrcMismatch,    // a chunk, the data section or the summary does not match its CRC
  Corrupt,        // a record is malformed (bad opcode, lengths, undecompressible chunk, unknown channel)
  Unsupported,    // a chunk compression this reader does not have
  IndexMismatch,  // the summary disagrees with the data (statistics, chunk index)
};

struct Problem {
  ProblemKind kind;
  std::uint64_t offset;  // byte offset in the file where the problem is
  std::string message;   // a full sentence naming the file, the offset and what is wrong
};

// Thrown by Reader's constructor when the file cannot be read at all (missing, not MCAP, no Header).
class ReadError : public std::runtime_error {
 public:
  explicit ReadError(Problem p) : std::runtime_error(p.message), problem_(std::move(p)) {}
  const Problem& problem() const { return problem_; }

 private:
  Problem problem_;
};

struct Header {
  std::string profile;
  std::string library;
};

struct Schema {
  std::uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::string data;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;
  std::map<std::string, std::string> metadata;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct ChunkIndex {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;
  std::uint64_t chunk_length = 0;
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

// An Attachment record: a file stored in the recording. Its CRC has been checked (one that does not
// match is reported and left out).
struct Attachment {
  std::uint64_t offset = 0;       // of the record in the file
  std::uint64_t log_time = 0;     // ns
  std::uint64_t create_time = 0;  // ns
  std::string name;
  std::string media_type;
  std::string data;
};

// A Metadata record: a name and its string pairs.
struct Metadata {
  std::uint64_t offset = 0;  // of the record in the file
  std::string name;
  std::map<std::string, std::string> metadata;
};

// The summary's index records of the attachments and metadata (offset and length of the record).
struct AttachmentIndex {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::uint64_t log_time = 0;
  std::uint64_t create_time = 0;
  std::uint64_t data_size = 0;
  std::string name;
  std::string media_type;
};

struct MetadataIndex {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::string name;
};

// One message, as delivered to the callback. `data` points into the reader's buffers and is valid
// only during the callback: copy what you keep.
struct Message {
  const Channel* channel = nullptr;  // never null
  const Schema* schema = nullptr;    // null when the channel has no schema
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;      // ns
  std::uint64_t publish_time = 0;  // ns
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  std::uint64_t record_offset = 0;  // file offset of the Chunk (or Message) record holding it
};

struct ReadOptions {
  std::vector<std::string> topics;          // deliver only these topics; empty: all
  std::optional<std::uint64_t> start_time;  // deliver only log_time >= start_time (ns)
  std::optional<std::uint64_t> end_time;    // and log_time <= end_time (ns)
};

struct ReadResult {
  std::uint64_t messages = 0;     // messages delivered
  std::uint64_t chunks = 0;       // chunks decoded
  bool indexed = false;           // the summary was used (and is intact)
  bool reached_data_end = false;  // the sequential pass reached the Data End record
  std::vector<Problem> problems;  // every problem found, in file order; empty: intact
  bool ok() const { return problems.empty(); }
  // The problems, one per line ("" when none).
  std::string describe() const;
};

class Reader {
 public:
  // Opens the file and reads the Header and the summary. Throws ReadError for a missing or
  // unreadable file, a file that is not MCAP, or one too short to hold a Header.
  explicit Reader(const std::string& path);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  const std::string& path() const;
  std::uint64_t file_size() const;
  const Header& header() const;
  // True when the file ends in a Footer whose summary is present, parses and matches its CRC.
  bool indexed() const;
  // Why the summary is not used, when it is not (no footer, no summary, summary CRC mismatch).
  const std::optional<Problem>& summary_problem() const;
  // Schemas and channels: the summary's after construction; after read(), also every one the
  // sequential pass found.
  const std::map<std::uint16_t, Schema>& schemas() const;
  const std::map<std::uint16_t, Channel>& channels() const;
  const std::optional<Statistics>& statistics() const;             // from the summary
  const std::vector<ChunkIndex>& chunk_indexes() const;            // from the summary, in file order
  const std::vector<AttachmentIndex>& attachment_indexes() const;  // from the summary
  const std::vector<MetadataIndex>& metadata_indexes() const;      // from the summary
  // The Attachment and Metadata records the last sequential pass of read() (not one that seeks
  // through the chunk indexes) or the last read_attachments() found, in file order.
  const std::vector<Attachment>& attachments() const;
  const std::vector<Metadata>& metadata() const;

  using MessageCallback = std::function<void(const Message&)>;
  // Delivers the messages (in file order) and reports what is damaged; see the file comment.
  // Never throws for damage in the file (only for exceptions thrown by the callback).
  ReadResult read(const MessageCallback& on_message, const ReadOptions& options = {});
  // Reads the Attachment and Metadata records only (then in attachments() and metadata()): through
  // the summary's indexes when the file is indexed and its statistics count as many as it indexes,
  // otherwise (or when an index points at no such record: reported) by a sequential pass that skips
  // the chunks undecoded, up to any damage, which it reports as read() does. ReadResult::messages
  // is 0.
  ReadResult read_attachments();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fcs::mcap
