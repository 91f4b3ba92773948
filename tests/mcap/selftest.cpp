// fcs-mcap-selftest: writes an MCAP file with fcs_mcap the way fcs-record does (omgidl schemas,
// cdr channels, chunked, indexed) from deterministic samples, with an attachment (every byte value) and
// a metadata record, plus a JSON file of what a reader must find in it (per-topic counts, a few
// decoded samples, the attachment and the metadata). The conformance test
// (tests/mcap/js/check-mcap.js) reads the file with the official TypeScript reader and compares.
//
//   fcs-mcap-selftest --out FILE.mcap --expect FILE.json [--compression zstd|lz4|none]
//                     [--messages N] [--chunk-size BYTES] [--idl PATH]
//   fcs-mcap-selftest --bench [--messages N]     writer throughput, 8 topics
//   fcs-mcap-selftest --check FILE [--expect-counts TOPIC=N,...]
//                     reads any MCAP file with fcs_mcap's reader (all, then each topic through
//                     the index, then the attachments and metadata alone) and checks it is
//                     intact and holds these message counts
#include <fcntl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "fcs/mcap/reader.hpp"
#include "fcs/mcap/writer.hpp"

namespace {

// XCDR1 little-endian encoder (what Fast DDS 2.x writes): 4-byte encapsulation header, then
// primitives aligned to their size relative to the end of that header.
class Cdr {
 public:
  Cdr() : b_{0x00, 0x01, 0x00, 0x00} {}
  void i64(std::int64_t v) { put(static_cast<std::uint64_t>(v), 8); }
  void u64(std::uint64_t v) { put(v, 8); }
  void u32(std::uint32_t v) { put(v, 4); }
  void f64(double v) {
    std::uint64_t u;
    std::memcpy(&u, &v, 8);
    put(u, 8);
  }
  void boolean(bool v) { b_.push_back(v ? 1 : 0); }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size() + 1));
    b_.insert(b_.end(), s.begin(), s.end());
    b_.push_back(0);
  }
  const std::vector<std::uint8_t>& bytes() const { return b_; }

 private:
  void put(std::uint64_t v, int n) {
    while ((b_.size() - 4) % static_cast<std::size_t>(n) != 0) b_.push_back(0);
    for (int i = 0; i < n; ++i) b_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t> b_;
};

const char* const kSurfaces[5] = {"left_elevon", "right_elevon", "pitch_flap", "left_amt", "right_amt"};

// The samples; every value is exactly representable so that JSON round-trips them.
struct Sample {
  std::vector<std::uint8_t> cdr;
  std::string json;
};

std::string num(double v) {
  std::ostringstream o;
  o.precision(17);
  o << v;
  return o.str();
}

Sample state(std::int64_t i) {
  Cdr c;
  std::ostringstream j;
  c.i64(i);
  c.f64(static_cast<double>(i) * 0.001);
  j << "{\"step\":" << i << ",\"sim_time_s\":" << num(static_cast<double>(i) * 0.001) << ",\"x\":[";
  for (int k = 0; k < 5; ++k) {
    const double x = static_cast<double>(i % 1000) * 0.25 - k;
    c.f64(x);
    j << (k ? "," : "") << num(x);
  }
  const std::int64_t pub = 1000000000LL + i * 1000000LL;
  c.i64(pub);
  j << "],\"publish_time_ns\":" << pub << "}";
  return {c.bytes(), j.str()};
}

Sample command(std::int64_t i) {
  Cdr c;
  std::ostringstream j;
  c.i64(i);
  c.f64(static_cast<double>(i) * 0.001);
  j << "{\"step\":" << i << ",\"sim_time_s\":" << num(static_cast<double>(i) * 0.001) << ",\"u\":[";
  for (int k = 0; k < 5; ++k) {
    const double u = -0.5 * k + static_cast<double>(i % 64) * 0.125;
    c.f64(u);
    j << (k ? "," : "") << num(u);
  }
  const double err = static_cast<double>(i % 16) * 0.0625;
  c.f64(err);
  j << "],\"allocation_error\":" << num(err) << ",\"saturated\":[";
  for (int k = 0; k < 5; ++k) {
    const bool s = (i + k) % 3 == 0;
    c.boolean(s);
    j << (k ? "," : "") << (s ? "true" : "false");
  }
  j << "]}";
  return {c.bytes(), j.str()};
}

Sample health(std::int64_t i) {
  Cdr c;
  std::ostringstream j;
  const std::string surface = kSurfaces[i % 5];
  const std::string detail = "sample " + std::to_string(i);
  const double eff = 1.0 - static_cast<double>(i % 4) * 0.25;
  const double fixed = static_cast<double>(i % 8) * 0.125;
  c.str(surface);
  c.i64(i);
  c.u32(static_cast<std::uint32_t>(i % 3));
  c.u64(static_cast<std::uint64_t>(i) * 7);
  c.f64(eff);
  c.boolean(i % 2 == 1);
  c.f64(fixed);
  c.u64(static_cast<std::uint64_t>(i));
  c.i64(i - 1);
  c.f64(12.5);
  c.str(detail);
  j << "{\"surface\":\"" << surface << "\",\"step\":" << i << ",\"fault\":" << i % 3 << ",\"command_id\":" << i * 7
    << ",\"effectiveness\":" << num(eff) << ",\"position_fixed\":" << (i % 2 == 1 ? "true" : "false")
    << ",\"fixed_position_rad\":" << num(fixed) << ",\"counters\":{\"processed\":" << i << ",\"last_step\":" << i - 1
    << ",\"mean_us\":12.5},\"detail\":\"" << detail << "\"}";
  return {c.bytes(), j.str()};
}

struct TopicSpec {
  std::string topic;
  std::string type;
  int every;  // one sample every `every` steps
  Sample (*make)(std::int64_t);
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string hex(const std::string& bytes) {
  static const char* const kDigits = "0123456789abcdef";
  std::string out;
  for (unsigned char c : bytes) {
    out += kDigits[c >> 4];
    out += kDigits[c & 15];
  }
  return out;
}

int write_file(const std::string& out, const std::string& expect, const std::string& idl_path,
               fcs::mcap::Compression compression, std::int64_t steps, std::uint64_t chunk_size) {
  const std::string idl = read_text(idl_path);
  const std::vector<TopicSpec> topics = {
      {"fcs/selftest/state", "fcs::selftest::State", 1, state},
      {"fcs/selftest/command", "fcs::selftest::Command", 1, command},
      {"fcs/selftest/health", "fcs::selftest::Health", 10, health},
  };
  fcs::mcap::Writer w;
  fcs::mcap::WriterOptions opt;
  opt.compression = compression;
  opt.chunk_size = chunk_size;
  opt.library = "fcs_mcap selftest";
  w.open(out, opt);
  std::vector<std::uint16_t> ids;
  for (const auto& t : topics) {
    const std::uint16_t schema = w.add_schema(t.type, "omgidl", idl);
    ids.push_back(w.add_channel(schema, t.topic, "cdr", {{"dds_type", t.type}, {"qos", "reliability=reliable"}}));
  }
  std::vector<std::int64_t> counts(topics.size(), 0);
  std::vector<std::vector<std::string>> samples(topics.size());
  const std::uint64_t t0 = 1700000000000000000ULL;
  // An attachment of every byte value (its CRC covers binary data) and a metadata record, before the
  // messages, as fcs-record writes its run manifest.
  std::string every_byte;
  for (int b = 0; b < 256; ++b) every_byte.push_back(static_cast<char>(b));
  const std::map<std::string, std::string> meta{{"compression", std::string(fcs::mcap::compression_name(compression))},
                                                {"steps", std::to_string(steps)},
                                                {"empty", ""}};
  w.add_attachment("selftest/every-byte.bin", "application/octet-stream", every_byte, t0, t0 - 1);
  w.add_metadata("fcs.selftest", meta);
  for (std::int64_t i = 0; i < steps; ++i) {
    for (std::size_t k = 0; k < topics.size(); ++k) {
      if (i % topics[k].every != 0) continue;
      const Sample s = topics[k].make(i);
      const std::uint64_t log_time = t0 + static_cast<std::uint64_t>(i) * 1000000ULL + k * 1000ULL;
      w.write(ids[k], static_cast<std::uint32_t>(counts[k] + 1), log_time, log_time - 50000, s.cdr.data(),
              s.cdr.size());
      // Keep the first, a middle and the last sample of each topic for the reader to compare.
      const std::int64_t n_topic = (steps + topics[k].every - 1) / topics[k].every;
      if (counts[k] == 0 || counts[k] == n_topic / 2 || counts[k] == n_topic - 1)
        samples[k].push_back("{\"index\":" + std::to_string(counts[k]) + ",\"value\":" + s.json + "}");
      ++counts[k];
    }
  }
  w.close();
  std::ofstream e(expect);
  e << "{\n  \"library\": \"fcs_mcap selftest\",\n  \"compression\": \"" << fcs::mcap::compression_name(compression)
    << "\",\n  \"topics\": {\n";
  for (std::size_t k = 0; k < topics.size(); ++k) {
    e << "    \"" << topics[k].topic << "\": {\"schema\": \"" << topics[k].type << "\", \"count\": " << counts[k]
      << ", \"samples\": [";
    for (std::size_t s = 0; s < samples[k].size(); ++s) e << (s ? ", " : "") << samples[k][s];
    e << "]}" << (k + 1 < topics.size() ? "," : "") << "\n";
  }
  e << "  },\n  \"attachments\": [{\"name\": \"selftest/every-byte.bin\", \"media_type\": "
       "\"application/octet-stream\", \"log_time\": \""
    << t0 << "\", \"create_time\": \"" << t0 - 1 << "\", \"data_hex\": \"" << hex(every_byte)
    << "\"}],\n  \"metadata\": [{\"name\": \"fcs.selftest\", \"metadata\": {";
  bool first = true;
  for (const auto& [k, v] : meta) {
    e << (first ? "" : ", ") << "\"" << k << "\": \"" << v << "\"";
    first = false;
  }
  e << "}}]\n}\n";
  if (!e) throw std::runtime_error("cannot write " + expect);
  const auto st = w.statistics();
  std::cout << out << ": " << st.message_count << " messages, " << st.chunk_count << " chunks, " << st.file_bytes
            << " bytes ("
            << (compression == fcs::mcap::Compression::None ? "none" : fcs::mcap::compression_name(compression))
            << ")\n";
  return 0;
}

// Writer throughput with 8 FCS-sized topics against write(2) of the same bytes.
int bench(std::int64_t steps) {
  const std::vector<std::size_t> sizes = {68, 44, 164, 84, 64, 400, 380, 480};  // ~ the FCS loop samples
  std::vector<std::vector<std::uint8_t>> payloads;
  for (std::size_t s : sizes) {
    std::vector<std::uint8_t> p(s);
    for (std::size_t i = 0; i < s; ++i) p[i] = static_cast<std::uint8_t>((i * 31 + s) & 0x3F);
    payloads.push_back(p);
  }
  char tmpl[] = "/tmp/fcs-mcap-bench-XXXXXX";
  const int tfd = ::mkstemp(tmpl);
  if (tfd < 0) throw std::runtime_error("mkstemp failed");
  ::close(tfd);
  const std::string path = tmpl;
  const std::uint64_t total_messages = static_cast<std::uint64_t>(steps) * sizes.size();
  std::uint64_t payload_bytes = 0;
  for (std::size_t s : sizes) payload_bytes += s * static_cast<std::uint64_t>(steps);
  std::printf("%lld steps x %zu topics = %llu messages, %.1f MB of payload\n", static_cast<long long>(steps),
              sizes.size(), static_cast<unsigned long long>(total_messages), static_cast<double>(payload_bytes) / 1e6);
  {
    const auto t0 = std::chrono::steady_clock::now();
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<std::uint8_t> buf;
    buf.reserve(1 << 20);
    for (std::int64_t i = 0; i < steps; ++i)
      for (const auto& p : payloads) {
        if (buf.size() + p.size() > (1 << 20)) {
          if (::write(fd, buf.data(), buf.size()) < 0) throw std::runtime_error("write failed");
          buf.clear();
        }
        buf.insert(buf.end(), p.begin(), p.end());
      }
    if (::write(fd, buf.data(), buf.size()) < 0) throw std::runtime_error("write failed");
    ::close(fd);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("  raw write(2)  %8.2f Mmsg/s %8.1f MB/s\n", static_cast<double>(total_messages) / s / 1e6,
                static_cast<double>(payload_bytes) / s / 1e6);
  }
  for (auto c : {fcs::mcap::Compression::None, fcs::mcap::Compression::Lz4, fcs::mcap::Compression::Zstd}) {
    const auto t0 = std::chrono::steady_clock::now();
    fcs::mcap::Writer w;
    fcs::mcap::WriterOptions opt;
    opt.compression = c;
    w.open(path, opt);
    std::vector<std::uint16_t> ids;
    const std::uint16_t schema = w.add_schema("bench", "omgidl", "struct bench { octet b; };");
    for (std::size_t k = 0; k < sizes.size(); ++k)
      ids.push_back(w.add_channel(schema, "bench/" + std::to_string(k), "cdr"));
    std::uint64_t t = 1;
    for (std::int64_t i = 0; i < steps; ++i)
      for (std::size_t k = 0; k < payloads.size(); ++k, ++t)
        w.write(ids[k], static_cast<std::uint32_t>(i), t * 1000, t * 1000, payloads[k].data(), payloads[k].size());
    w.close();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto st = w.statistics();
    std::printf("  fcs_mcap %-4s %8.2f Mmsg/s %8.1f MB/s  file %.1f MB  (%.1f s of 1 kHz x 8 topics per second)\n",
                c == fcs::mcap::Compression::None ? "none" : std::string(fcs::mcap::compression_name(c)).c_str(),
                static_cast<double>(total_messages) / s / 1e6, static_cast<double>(payload_bytes) / s / 1e6,
                static_cast<double>(st.file_bytes) / 1e6, static_cast<double>(steps) / 1000.0 / s);
    const auto r0 = std::chrono::steady_clock::now();
    fcs::mcap::Reader reader(path);
    std::uint64_t n = 0;
    const auto result = reader.read([&](const fcs::mcap::Message&) { ++n; });
    const double rs = std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
    if (!result.ok() || n != total_messages)
      throw std::runtime_error("bench file does not read back: " + result.describe());
    std::printf("  read back     %8.2f Mmsg/s\n", static_cast<double>(n) / rs / 1e6);
  }
  ::unlink(path.c_str());
  return 0;
}

// Reads `path` fully and per topic; every problem and every count mismatch fails.
int check(const std::string& path, const std::string& expect_counts) {
  std::map<std::string, std::uint64_t> expected;
  std::stringstream ss(expect_counts);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.rfind('=');
    if (eq == std::string::npos) throw std::runtime_error("--expect-counts: expected TOPIC=N, got '" + item + "'");
    expected[item.substr(0, eq)] = std::stoull(item.substr(eq + 1));
  }
  fcs::mcap::Reader reader(path);
  std::map<std::string, std::uint64_t> counts;
  const auto all = reader.read([&](const fcs::mcap::Message& m) { ++counts[m.channel->topic]; });
  int failures = 0;
  std::cout << path << ": " << (reader.indexed() ? "indexed" : "not indexed") << ", library '"
            << reader.header().library << "', " << all.messages << " messages, " << all.chunks << " chunks\n";
  if (!all.ok()) {
    std::cout << "  FAIL: " << all.describe() << "\n";
    ++failures;
  }
  for (const auto& [topic, n] : expected) {
    const std::uint64_t got = counts.count(topic) > 0 ? counts.at(topic) : 0;
    std::cout << "  " << topic << ": " << got << " messages" << (got == n ? "" : " FAIL: expected " + std::to_string(n))
              << "\n";
    failures += got == n ? 0 : 1;
  }
  for (const auto& [topic, n] : counts)
    if (!expect_counts.empty() && expected.count(topic) == 0) {
      std::cout << "  FAIL: unexpected topic " << topic << " (" << n << " messages)\n";
      ++failures;
    }
  // Each topic alone (through the chunk indexes when the file has them).
  for (const auto& [topic, n] : counts) {
    fcs::mcap::ReadOptions only;
    only.topics = {topic};
    std::uint64_t got = 0;
    const auto r = reader.read([&](const fcs::mcap::Message& m) { got += m.channel->topic == topic ? 1 : 0; }, only);
    if (!r.ok() || got != n || r.messages != n) {
      std::cout << "  FAIL: reading " << topic << " alone gave " << got << " messages"
                << (r.ok() ? "" : ": " + r.describe()) << "\n";
      ++failures;
    }
  }
  // The attachments and metadata alone (through their indexes when the file has them), as many as
  // the statistics count.
  const auto records = reader.read_attachments();
  std::cout << "  " << reader.attachments().size() << " attachments, " << reader.metadata().size()
            << " metadata records\n";
  if (!records.ok()) {
    std::cout << "  FAIL: reading the attachments and metadata: " << records.describe() << "\n";
    ++failures;
  }
  if (reader.statistics() && (reader.statistics()->attachment_count != reader.attachments().size() ||
                              reader.statistics()->metadata_count != reader.metadata().size())) {
    std::cout << "  FAIL: the statistics count " << reader.statistics()->attachment_count << " attachments and "
              << reader.statistics()->metadata_count << " metadata records\n";
    ++failures;
  }
  std::cout << (failures == 0 ? "OK" : "FAIL") << "\n";
  return failures == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fcs-mcap-selftest: write a reference MCAP file with fcs_mcap (or benchmark the writer)"};
  std::string out;
  std::string expect;
  std::string idl = FCS_MCAP_SELFTEST_IDL;
  std::string compression = "zstd";
  std::int64_t messages = 3000;
  std::uint64_t chunk_size = 64 * 1024;
  bool run_bench = false;
  std::string check_file;
  std::string expect_counts;
  app.add_option("--out", out, "MCAP file to write");
  app.add_option("--expect", expect, "JSON file of what a reader must find (default: OUT.expected.json)");
  app.add_option("--idl", idl, "IDL text recorded as the schemas")->check(CLI::ExistingFile);
  app.add_option("--compression", compression, "zstd | lz4 | none")->check(CLI::IsMember({"zstd", "lz4", "none"}));
  app.add_option("--messages", messages, "steps (the state and command topics get one sample per step)")
      ->check(CLI::PositiveNumber);
  app.add_option("--chunk-size", chunk_size, "chunk size (uncompressed bytes)")->check(CLI::PositiveNumber);
  app.add_flag("--bench", run_bench, "measure writer throughput instead");
  app.add_option("--check", check_file, "read this MCAP file instead and check it")->check(CLI::ExistingFile);
  app.add_option("--expect-counts", expect_counts, "with --check: TOPIC=N,... the messages it must hold");
  CLI11_PARSE(app, argc, argv);
  try {
    if (run_bench) return bench(messages);
    if (!check_file.empty()) return check(check_file, expect_counts);
    if (out.empty()) {
      std::cerr << "fcs-mcap-selftest: --out is required\n";
      return 2;
    }
    if (expect.empty()) expect = out + ".expected.json";
    return write_file(out, expect, idl, *fcs::mcap::parse_compression(compression), messages, chunk_size);
  } catch (const std::exception& e) {
    std::cerr << "fcs-mcap-selftest: " << e.what() << "\n";
    return 1;
  }
}
