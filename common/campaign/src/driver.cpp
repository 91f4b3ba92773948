#include "fcs/campaign/driver.hpp"

#include "fcs/campaign/random.hpp"
#include "fcs/campaign/runner.hpp"
#include "fcs/campaign/sample.hpp"
#include "fcs/campaign/stopping.hpp"
#include "text.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace fcs::campaign {

namespace {

namespace fs = std::filesystem;
using detail::hex64;
using detail::json_string;

[[noreturn]] void sys_fail(const std::string& what, const fs::path& p) {
  throw std::runtime_error(what + " " + p.string() + ": " + std::strerror(errno));
}

// dir/runs.journal: one record per finished run, in the order they finish:
//   @run RUN ROW_BYTES ENVELOPE_BYTES\n ROW ENVELOPE @end RUN FNV1A64(ROW ENVELOPE)\n
// A record is appended with one write; one cut short (the process killed in it) fails its length
// or its hash, and is dropped with whatever follows it.
class Journal {
 public:
  // Reads the whole records; `writable`: cuts a torn tail off and opens the file for appending.
  Journal(fs::path path, bool writable) : path_(std::move(path)) {
    const int flags = writable ? O_RDWR | O_CREAT : O_RDONLY;
    fd_ = ::open(path_.c_str(), flags | O_CLOEXEC, 0644);
    if (fd_ < 0 && !(errno == ENOENT && !writable)) sys_fail("cannot open", path_);
    if (fd_ < 0) return;
    const std::string text = read_all();
    const std::size_t good = scan(text);
    if (writable && good != text.size()) {
      if (::ftruncate(fd_, static_cast<off_t>(good)) != 0) sys_fail("cannot truncate", path_);
    }
    end_ = static_cast<off_t>(good);
  }
  ~Journal() {
    if (fd_ >= 0) ::close(fd_);
  }
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  bool has(std::int64_t run) const { return rows_.count(run) != 0; }
  const std::string& row(std::int64_t run) const { return rows_.at(run); }
  const std::map<std::int64_t, std::string>& rows() const { return rows_; }

  void append(const RunRecord& r) {
    const std::string body = r.row + r.envelope;
    const std::string record = "@run " + std::to_string(r.run) + " " + std::to_string(r.row.size()) + " " +
                               std::to_string(r.envelope.size()) + "\n" + body + "@end " + std::to_string(r.run) + " " +
                               hex64(fnv1a64(body)) + "\n";
    std::size_t done = 0;
    while (done < record.size()) {
      const ssize_t n = ::pwrite(fd_, record.data() + done, record.size() - done, end_ + static_cast<off_t>(done));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) sys_fail("cannot write", path_);
      done += static_cast<std::size_t>(n);
    }
    const off_t at = end_ + static_cast<off_t>(record.find('\n') + 1);
    index(r.run, r.row.substr(0, r.row.size() - 1), at + static_cast<off_t>(r.row.size()), r.envelope.size());
    end_ += static_cast<off_t>(record.size());
  }

  // A run's record as written: its row again, its envelope lines from the file.
  RunRecord record(std::int64_t run) const {
    const auto& [offset, size] = envelope_at_.at(run);
    RunRecord r;
    r.run = run;
    r.row = rows_.at(run) + "\n";
    r.envelope.resize(size);
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = ::pread(fd_, r.envelope.data() + done, size - done, offset + static_cast<off_t>(done));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) sys_fail("cannot read", path_);
      done += static_cast<std::size_t>(n);
    }
    return r;
  }

 private:
  std::string read_all() const {
    std::string text;
    char buf[1 << 16];
    off_t at = 0;
    while (true) {
      const ssize_t n = ::pread(fd_, buf, sizeof buf, at);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) sys_fail("cannot read", path_);
      if (n == 0) return text;
      text.append(buf, static_cast<std::size_t>(n));
      at += n;
    }
  }

  // The records of text, indexed; returns where the whole ones end.
  std::size_t scan(const std::string& text) {
    std::size_t at = 0;
    while (at < text.size()) {
      const std::size_t eol = text.find('\n', at);
      if (eol == std::string::npos) break;
      long long run = 0;
      unsigned long long row_n = 0, env_n = 0;
      if (std::sscanf(text.c_str() + at, "@run %lld %llu %llu\n", &run, &row_n, &env_n) != 3) break;
      const std::size_t body = eol + 1;
      if (row_n == 0 || body + row_n + env_n > text.size()) break;
      const std::size_t end_line = body + row_n + env_n;
      const std::string expected = "@end " + std::to_string(run) + " " +
                                   hex64(fnv1a64(std::string_view(text).substr(body, row_n + env_n))) + "\n";
      if (text.compare(end_line, expected.size(), expected) != 0) break;
      if (!has(run)) index(run, text.substr(body, row_n - 1), static_cast<off_t>(body + row_n), env_n);
      at = end_line + expected.size();
    }
    return at;
  }

  void index(std::int64_t run, std::string row, off_t envelope_offset, std::size_t envelope_size) {
    rows_[run] = std::move(row);
    envelope_at_[run] = {envelope_offset, envelope_size};
  }

  fs::path path_;
  int fd_ = -1;
  off_t end_ = 0;
  std::map<std::int64_t, std::string> rows_;  // without the newline
  std::map<std::int64_t, std::pair<off_t, std::size_t>> envelope_at_;
};

std::string plan_json(const Plan& p) {
  std::string until;
  for (const std::string& u : p.until) until += (until.empty() ? "" : ", ") + json_string(u);
  return "{\n  \"campaign_file\": " + json_string(p.campaign_file) +
         ",\n  \"fingerprint\": " + json_string(hex64(p.fingerprint)) + ",\n  \"seed\": " + std::to_string(p.seed) +
         ",\n  \"runs\": " + std::to_string(p.runs) + ",\n  \"shard\": {\"index\": " + std::to_string(p.shard_index) +
         ", \"count\": " + std::to_string(p.shard_count) + "},\n  \"until\": [" + until + "]\n}\n";
}

// The rows [0, n) of the journal as runs.csv would hold them.
void extend_table(RunsTable& t, const Journal& j, std::int64_t n) {
  for (auto r = static_cast<std::int64_t>(t.rows.size()); r < n; ++r) t.rows.push_back(detail::split_csv(j.row(r)));
}

// "adaptive_nn 0.0098, baseline 0.0041"
std::string readings_text(const std::vector<TargetReading>& readings) {
  std::string out;
  for (const TargetReading& r : readings) out += (out.empty() ? "" : ", ") + r.variant + " " + format_number(r.value);
  return out;
}

std::size_t count_errors(const Campaign& c, const Journal& j, std::int64_t first, std::int64_t last) {
  const std::vector<std::string> header = runs_header(c);
  std::vector<std::size_t> cols;
  for (const Variant& v : c.variants) {
    cols.push_back(
        static_cast<std::size_t>(std::find(header.begin(), header.end(), v.name + ".error") - header.begin()));
  }
  std::size_t errors = 0;
  for (std::int64_t r = first; r < last; ++r) {
    const std::vector<std::string> cells = detail::split_csv(j.row(r));
    if (cells.size() != header.size()) {
      throw std::runtime_error("runs.journal: run " + std::to_string(r) + " has " + std::to_string(cells.size()) +
                               " cells, this campaign's runs.csv " + std::to_string(header.size()) +
                               " (written by another version of fcs-campaign?)");
    }
    for (const std::size_t col : cols) errors += cells[col].empty() ? 0 : 1;
  }
  return errors;
}

}  // namespace

void start_plan(const std::string& dir, const Plan& plan) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create output directory " + dir + ": " + ec.message());
  clear_outputs(dir);
  detail::write_file(fs::path(dir) / "progress.json", plan_json(plan));
}

Plan read_plan(const std::string& dir) {
  const fs::path path = fs::path(dir) / "progress.json";
  if (!fs::exists(path)) {
    throw std::runtime_error(dir + " holds no unfinished campaign (no progress.json" +
                             std::string(fs::exists(fs::path(dir) / "shard.json") ? "; its campaign is finished" : "") +
                             ")");
  }
  try {
    const YAML::Node n = YAML::LoadFile(path.string());
    Plan p;
    p.campaign_file = n["campaign_file"].as<std::string>();
    p.fingerprint = std::stoull(n["fingerprint"].as<std::string>(), nullptr, 16);
    p.seed = n["seed"].as<std::uint64_t>();
    p.runs = n["runs"].as<std::int64_t>();
    p.shard_index = n["shard"]["index"].as<int>();
    p.shard_count = n["shard"]["count"].as<int>();
    for (const YAML::Node& u : n["until"]) p.until.push_back(u.as<std::string>());
    return p;
  } catch (const std::exception& e) {
    throw std::runtime_error(path.string() + ": not a progress.json written by fcs-campaign (" + e.what() + ")");
  }
}

JournalRows read_journal_rows(const std::string& dir) {
  const Journal j(fs::path(dir) / "runs.journal", false);
  return {j.rows()};
}

Outcome run_plan(const std::string& dir, const Campaign& c, const Plan& plan, int threads,
                 const std::function<void(std::int64_t, std::int64_t)>& progress) {
  if (c.fingerprint != plan.fingerprint) {
    throw std::runtime_error(dir + ": its runs were started from another version of " + plan.campaign_file +
                             " or of the config files it reads (fingerprint " + hex64(plan.fingerprint) + ", now " +
                             hex64(c.fingerprint) + ")");
  }
  std::vector<StopTarget> targets;
  for (const std::string& u : plan.until) targets.push_back(parse_stop_target(u, c));
  if (!targets.empty() && plan.shard_count != 1) throw std::invalid_argument("--until needs the whole campaign");

  Journal journal(fs::path(dir) / "runs.journal", true);
  Outcome out;
  const auto range = shard_range(plan.runs, plan.shard_index, plan.shard_count);
  const std::int64_t first = range.first, last = range.second;  // (lambdas below capture them)
  std::int64_t done = 0;
  for (const auto& entry : journal.rows()) {
    if (entry.first >= first && entry.first < last) ++done;
  }
  out.from_journal = done;
  auto fly_missing = [&](std::int64_t from, std::int64_t to) {
    std::vector<std::int64_t> missing;
    for (std::int64_t r = from; r < to; ++r) {
      if (!journal.has(r)) missing.push_back(r);
    }
    fly_run_list(c, plan.seed, missing, threads, [&](RunResult&& r) {
      journal.append(run_record(c, r));
      ++out.flown;
      if (progress) progress(++done, last - first);
    });
  };

  std::int64_t end = last;
  out.stopping.until = plan.until;
  out.stopping.cap = plan.runs;
  out.stopping.check_every = c.statistics.until_check_every;
  if (targets.empty()) {
    fly_missing(first, last);
  } else {
    // Checkpoints at every until_check_every runs (and at the cap): the target read on runs 0 .. m - 1.
    RunsTable table;
    table.header = runs_header(c);
    for (std::int64_t m = 0; m < last;) {
      const std::int64_t next = std::min<std::int64_t>(last, m + c.statistics.until_check_every);
      fly_missing(m, next);
      m = next;
      extend_table(table, journal, m);
      bool all = true;
      std::string text;
      for (const StopTarget& t : targets) {
        const std::vector<TargetReading> readings = read_target(c, table, plan.seed, t);
        const bool met = std::all_of(readings.begin(), readings.end(), [](const TargetReading& x) { return x.met; });
        all = all && met;
        text +=
            (text.empty() ? "" : "; ") + t.text + (met ? " met" : " not met") + " (" + readings_text(readings) + ")";
      }
      if (all || m == last) {
        end = m;
        out.stopping.met = all;
        out.stopping.reason = all ? "stopped at " + std::to_string(m) +
                                        " runs, the first check at which every target "
                                        "held: " +
                                        text
                                  : "the cap of " + std::to_string(last) + " runs was reached: " + text;
        break;
      }
    }
  }

  out.info.campaign = c.name;
  out.info.campaign_file = plan.campaign_file;
  out.info.fingerprint = c.fingerprint;
  out.info.seed = plan.seed;
  out.info.runs = targets.empty() ? plan.runs : end;
  out.info.index = plan.shard_index;
  out.info.count = plan.shard_count;
  out.info.first = first;
  out.info.last = end;
  out.errors = count_errors(c, journal, first, end);
  write_shard_outputs(dir, c, out.info, [&](std::int64_t run) { return journal.record(run); });
  if (plan.shard_count == 1) write_summary(dir, c, out.info, out.stopping, threads);
  for (const char* name : {"progress.json", "runs.journal"}) {
    std::error_code ec;
    fs::remove(fs::path(dir) / name, ec);
    if (ec) throw std::runtime_error("cannot remove " + (fs::path(dir) / name).string() + ": " + ec.message());
  }
  return out;
}

}  // namespace fcs::campaign
