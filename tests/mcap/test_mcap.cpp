// fcs_mcap: writer/reader round trips with each compression, damaged files (truncated at many cut
// points, a recorder killed with SIGKILL, every single byte flipped), files that are not MCAP.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "fcs/mcap/reader.hpp"
#include "fcs/mcap/writer.hpp"

namespace fs = std::filesystem;
using namespace fcs::mcap;

namespace {

struct Recorded {
  std::uint16_t channel;
  std::uint32_t sequence;
  std::uint64_t log_time;
  std::uint64_t publish_time;
  std::vector<std::uint8_t> data;
  bool operator==(const Recorded& o) const {
    return channel == o.channel && sequence == o.sequence && log_time == o.log_time && publish_time == o.publish_time &&
           data == o.data;
  }
};

class TempDir {
 public:
  TempDir() {
    // Memory-backed when there is /dev/shm: the damage tests write tens of thousands of files.
    std::string tmpl = fs::is_directory("/dev/shm") ? "/dev/shm/fcs-mcap-test-XXXXXX" : "/tmp/fcs-mcap-test-XXXXXX";
    const char* d = ::mkdtemp(tmpl.data());
    if (d == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = d;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes, std::size_t n) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(n));
}

const std::string kIdl = "module t { struct A { long long step; double x[3]; }; struct B { string<8> s; }; };";

// Writes `steps` steps on three channels (sizes 0..~300 bytes, one channel at a tenth of the rate).
std::vector<Recorded> write_sample(const std::string& path, const WriterOptions& options, int steps) {
  Writer w;
  w.open(path, options);
  const std::uint16_t sa = w.add_schema("t::A", "omgidl", kIdl);
  const std::uint16_t sb = w.add_schema("t::B", "omgidl", kIdl);
  EXPECT_EQ(w.add_schema("t::A", "omgidl", kIdl), sa);  // same schema twice: same id
  const std::uint16_t c1 = w.add_channel(sa, "fcs/a", "cdr", {{"dds_type", "t::A"}, {"qos", "reliable"}});
  const std::uint16_t c2 = w.add_channel(sb, "fcs/b", "cdr");
  const std::uint16_t c3 = w.add_channel(0, "fcs/raw", "");
  std::mt19937 rng(42);
  std::vector<Recorded> all;
  std::vector<std::uint32_t> seq(4, 0);
  for (int i = 0; i < steps; ++i) {
    for (std::uint16_t ch : {c1, c2, c3}) {
      if (ch == c3 && i % 10 != 0) continue;
      Recorded r;
      r.channel = ch;
      r.sequence = ++seq[ch];
      r.log_time = 1000000000ULL + static_cast<std::uint64_t>(i) * 1000000ULL + ch;
      r.publish_time = r.log_time - 1234;
      r.data.resize(ch == c3 ? (i % 3 == 0 ? 0 : 300) : 20 + rng() % 80);
      for (auto& b : r.data) b = static_cast<std::uint8_t>(rng() % 7);  // compressible
      w.write(r.channel, r.sequence, r.log_time, r.publish_time, r.data.data(), r.data.size());
      all.push_back(std::move(r));
    }
  }
  w.close();
  return all;
}

std::vector<Recorded> read_all(Reader& reader, ReadResult* result, const ReadOptions& options = {}) {
  std::vector<Recorded> got;
  *result = reader.read(
      [&](const Message& m) {
        got.push_back({m.channel->id, m.sequence, m.log_time, m.publish_time,
                       std::vector<std::uint8_t>(m.data, m.data + m.size)});
      },
      options);
  return got;
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

bool is_prefix(const std::vector<Recorded>& prefix, const std::vector<Recorded>& all) {
  if (prefix.size() > all.size()) return false;
  return std::equal(prefix.begin(), prefix.end(), all.begin());
}

class RoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(RoundTrip, EveryMessageComesBackIndexedAndSequential) {
  TempDir dir;
  const std::string path = dir.file("round.mcap");
  WriterOptions opt;
  opt.compression = GetParam();
  opt.chunk_size = 8 * 1024;
  const auto written = write_sample(path, opt, 2000);

  Reader reader(path);
  EXPECT_TRUE(reader.indexed()) << (reader.summary_problem() ? reader.summary_problem()->message : "");
  EXPECT_EQ(reader.header().library, "fcs_mcap");
  EXPECT_EQ(reader.header().profile, "");
  ASSERT_EQ(reader.schemas().size(), 2U);
  EXPECT_EQ(reader.schemas().at(1).name, "t::A");
  EXPECT_EQ(reader.schemas().at(1).encoding, "omgidl");
  EXPECT_EQ(reader.schemas().at(1).data, kIdl);
  ASSERT_EQ(reader.channels().size(), 3U);
  EXPECT_EQ(reader.channels().at(1).topic, "fcs/a");
  EXPECT_EQ(reader.channels().at(1).message_encoding, "cdr");
  EXPECT_EQ(reader.channels().at(1).metadata.at("qos"), "reliable");
  EXPECT_EQ(reader.channels().at(3).schema_id, 0);
  ASSERT_TRUE(reader.statistics().has_value());
  EXPECT_EQ(reader.statistics()->message_count, written.size());
  EXPECT_EQ(reader.statistics()->channel_message_counts.at(3), 200U);
  EXPECT_EQ(reader.statistics()->chunk_count, reader.chunk_indexes().size());
  EXPECT_GT(reader.chunk_indexes().size(), 10U);
  for (const auto& ci : reader.chunk_indexes()) {
    EXPECT_EQ(ci.compression, compression_name(GetParam()));
    EXPECT_FALSE(ci.message_index_offsets.empty());
    EXPECT_LE(ci.message_start_time, ci.message_end_time);
  }
  EXPECT_EQ(reader.statistics()->message_start_time, written.front().log_time);
  EXPECT_EQ(reader.statistics()->message_end_time, written.back().log_time);

  ReadResult result;
  const auto got = read_all(reader, &result);
  EXPECT_TRUE(result.ok()) << result.describe();
  EXPECT_TRUE(result.reached_data_end);
  EXPECT_EQ(result.chunks, reader.chunk_indexes().size());
  EXPECT_TRUE(got == written);

  // Filtered reads go through the chunk indexes.
  ReadOptions only_b;
  only_b.topics = {"fcs/b"};
  only_b.start_time = written[300].log_time;
  only_b.end_time = written[900].log_time;
  const auto b = read_all(reader, &result, only_b);
  EXPECT_TRUE(result.ok()) << result.describe();
  std::vector<Recorded> expected_b;
  for (const auto& r : written)
    if (r.channel == 2 && r.log_time >= *only_b.start_time && r.log_time <= *only_b.end_time) expected_b.push_back(r);
  EXPECT_TRUE(b == expected_b);
  EXPECT_LT(result.chunks, reader.chunk_indexes().size());
}

INSTANTIATE_TEST_SUITE_P(Compressions, RoundTrip,
                         ::testing::Values(Compression::None, Compression::Zstd, Compression::Lz4), [](const auto& tp) {
                           return tp.param == Compression::None ? std::string("none")
                                                                : std::string(compression_name(tp.param));
                         });

TEST(Writer, EmptyFileIsValid) {
  TempDir dir;
  const std::string path = dir.file("empty.mcap");
  {
    Writer w;
    w.open(path);
    w.close();
    w.close();  // idempotent
  }
  Reader reader(path);
  EXPECT_TRUE(reader.indexed());
  ReadResult result;
  EXPECT_TRUE(read_all(reader, &result).empty());
  EXPECT_TRUE(result.ok()) << result.describe();
  EXPECT_EQ(reader.statistics()->message_count, 0U);
}

TEST(Writer, ChunksCloseByTimeAndOnFlush) {
  TempDir dir;
  const std::string path = dir.file("time.mcap");
  WriterOptions opt;
  opt.chunk_duration_ns = 100000000;  // 100 ms
  Writer w;
  w.open(path, opt);
  const std::uint16_t ch = w.add_channel(0, "x", "");
  const std::uint8_t byte = 7;
  for (int i = 0; i < 1000; ++i)
    w.write(ch, 0, static_cast<std::uint64_t>(i) * 1000000ULL, 0, &byte, 1);  // 1 s at 1 kHz
  EXPECT_GE(w.statistics().chunk_count, 9U);
  w.write(ch, 0, 1000000000ULL, 0, &byte, 1);
  const auto before = w.statistics().chunk_count;
  w.flush_chunk();
  EXPECT_EQ(w.statistics().chunk_count, before + 1);
  w.flush_chunk();  // nothing buffered: no empty chunk
  EXPECT_EQ(w.statistics().chunk_count, before + 1);
  w.close();
  Reader reader(path);
  ReadResult result;
  EXPECT_EQ(read_all(reader, &result).size(), 1001U);
  EXPECT_TRUE(result.ok()) << result.describe();
}

TEST(Writer, RejectsMisuse) {
  TempDir dir;
  Writer w;
  EXPECT_THROW(w.write(1, 0, 0, 0, nullptr, 0), WriteError);
  EXPECT_THROW(w.open(dir.file("no/such/dir/x.mcap")), WriteError);
  w.open(dir.file("x.mcap"));
  EXPECT_THROW(w.write(1, 0, 0, 0, nullptr, 0), WriteError);  // no channel 1
  EXPECT_THROW(w.add_channel(5, "t", "cdr"), WriteError);     // no schema 5
}

// Every cut point of a chunked file: the reader delivers exactly the messages of the chunks that
// are complete before the cut, and says where and why the file ends.
TEST(Damage, TruncatedFileDeliversTheCompleteChunks) {
  TempDir dir;
  const std::string path = dir.file("full.mcap");
  WriterOptions opt;
  opt.chunk_size = 4 * 1024;
  const auto written = write_sample(path, opt, 600);
  const auto bytes = read_bytes(path);
  Reader full(path);
  ASSERT_TRUE(full.indexed());
  const auto& chunks = full.chunk_indexes();
  ASSERT_GT(chunks.size(), 5U);
  // Messages per chunk, in file order.
  std::vector<std::uint64_t> ends;  // end offset of each chunk record
  std::vector<std::size_t> cumulative;
  {
    std::size_t n = 0;
    for (const auto& ci : chunks) {
      n += [&] {
        std::size_t k = 0;
        for (const auto& [id, off] : ci.message_index_offsets) {
          (void)off;
          for (const auto& r : written)
            if (r.channel == id && r.log_time >= ci.message_start_time && r.log_time <= ci.message_end_time) ++k;
        }
        return k;
      }();
      ends.push_back(ci.chunk_start_offset + ci.chunk_length);
      cumulative.push_back(n);
    }
  }
  const std::uint64_t data_end =
      chunks.back().chunk_start_offset + chunks.back().chunk_length + chunks.back().message_index_length;

  std::vector<std::size_t> cuts;
  for (std::size_t c = 0; c < bytes.size(); c += 97) cuts.push_back(c);
  for (const auto& ci : chunks)
    for (std::int64_t d = -2; d <= 10; ++d)
      cuts.push_back(static_cast<std::size_t>(static_cast<std::int64_t>(ci.chunk_start_offset) + d));
  cuts.push_back(bytes.size() - 1);
  const std::string cut_path = dir.file("cut.mcap");
  int checked = 0;
  for (std::size_t cut : cuts) {
    if (cut >= bytes.size()) continue;
    write_bytes(cut_path, bytes, cut);
    std::unique_ptr<Reader> reader;
    try {
      reader = std::make_unique<Reader>(cut_path);
    } catch (const ReadError& e) {
      // Only a cut inside the magic or the Header may refuse to open.
      EXPECT_LT(cut, chunks.front().chunk_start_offset) << e.what();
      EXPECT_NE(std::string(e.what()).find(cut_path), std::string::npos);
      continue;
    }
    EXPECT_FALSE(reader->indexed()) << "cut " << cut;
    ReadResult result;
    const auto got = read_all(*reader, &result);
    ++checked;
    EXPECT_TRUE(is_prefix(got, written)) << "cut " << cut;
    std::size_t expected = 0;
    for (std::size_t k = 0; k < ends.size(); ++k)
      if (ends[k] <= cut) expected = cumulative[k];
    EXPECT_EQ(got.size(), expected) << "cut " << cut;
    ASSERT_FALSE(result.problems.empty()) << "cut " << cut;
    const Problem& p = result.problems.front();
    if (cut >= data_end + kDataEndRecordSize) {
      EXPECT_TRUE(result.reached_data_end) << "cut " << cut;
      EXPECT_EQ(got.size(), written.size());
      EXPECT_EQ(p.kind, ProblemKind::NotClosed) << p.message;
    } else {
      EXPECT_TRUE(p.kind == ProblemKind::Truncated || p.kind == ProblemKind::NotClosed) << p.message;
      EXPECT_NE(p.message.find(cut_path + ": "), std::string::npos) << p.message;
      if (p.kind == ProblemKind::Truncated) {
        EXPECT_NE(p.message.find("truncated at byte " + std::to_string(cut)), std::string::npos) << p.message;
      }
    }
  }
  EXPECT_GT(checked, 100);

  // The message a user sees for a cut inside a chunk.
  const std::size_t inside = static_cast<std::size_t>(chunks[3].chunk_start_offset + 100);
  write_bytes(cut_path, bytes, inside);
  Reader reader(cut_path);
  ReadResult result;
  read_all(reader, &result);
  ASSERT_EQ(result.problems.size(), 1U);
  EXPECT_TRUE(starts_with(result.problems[0].message, cut_path + ": truncated at byte " + std::to_string(inside) +
                                                          " inside a Chunk record (offset " +
                                                          std::to_string(chunks[3].chunk_start_offset) + ", "))
      << result.problems[0].message;
}

// A writer killed with SIGKILL mid-chunk: everything of the closed chunks is readable.
TEST(Damage, WriterKilledWithSigkillLeavesReadableChunks) {
  TempDir dir;
  const std::string path = dir.file("killed.mcap");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    Writer w;
    WriterOptions opt;
    opt.chunk_size = 2048;
    w.open(path, opt);
    const std::uint16_t ch = w.add_channel(w.add_schema("t::A", "omgidl", kIdl), "fcs/a", "cdr");
    std::uint8_t payload[64] = {};
    for (std::uint32_t i = 1; i <= 1000; ++i) {
      std::memcpy(payload, &i, sizeof i);
      w.write(ch, i, i * 1000ULL, i * 1000ULL, payload, sizeof payload);
    }
    ::kill(::getpid(), SIGKILL);  // mid-chunk, no close
    ::_exit(3);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_EQ(WTERMSIG(status), SIGKILL);

  Reader reader(path);
  EXPECT_FALSE(reader.indexed());
  ASSERT_TRUE(reader.summary_problem().has_value());
  ReadResult result;
  const auto got = read_all(reader, &result);
  ASSERT_EQ(result.problems.size(), 1U);
  EXPECT_EQ(result.problems[0].kind, ProblemKind::NotClosed) << result.problems[0].message;
  EXPECT_NE(result.problems[0].message.find("without a Data End record"), std::string::npos);
  // 2048-byte chunks of 95-byte records: all but the last partial chunk (< 22 messages) are there.
  EXPECT_GT(got.size(), 1000U - 22U);
  EXPECT_LT(got.size(), 1000U);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].sequence, i + 1);
    std::uint32_t v = 0;
    std::memcpy(&v, got[i].data.data(), sizeof v);
    EXPECT_EQ(v, i + 1);
  }
}

// Every byte of a small file flipped in turn: the reader either refuses the file (magic, Header)
// or reports a problem; it never crashes and never reports a damaged file as intact.
TEST(Damage, EveryFlippedByteIsDetected) {
  TempDir dir;
  for (Compression c : {Compression::Zstd, Compression::Lz4, Compression::None}) {
    const std::string path = dir.file("flip-src.mcap");
    WriterOptions opt;
    opt.compression = c;
    opt.chunk_size = 1024;
    const auto written = write_sample(path, opt, 40);
    const auto bytes = read_bytes(path);
    const std::string flip_path = dir.file("flip.mcap");
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      auto damaged = bytes;
      damaged[i] ^= 0x10;
      write_bytes(flip_path, damaged, damaged.size());
      try {
        Reader reader(flip_path);
        ReadResult result;
        const auto got = read_all(reader, &result);
        EXPECT_FALSE(result.ok()) << "byte " << i << " of " << bytes.size() << " flipped, compression "
                                  << compression_name(c);
        EXPECT_LE(got.size(), written.size() + 1);
      } catch (const ReadError& e) {
        EXPECT_TRUE(e.problem().kind == ProblemKind::NotMcap || e.problem().kind == ProblemKind::Corrupt ||
                    e.problem().kind == ProblemKind::Truncated)
            << e.what();
      }
    }
  }
}

TEST(Damage, ChunkCrcMismatchNamesTheChunkAndKeepsTheOthers) {
  TempDir dir;
  const std::string path = dir.file("crc.mcap");
  WriterOptions opt;
  opt.compression = Compression::None;  // so that a flipped payload byte decompresses fine
  opt.chunk_size = 4096;
  const auto written = write_sample(path, opt, 400);
  Reader intact(path);
  const auto chunks = intact.chunk_indexes();
  ASSERT_GT(chunks.size(), 4U);
  auto bytes = read_bytes(path);
  const ChunkIndex& victim = chunks[2];
  bytes[victim.chunk_start_offset + victim.chunk_length - 10] ^= 0x01;  // inside the records
  const std::string damaged = dir.file("damaged.mcap");
  write_bytes(damaged, bytes, bytes.size());

  Reader reader(damaged);
  EXPECT_TRUE(reader.indexed());  // the summary is intact
  ReadResult result;
  const auto got = read_all(reader, &result);
  ASSERT_GE(result.problems.size(), 2U);  // the chunk CRC, then the data section CRC
  EXPECT_EQ(result.problems[0].kind, ProblemKind::CrcMismatch);
  EXPECT_EQ(result.problems[0].offset, victim.chunk_start_offset);
  EXPECT_TRUE(starts_with(result.problems[0].message, damaged + ": chunk CRC mismatch at offset " +
                                                          std::to_string(victim.chunk_start_offset) + " (stored 0x"))
      << result.problems[0].message;
  bool data_crc = false;
  for (const auto& p : result.problems) data_crc |= p.message.find("data section CRC mismatch") != std::string::npos;
  EXPECT_TRUE(data_crc) << result.describe();
  // Everything but the victim chunk's messages.
  std::size_t in_victim = 0;
  for (const auto& r : written)
    if (r.log_time >= victim.message_start_time && r.log_time <= victim.message_end_time) ++in_victim;
  EXPECT_EQ(got.size(), written.size() - in_victim);
  // Messages before the damage come first and complete.
  std::size_t before = 0;
  for (const auto& r : written)
    if (r.log_time < victim.message_start_time) ++before;
  EXPECT_TRUE(std::equal(written.begin(), written.begin() + static_cast<std::ptrdiff_t>(before), got.begin()));
}

TEST(Damage, SummaryCrcMismatchFallsBackToTheSequentialPass) {
  TempDir dir;
  const std::string path = dir.file("sum.mcap");
  const auto written = write_sample(path, {}, 300);
  auto bytes = read_bytes(path);
  Reader intact(path);
  bytes[bytes.size() - 8 - kFooterRecordSize - 20] ^= 0x40;  // in the summary offsets
  write_bytes(path, bytes, bytes.size());
  Reader reader(path);
  EXPECT_FALSE(reader.indexed());
  ASSERT_TRUE(reader.summary_problem().has_value());
  EXPECT_EQ(reader.summary_problem()->kind, ProblemKind::CrcMismatch);
  ReadResult result;
  const auto got = read_all(reader, &result);
  EXPECT_TRUE(got == written);
  ASSERT_EQ(result.problems.size(), 1U);
  EXPECT_NE(result.problems[0].message.find("summary CRC mismatch at offset"), std::string::npos)
      << result.problems[0].message;
}

TEST(NotMcap, TextFileEmptyFileAndMissingFile) {
  TempDir dir;
  const std::string text = dir.file("notes.txt");
  { std::ofstream(text) << "step,sim_time_s\n0,0\n1,0.001\n"; }
  try {
    Reader r(text);
    FAIL() << "opened a text file";
  } catch (const ReadError& e) {
    EXPECT_EQ(e.problem().kind, ProblemKind::NotMcap);
    EXPECT_EQ(std::string(e.what()), text + ": not an MCAP file (bad magic)");
  }
  const std::string empty = dir.file("empty.mcap");
  { std::ofstream(empty).flush(); }
  try {
    Reader r(empty);
    FAIL() << "opened an empty file";
  } catch (const ReadError& e) {
    EXPECT_EQ(e.problem().kind, ProblemKind::NotMcap);
    EXPECT_NE(std::string(e.what()).find("not an MCAP file (bad magic"), std::string::npos);
  }
  try {
    Reader r(dir.file("missing.mcap"));
    FAIL() << "opened a missing file";
  } catch (const ReadError& e) {
    EXPECT_EQ(e.problem().kind, ProblemKind::Io);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

// ---------------------------------------------------------------- attachments and metadata

// Binary data (NULs, every byte value), an empty attachment, and a metadata record, between messages.
const std::string kBinary = [] {
  std::string b;
  for (int i = 0; i < 600; ++i) b.push_back(static_cast<char>(i % 256));
  return b;
}();
const std::map<std::string, std::string> kRunMeta{{"run_id", "r1"}, {"mode", "lockstep"}, {"empty", ""}};

// Writes an attachment and the metadata first, then `steps` steps of messages in small chunks, then
// a second (empty) attachment.
std::vector<Recorded> write_with_attachments(const std::string& path, const WriterOptions& options, int steps) {
  Writer w;
  w.open(path, options);
  w.add_attachment("config/a.yaml", "application/yaml", kBinary, 11, 22);
  w.add_metadata("fcs.run", kRunMeta);
  const std::uint16_t ch = w.add_channel(0, "fcs/x", "");
  std::vector<Recorded> all;
  for (int i = 0; i < steps; ++i) {
    Recorded r{ch, static_cast<std::uint32_t>(i + 1), 1000ULL + static_cast<std::uint64_t>(i), 0,
               std::vector<std::uint8_t>(40, static_cast<std::uint8_t>(i % 5))};
    w.write(r.channel, r.sequence, r.log_time, r.publish_time, r.data.data(), r.data.size());
    all.push_back(std::move(r));
  }
  w.add_attachment("late.txt", "text/plain", "", 33);
  w.close();
  return all;
}

void expect_written_attachments(const Reader& reader) {
  ASSERT_EQ(reader.attachments().size(), 2U);
  const Attachment& a = reader.attachments()[0];
  EXPECT_EQ(a.name, "config/a.yaml");
  EXPECT_EQ(a.media_type, "application/yaml");
  EXPECT_EQ(a.data, kBinary);
  EXPECT_EQ(a.log_time, 11U);
  EXPECT_EQ(a.create_time, 22U);
  EXPECT_EQ(reader.attachments()[1].name, "late.txt");
  EXPECT_EQ(reader.attachments()[1].data, "");
  EXPECT_EQ(reader.attachments()[1].log_time, 33U);
  EXPECT_EQ(reader.attachments()[1].create_time, 0U);
  ASSERT_EQ(reader.metadata().size(), 1U);
  EXPECT_EQ(reader.metadata()[0].name, "fcs.run");
  EXPECT_EQ(reader.metadata()[0].metadata, kRunMeta);
}

TEST(Attachments, RoundTripThroughTheIndexesAndTheSequentialPass) {
  TempDir dir;
  const std::string path = dir.file("att.mcap");
  WriterOptions opt;
  opt.chunk_size = 2 * 1024;
  const auto written = write_with_attachments(path, opt, 500);

  Reader reader(path);
  ASSERT_TRUE(reader.indexed());
  ASSERT_TRUE(reader.statistics().has_value());
  EXPECT_EQ(reader.statistics()->attachment_count, 2U);
  EXPECT_EQ(reader.statistics()->metadata_count, 1U);
  ASSERT_EQ(reader.attachment_indexes().size(), 2U);
  EXPECT_EQ(reader.attachment_indexes()[0].name, "config/a.yaml");
  EXPECT_EQ(reader.attachment_indexes()[0].media_type, "application/yaml");
  EXPECT_EQ(reader.attachment_indexes()[0].data_size, kBinary.size());
  EXPECT_EQ(reader.attachment_indexes()[0].log_time, 11U);
  EXPECT_EQ(reader.attachment_indexes()[0].create_time, 22U);
  ASSERT_EQ(reader.metadata_indexes().size(), 1U);
  EXPECT_EQ(reader.metadata_indexes()[0].name, "fcs.run");
  EXPECT_TRUE(reader.attachments().empty());  // nothing read yet

  // Through the indexes.
  ReadResult r = reader.read_attachments();
  EXPECT_TRUE(r.ok()) << r.describe();
  EXPECT_EQ(r.messages, 0U);
  expect_written_attachments(reader);
  EXPECT_EQ(reader.attachments()[0].offset, reader.attachment_indexes()[0].offset);

  // The sequential pass of read() keeps them too, and checks them against the statistics.
  ReadResult result;
  EXPECT_TRUE(read_all(reader, &result) == written);
  EXPECT_TRUE(result.ok()) << result.describe();
  expect_written_attachments(reader);

  // The stored CRC is the CRC-32 of the record's fields before it (log_time .. data).
  const auto bytes = read_bytes(path);
  const AttachmentIndex& ai = reader.attachment_indexes()[0];
  const std::uint8_t* rec = bytes.data() + ai.offset;
  EXPECT_EQ(rec[0], static_cast<std::uint8_t>(Opcode::Attachment));
  const std::size_t content = static_cast<std::size_t>(ai.length) - kRecordHeaderSize;
  std::uint32_t stored = 0;
  std::memcpy(&stored, rec + ai.length - 4, 4);  // little-endian host (x86, arm)
  EXPECT_EQ(stored, crc32(rec + kRecordHeaderSize, content - 4));
  EXPECT_NE(stored, 0U);
}

TEST(Attachments, UnindexedFileIsReadSequentially) {
  TempDir dir;
  const std::string path = dir.file("att.mcap");
  write_with_attachments(path, {}, 50);
  const auto bytes = read_bytes(path);
  // Cut the footer and the summary off: the file reads as one whose writer was killed.
  Reader full(path);
  const ChunkIndex& last = full.chunk_indexes().back();
  write_bytes(dir.file("cut.mcap"), bytes, static_cast<std::size_t>(last.chunk_start_offset + last.chunk_length));
  Reader cut(dir.file("cut.mcap"));
  EXPECT_FALSE(cut.indexed());
  const ReadResult r = cut.read_attachments();
  expect_written_attachments(cut);
  EXPECT_FALSE(r.ok());  // it says the file is damaged
}

// Every cut point: the attachment and metadata written before the cut come back, the damage is
// reported, nothing after it is invented.
TEST(Attachments, TruncatedFileYieldsThoseBeforeTheDamage) {
  TempDir dir;
  const std::string path = dir.file("att.mcap");
  WriterOptions opt;
  opt.chunk_size = 1024;
  write_with_attachments(path, opt, 200);
  const auto bytes = read_bytes(path);
  Reader full(path);
  const AttachmentIndex first = full.attachment_indexes().at(0);
  const MetadataIndex meta = full.metadata_indexes().at(0);
  const AttachmentIndex late = full.attachment_indexes().at(1);
  const std::string cut = dir.file("cut.mcap");
  int checked = 0;
  for (std::size_t n = static_cast<std::size_t>(first.offset); n < bytes.size();
       n += n < first.offset + first.length + 64 ? 7 : 97) {
    write_bytes(cut, bytes, n);
    Reader reader(cut);
    const ReadResult r = reader.read_attachments();
    const std::size_t attachments = (n >= first.offset + first.length) + (n >= late.offset + late.length);
    ASSERT_EQ(reader.attachments().size(), attachments) << "cut at " << n;
    ASSERT_EQ(reader.metadata().size(), n >= meta.offset + meta.length ? 1U : 0U) << "cut at " << n;
    if (attachments > 0) {
      EXPECT_EQ(reader.attachments()[0].data, kBinary) << "cut at " << n;
    }
    ASSERT_FALSE(r.ok()) << "cut at " << n;  // every cut is reported
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(Attachments, CrcMismatchIsReportedAndTheAttachmentLeftOut) {
  TempDir dir;
  const std::string path = dir.file("att.mcap");
  write_with_attachments(path, {}, 20);
  auto bytes = read_bytes(path);
  Reader full(path);
  const AttachmentIndex ai = full.attachment_indexes().at(0);
  const std::size_t at = static_cast<std::size_t>(ai.offset + ai.length - 4 - 100);  // inside the data
  bytes[at] ^= 0x40;
  write_bytes(dir.file("flip.mcap"), bytes, bytes.size());
  Reader reader(dir.file("flip.mcap"));
  ReadResult r = reader.read_attachments();  // through the indexes (the summary is intact)
  EXPECT_TRUE(r.indexed);
  ASSERT_EQ(r.problems.size(), 1U) << r.describe();
  EXPECT_EQ(r.problems[0].kind, ProblemKind::CrcMismatch);
  EXPECT_EQ(r.problems[0].offset, ai.offset);
  EXPECT_NE(
      r.problems[0].message.find("attachment 'config/a.yaml' CRC mismatch at offset " + std::to_string(ai.offset)),
      std::string::npos)
      << r.problems[0].message;
  ASSERT_EQ(reader.attachments().size(), 1U);
  EXPECT_EQ(reader.attachments()[0].name, "late.txt");
  EXPECT_EQ(reader.metadata().size(), 1U);
  // The sequential pass sees it too (and the data section CRC no longer matches).
  ReadResult result;
  read_all(reader, &result);
  EXPECT_NE(result.describe().find("attachment 'config/a.yaml' CRC mismatch"), std::string::npos) << result.describe();
}

// A writer that indexes an attachment at the wrong offset (as @mcap/core 2.2.2's does unchunked):
// the index is reported, and the records are found by the sequential pass all the same.
TEST(Attachments, AnIndexPointingElsewhereIsReportedAndTheRecordsFound) {
  TempDir dir;
  const std::string path = dir.file("att.mcap");
  write_with_attachments(path, {}, 20);
  auto bytes = read_bytes(path);
  Reader full(path);
  const AttachmentIndex ai = full.attachment_indexes().at(0);
  // The Attachment Index record: opcode, length, then the offset it points at.
  std::size_t at = 0;
  for (std::size_t i = bytes.size() - 17; i > 0 && at == 0; --i) {
    if (bytes[i] != static_cast<std::uint8_t>(Opcode::AttachmentIndex)) continue;
    std::uint64_t offset = 0;
    std::memcpy(&offset, bytes.data() + i + 9, 8);  // little-endian host
    if (offset == ai.offset) at = i + 9;
  }
  ASSERT_NE(at, 0U);
  bytes[at] = static_cast<std::uint8_t>(bytes[at] + 1);
  std::memset(bytes.data() + bytes.size() - kMagic.size() - 4, 0, 4);  // summary CRC 0: none stored
  write_bytes(dir.file("moved.mcap"), bytes, bytes.size());
  Reader reader(dir.file("moved.mcap"));
  ASSERT_TRUE(reader.indexed());
  const ReadResult r = reader.read_attachments();
  ASSERT_EQ(r.problems.size(), 1U) << r.describe();
  EXPECT_EQ(r.problems[0].kind, ProblemKind::IndexMismatch);
  EXPECT_NE(r.problems[0].message.find("the Attachment Index points at offset " + std::to_string(ai.offset + 1)),
            std::string::npos)
      << r.problems[0].message;
  expect_written_attachments(reader);
}

TEST(Attachments, WriterRefusesThemWhenClosed) {
  TempDir dir;
  Writer w;
  EXPECT_THROW(w.add_attachment("a", "text/plain", "x"), WriteError);
  EXPECT_THROW(w.add_metadata("m", {}), WriteError);
  w.open(dir.file("x.mcap"));
  w.close();
  EXPECT_THROW(w.add_attachment("a", "text/plain", "x"), WriteError);
}

TEST(Format, Crc32MatchesTheStandardCheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(crc32(s, 9), 0xCBF43926U);
  EXPECT_EQ(crc32_update(crc32(s, 4), s + 4, 5), 0xCBF43926U);
  std::vector<std::uint8_t> big(100003);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<std::uint8_t>(i * 7);
  std::uint32_t bytewise = 0;
  for (std::uint8_t b : big) bytewise = crc32_update(bytewise, &b, 1);
  EXPECT_EQ(crc32(big.data(), big.size()), bytewise);
  // Every length and alignment around the block sizes of the accelerated path, against the
  // byte-at-a-time table.
  std::mt19937 rng(7);
  for (auto& b : big) b = static_cast<std::uint8_t>(rng());
  for (std::size_t len = 0; len < 700; ++len) {
    for (std::size_t start : {std::size_t{0}, std::size_t{1}, std::size_t{13}}) {
      std::uint32_t expected = 0x12345678U;
      for (std::size_t i = 0; i < len; ++i) expected = crc32_update(expected, &big[start + i], 1);
      ASSERT_EQ(crc32_update(0x12345678U, big.data() + start, len), expected) << "length " << len << " start " << start;
    }
  }
}

}  // namespace
