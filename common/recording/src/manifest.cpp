#include "fcs/recording/manifest.hpp"

#include <stdlib.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "fcs/config/loader.hpp"
#include "fcs/config/parameters.hpp"

#ifndef FCS_CODE_VERSION
#error "FCS_CODE_VERSION is defined by common/recording/CMakeLists.txt"
#endif

namespace fcs::recording {

namespace {

namespace fs = std::filesystem;

fs::path normal(const std::string& path) { return fs::absolute(fs::path(path)).lexically_normal(); }

bool is_under(const fs::path& file, const fs::path& dir) {
  const fs::path rel = file.lexically_relative(dir);
  return !rel.empty() && *rel.begin() != "..";
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ManifestError(path.string() + ": cannot read it for the run manifest: " + std::strerror(errno));
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) throw ManifestError(path.string() + ": read failed");
  return content.str();
}

std::string media_type(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".xml") return "application/xml";
  if (ext == ".yaml" || ext == ".yml") return "application/yaml";
  return "application/octet-stream";
}

// A path a manifest may name: relative, without "..", "." or empty components (so that
// materialize() writes below its directory only).
bool safe_relative(const std::string& path) {
  if (path.empty() || path.front() == '/' || path.back() == '/') return false;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    const std::string part = path.substr(start, end - start);
    if (part.empty() || part == "." || part == "..") return false;
    start = end + 1;
  }
  return true;
}

std::uint64_t now_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

}  // namespace

std::string_view code_version() { return FCS_CODE_VERSION; }

RunManifest make_manifest(const std::string& scenario_file, const std::string& services_config,
                          const std::string& qos_profile_file, const std::string& run_id, const std::string& mode) {
  std::vector<std::string> read;
  config::load_scenario(scenario_file, read);  // the loader says which files a load of it reads
  std::vector<fs::path> files;
  files.reserve(read.size() + 2);
  for (const std::string& f : read) files.push_back(normal(f));
  const fs::path scenario = normal(scenario_file);
  const fs::path services = services_config.empty() ? fs::path() : normal(services_config);
  const fs::path qos = qos_profile_file.empty() ? fs::path() : normal(qos_profile_file);
  if (!services.empty()) files.push_back(services);
  if (!qos.empty()) files.push_back(qos);
  // Every preset a live change (fcs-param set allocator=NAME) can load, not only the run's own.
  const fs::path tree = normal(scenario_file).parent_path().parent_path();
  for (const std::string& dir : config::tunable_preset_dirs()) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(tree / dir, ec)) {
      const fs::path f = normal(e.path().string());
      if (e.is_regular_file() && f.extension() == ".yaml" && std::find(files.begin(), files.end(), f) == files.end())
        files.push_back(f);
    }
  }

  // The scenario's presets resolve in <scenario dir>/..; files outside it widen the root.
  fs::path root = scenario.parent_path().parent_path();
  for (const fs::path& f : files) {
    while (!is_under(f, root) && root != root.root_path()) root = root.parent_path();
  }
  const auto relative = [&](const fs::path& f) { return f.lexically_relative(root).generic_string(); };

  RunManifest m;
  m.run_id = run_id;
  m.code_version = std::string(code_version());
  m.mode = mode;
  m.scenario_path = relative(scenario);
  if (!services.empty()) m.services_config_path = relative(services);
  if (!qos.empty()) m.qos_profile_path = relative(qos);
  for (const fs::path& f : files) m.config_files.emplace(relative(f), read_file(f));
  return m;
}

void write_manifest(mcap::Writer& writer, const RunManifest& manifest) {
  std::string file_list;  // one path a line: a reader can tell that one is missing
  for (const auto& [path, content] : manifest.config_files) file_list += (file_list.empty() ? "" : "\n") + path;
  const std::map<std::string, std::string> record{
      {"manifest_version", std::string(kManifestVersion)},
      {"run_id", manifest.run_id},
      {"code_version", manifest.code_version},
      {"mode", manifest.mode},
      {"scenario_path", manifest.scenario_path},
      {"services_config_path", manifest.services_config_path},
      {"qos_profile_path", manifest.qos_profile_path},
      {"config_files", file_list},
  };
  writer.add_metadata(std::string(kManifestMetadataName), record);
  const std::uint64_t t = now_ns();
  for (const auto& [path, content] : manifest.config_files)
    writer.add_attachment(std::string(kConfigAttachmentPrefix) + path, media_type(path), content, t, 0);
}

std::optional<RunManifest> read_manifest(const mcap::Reader& reader) {
  const mcap::Metadata* record = nullptr;
  for (const mcap::Metadata& m : reader.metadata()) {
    if (m.name == kManifestMetadataName) {
      record = &m;
      break;
    }
  }
  if (record == nullptr) return std::nullopt;
  const std::string where = reader.path() + ": the run manifest (metadata '" + std::string(kManifestMetadataName) +
                            "' at offset " + std::to_string(record->offset) + ")";
  const auto value = [&](const char* key) {
    const auto it = record->metadata.find(key);
    return it == record->metadata.end() ? std::string() : it->second;
  };
  const std::string version = value("manifest_version");
  if (version != kManifestVersion)
    throw ManifestError(where + " is version '" + version + "'; this FCS reads version " +
                        std::string(kManifestVersion));
  RunManifest m;
  m.run_id = value("run_id");
  m.code_version = value("code_version");
  m.mode = value("mode");
  m.scenario_path = value("scenario_path");
  m.services_config_path = value("services_config_path");
  m.qos_profile_path = value("qos_profile_path");
  for (const mcap::Attachment& a : reader.attachments()) {
    if (a.name.rfind(kConfigAttachmentPrefix, 0) != 0) continue;
    const std::string path = a.name.substr(kConfigAttachmentPrefix.size());
    if (!safe_relative(path))
      throw ManifestError(reader.path() + ": attachment '" + a.name + "' at offset " + std::to_string(a.offset) +
                          " names a path outside the config root");
    m.config_files.emplace(path, a.data);
  }
  if (m.scenario_path.empty()) throw ManifestError(where + " names no scenario_path");
  std::vector<std::string> named{m.scenario_path, m.services_config_path, m.qos_profile_path};
  std::istringstream listed(value("config_files"));
  for (std::string line; std::getline(listed, line);) named.push_back(line);
  for (const std::string& path : named) {
    if (!path.empty() && m.config_files.count(path) == 0)
      throw ManifestError(where + " names " + path + ", but the recording holds no attachment " +
                          std::string(kConfigAttachmentPrefix) + path + " (damaged, or cut short?)");
  }
  return m;
}

std::optional<RunManifest> read_manifest(const std::string& mcap_path, mcap::ReadResult* damage) {
  mcap::Reader reader(mcap_path);
  mcap::ReadResult result = reader.read_attachments();
  if (damage != nullptr) *damage = std::move(result);
  return read_manifest(reader);
}

std::string materialize(const RunManifest& manifest, const std::string& dir) {
  if (manifest.config_files.count(manifest.scenario_path) == 0)
    throw ManifestError("the run manifest's scenario " + manifest.scenario_path + " is not among its config files");
  for (const auto& [path, content] : manifest.config_files) {
    if (!safe_relative(path)) throw ManifestError("the run manifest names '" + path + "', outside the config root");
    const fs::path file = fs::path(dir) / path;
    std::error_code ec;
    fs::create_directories(file.parent_path(), ec);
    if (ec) throw ManifestError(file.parent_path().string() + ": cannot create the directory: " + ec.message());
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) throw ManifestError(file.string() + ": cannot write the run's config file");
  }
  return (fs::path(dir) / manifest.scenario_path).string();
}

TemporaryDirectory::TemporaryDirectory(const std::string& prefix) {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/" + prefix + "-XXXXXX";
  if (::mkdtemp(pattern.data()) == nullptr)
    throw ManifestError(pattern + ": cannot create a temporary directory: " + std::strerror(errno));
  path_ = pattern;
}

TemporaryDirectory::~TemporaryDirectory() {
  std::error_code ec;
  fs::remove_all(path_, ec);  // best effort: a destructor does not throw
}

}  // namespace fcs::recording
