// The run manifest: what makes a recording self-contained. fcs-record writes it at the start of the
// file, before any message, so that a recording cut short still holds it:
//   Metadata "fcs.run"            manifest_version, run_id, code_version, mode, scenario_path,
//                                 services_config_path, qos_profile_path, config_files (the
//                                 attachments' paths, one a line)
//   Attachment "config/<path>"    one per config file the run read, its bytes exactly
//                                 (media type application/yaml or application/xml)
// Paths are relative to the run's config root: the directory above the scenario's (the one its
// presets resolve in, config/), or the deepest directory holding every file when the services
// config or the QoS profile lie outside it. materialize() writes the files back in that layout, so
// that config::load_scenario() of the materialized scenario reads the run's exact files.
// No DDS here (fcs-export links it).
#pragma once

#include "fcs/mcap/reader.hpp"
#include "fcs/mcap/writer.hpp"

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace fcs::recording {

struct RunManifest {
  std::string run_id;                               // FCS_RUN / --run ("" when none)
  std::string code_version;                         // the FCS build's version (code_version())
  std::string mode;                                 // lockstep | realtime ("" if unknown)
  std::string scenario_path;                        // relative to the config root, e.g. "scenarios/paper-deadzone.yaml"
  std::string services_config_path;                 // relative, e.g. "services.yaml" ("" when none was recorded)
  std::string qos_profile_path;                     // relative, e.g. "qos/fcs_profiles.xml" ("" when none was recorded)
  std::map<std::string, std::string> config_files;  // relative path -> the file's content
};

// A manifest that is present but unusable (a file it names missing, a path leading outside the
// config root, a newer manifest version); what() says which and where.
class ManifestError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The metadata record's name, its version, and the attachments' name prefix.
inline constexpr std::string_view kManifestMetadataName = "fcs.run";
inline constexpr std::string_view kManifestVersion = "1";
inline constexpr std::string_view kConfigAttachmentPrefix = "config/";

// The version of this FCS build: `git describe --always --dirty` when it was configured, else the
// project version.
std::string_view code_version();

// The manifest of a run of `scenario_file`: the scenario and every file its load reads (presets, and
// the presets they name), the services config and the QoS profile file (either "" to leave it out),
// with code_version() of this build. Throws config::ConfigError when the scenario does not load,
// ManifestError when a file cannot be read.
RunManifest make_manifest(const std::string& scenario_file, const std::string& services_config,
                          const std::string& qos_profile_file, const std::string& run_id, const std::string& mode);

// Writes the metadata record and one attachment per config file (log time: now). Throws
// mcap::WriteError.
void write_manifest(mcap::Writer& writer, const RunManifest& manifest);

// The manifest among what `reader` has read (after Reader::read() or Reader::read_attachments());
// nullopt when there is no "fcs.run" metadata record. Throws ManifestError when there is one but it
// is unusable.
std::optional<RunManifest> read_manifest(const mcap::Reader& reader);
// Opens the recording and reads its attachments and metadata only (the messages are not decoded).
// `damage` (optional) gets what the reader found wrong with the file; a damaged file still yields a
// manifest written before the damage. Throws mcap::ReadError (not MCAP, cannot open) and
// ManifestError.
std::optional<RunManifest> read_manifest(const std::string& mcap_path, mcap::ReadResult* damage = nullptr);

// Writes config_files under dir (dir/<relative path>, directories created) and returns
// dir/scenario_path. Throws ManifestError naming the file that cannot be written.
std::string materialize(const RunManifest& manifest, const std::string& dir);

// A directory of its own under the system's temporary directory ($TMPDIR, else /tmp), removed with
// everything in it when this goes out of scope: where fcs-export materializes a manifest.
class TemporaryDirectory {
 public:
  explicit TemporaryDirectory(const std::string& prefix);
  ~TemporaryDirectory();
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace fcs::recording
