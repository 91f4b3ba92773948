// The run manifest (fcs/recording/manifest.hpp): the files a scenario's load reads, written into an
// MCAP file and read back, materialized so that the ordinary loader reads the run's exact files;
// manifests cut short, damaged or leading outside their directory are refused by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "fcs/config/loader.hpp"
#include "fcs/config/parameters.hpp"
#include "fcs/config/services.hpp"
#include "fcs/recording/manifest.hpp"

namespace manifest_tests {

namespace fs = std::filesystem;
using fcs::recording::ManifestError;
using fcs::recording::RunManifest;

const std::string kConfig = std::string(FCS_SOURCE_DIR) + "/config";
// A scenario with every kind of preset, and an fdir preset that names an allocator of its own.
const std::string kScenario = kConfig + "/scenarios/fault-float-right-elevon-watches.yaml";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::set<std::string> keys(const RunManifest& m) {
  std::set<std::string> k;
  for (const auto& [path, content] : m.config_files) k.insert(path);
  return k;
}

RunManifest repo_manifest() {
  return fcs::recording::make_manifest(kScenario, kConfig + "/services.yaml", kConfig + "/qos/fcs_profiles.xml",
                                       "run-7", "lockstep");
}

// Writes the manifest, then a few messages.
void write_recording(const std::string& path, const RunManifest& m) {
  fcs::mcap::Writer w;
  fcs::mcap::WriterOptions opt;
  opt.chunk_size = 512;
  w.open(path, opt);
  fcs::recording::write_manifest(w, m);
  const std::uint16_t ch = w.add_channel(0, "fcs/x", "");
  const std::string payload(100, 'x');
  for (std::uint32_t i = 0; i < 200; ++i) w.write(ch, i + 1, 1000 + i, 1000 + i, payload.data(), payload.size());
  w.close();
}

// Every preset of the directories a run-time change picks presets from (config/allocators/).
std::set<std::string> live_presets() {
  std::set<std::string> out;
  for (const std::string& dir : fcs::config::tunable_preset_dirs()) {
    for (const auto& e : std::filesystem::directory_iterator(kConfig + "/" + dir)) {
      if (e.path().extension() == ".yaml") out.insert(dir + "/" + e.path().filename().string());
    }
  }
  return out;
}

TEST(Manifest, HoldsTheFilesTheLoadReadsAndEveryPresetALiveChangeCanPick) {
  const RunManifest m = repo_manifest();
  EXPECT_EQ(m.scenario_path, "scenarios/fault-float-right-elevon-watches.yaml");
  EXPECT_EQ(m.services_config_path, "services.yaml");
  EXPECT_EQ(m.qos_profile_path, "qos/fcs_profiles.xml");
  EXPECT_EQ(m.run_id, "run-7");
  EXPECT_EQ(m.mode, "lockstep");
  EXPECT_EQ(m.code_version, std::string(fcs::recording::code_version()));
  EXPECT_FALSE(m.code_version.empty());
  // The scenario names aircraft, actuator, allocator, fdir and controller; the fdir preset's action
  // switches to wls_fault_tolerant, which the loader reads too; fcs-param set allocator=NAME can
  // load any allocator preset during the run.
  EXPECT_EQ(fcs::config::tunable_preset_dirs(), std::vector<std::string>{"allocators"});
  std::set<std::string> expected{"scenarios/fault-float-right-elevon-watches.yaml",
                                 "aircraft/ice101.yaml",
                                 "actuators/deadzone.yaml",
                                 "allocators/wls.yaml",
                                 "fdir/limit-watches.yaml",
                                 "allocators/wls_fault_tolerant.yaml",
                                 "controllers/adaptive_nn.yaml",
                                 "services.yaml",
                                 "qos/fcs_profiles.xml"};
  const std::set<std::string> presets = live_presets();
  EXPECT_GT(presets.size(), 3u);
  expected.insert(presets.begin(), presets.end());
  EXPECT_EQ(keys(m), expected);
  for (const auto& [path, content] : m.config_files) EXPECT_EQ(content, slurp(kConfig + "/" + path)) << path;
}

TEST(Manifest, TheLoaderListsTheFilesItRead) {
  std::vector<std::string> read;
  const fcs::Scenario s = fcs::config::load_scenario(kScenario, read);
  ASSERT_FALSE(read.empty());
  EXPECT_EQ(read.front(), kScenario);                                              // the scenario first, as given
  EXPECT_EQ(std::set<std::string>(read.begin(), read.end()).size(), read.size());  // each once
  EXPECT_EQ(read.size(), 7U);
  EXPECT_EQ(s.name, "fault-float-right-elevon-watches");
}

TEST(Manifest, RoundTripAndMaterializeForTheLoader) {
  const RunManifest m = repo_manifest();
  const fcs::recording::TemporaryDirectory tmp("fcs-manifest-test");
  const std::string file = tmp.path() + "/run.mcap";
  write_recording(file, m);

  fcs::mcap::ReadResult damage;
  const auto back = fcs::recording::read_manifest(file, &damage);
  EXPECT_TRUE(damage.ok()) << damage.describe();
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->run_id, m.run_id);
  EXPECT_EQ(back->code_version, m.code_version);
  EXPECT_EQ(back->mode, m.mode);
  EXPECT_EQ(back->scenario_path, m.scenario_path);
  EXPECT_EQ(back->services_config_path, m.services_config_path);
  EXPECT_EQ(back->qos_profile_path, m.qos_profile_path);
  EXPECT_EQ(back->config_files, m.config_files);

  // The attachments' names and media types, as other MCAP tools see them.
  fcs::mcap::Reader reader(file);
  ASSERT_TRUE(reader.read_attachments().ok());
  ASSERT_EQ(reader.attachments().size(), m.config_files.size());
  for (const auto& a : reader.attachments()) {
    EXPECT_EQ(a.name.rfind("config/", 0), 0U) << a.name;
    EXPECT_EQ(a.media_type,
              a.name.size() > 4 && a.name.substr(a.name.size() - 4) == ".xml" ? "application/xml" : "application/yaml")
        << a.name;
  }

  const std::string dir = tmp.path() + "/materialized";
  const std::string scenario = fcs::recording::materialize(*back, dir);
  EXPECT_EQ(scenario, dir + "/scenarios/fault-float-right-elevon-watches.yaml");
  for (const auto& [path, content] : m.config_files) EXPECT_EQ(slurp(dir + "/" + path), content) << path;
  // The ordinary loader reads the run's files there, and only those.
  std::vector<std::string> read;
  const fcs::Scenario s = fcs::config::load_scenario(scenario, read);
  const fcs::Scenario original = fcs::config::load_scenario(kScenario);
  EXPECT_EQ(s.name, original.name);
  EXPECT_EQ(s.fdir.name, original.fdir.name);
  EXPECT_EQ(s.allocator.name, original.allocator.name);
  EXPECT_EQ(s.faults.size(), original.faults.size());
  for (const std::string& f : read) EXPECT_EQ(f.rfind(dir + "/", 0), 0U) << f << " is not a materialized file";
  const auto services = fcs::config::load_services_config(dir + "/" + back->services_config_path);
  EXPECT_EQ(fs::path(services.qos_profiles_file).lexically_normal(), fs::path(dir + "/qos/fcs_profiles.xml"));
}

// A services config elsewhere widens the root to a directory that holds every file, keeping the
// layout the relative references need (the scenario's ../<kind>/, the services config's qos/).
TEST(Manifest, FilesOutsideTheConfigDirectoryKeepTheirLayout) {
  const fcs::recording::TemporaryDirectory tmp("fcs-manifest-test");
  fs::create_directories(tmp.path() + "/site/qos");
  fs::copy_file(kConfig + "/services.yaml", tmp.path() + "/site/services.yaml");
  fs::copy_file(kConfig + "/qos/fcs_profiles.xml", tmp.path() + "/site/qos/fcs_profiles.xml");
  fs::create_directories(tmp.path() + "/cfg");
  fs::copy(kConfig, tmp.path() + "/cfg", fs::copy_options::recursive);
  const RunManifest m =
      fcs::recording::make_manifest(tmp.path() + "/cfg/scenarios/paper-none.yaml", tmp.path() + "/site/services.yaml",
                                    tmp.path() + "/site/qos/fcs_profiles.xml", "", "");
  EXPECT_EQ(m.scenario_path, "cfg/scenarios/paper-none.yaml");
  EXPECT_EQ(m.services_config_path, "site/services.yaml");
  EXPECT_EQ(m.qos_profile_path, "site/qos/fcs_profiles.xml");
  const std::string dir = tmp.path() + "/out";
  const std::string scenario = fcs::recording::materialize(m, dir);
  EXPECT_EQ(fcs::config::load_scenario(scenario).name, "paper-none");
  EXPECT_NO_THROW(fcs::config::load_services_config(dir + "/" + m.services_config_path));
}

TEST(Manifest, RecordingWithoutOneHasNone) {
  const fcs::recording::TemporaryDirectory tmp("fcs-manifest-test");
  const std::string file = tmp.path() + "/plain.mcap";
  {
    fcs::mcap::Writer w;
    w.open(file);
    w.add_metadata("other", {{"k", "v"}});
    w.add_attachment("config/scenarios/x.yaml", "application/yaml", "name: x\n");
    w.close();
  }
  EXPECT_FALSE(fcs::recording::read_manifest(file).has_value());
}

// The manifest is written before any message: every cut after it still yields it.
TEST(Manifest, CutShortRecordingStillYieldsIt) {
  const RunManifest m = repo_manifest();
  const fcs::recording::TemporaryDirectory tmp("fcs-manifest-test");
  const std::string file = tmp.path() + "/run.mcap";
  write_recording(file, m);
  fcs::mcap::Reader full(file);
  ASSERT_TRUE(full.read_attachments().ok());
  std::uint64_t manifest_end = 0;
  for (const auto& a : full.attachment_indexes()) manifest_end = std::max(manifest_end, a.offset + a.length);
  const std::string bytes = slurp(file);
  ASSERT_LT(manifest_end + 500, bytes.size());
  for (std::size_t n :
       {static_cast<std::size_t>(manifest_end), static_cast<std::size_t>(manifest_end) + 300, bytes.size() - 30}) {
    const std::string cut = tmp.path() + "/cut.mcap";
    std::ofstream(cut, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(n));
    fcs::mcap::ReadResult damage;
    const auto back = fcs::recording::read_manifest(cut, &damage);
    EXPECT_FALSE(damage.ok()) << "cut at " << n;
    ASSERT_TRUE(back.has_value()) << "cut at " << n;
    EXPECT_EQ(back->config_files, m.config_files) << "cut at " << n;
  }
  // Cut inside the attachments: the manifest names a file the recording no longer holds.
  const std::string cut = tmp.path() + "/cut.mcap";
  std::ofstream(cut, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(manifest_end - 10));
  try {
    fcs::recording::read_manifest(cut);
    ADD_FAILURE() << "a manifest missing a file was accepted";
  } catch (const ManifestError& e) {
    EXPECT_NE(std::string(e.what()).find("but the recording holds no attachment config/"), std::string::npos)
        << e.what();
  }
}

// Writes an "fcs.run" record by hand with these pairs and attachments.
std::string hand_made(const fcs::recording::TemporaryDirectory& tmp, const std::map<std::string, std::string>& meta,
                      const std::vector<std::string>& attachments) {
  const std::string file = tmp.path() + "/hand.mcap";
  fcs::mcap::Writer w;
  w.open(file);
  w.add_metadata("fcs.run", meta);
  for (const std::string& a : attachments) w.add_attachment(a, "application/yaml", "name: x\n");
  w.close();
  return file;
}

void expect_refused(const std::string& file, const std::string& why) {
  try {
    fcs::recording::read_manifest(file);
    ADD_FAILURE() << "accepted; expected: " << why;
  } catch (const ManifestError& e) {
    EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
}

TEST(Manifest, UnusableManifestsAreRefusedByName) {
  const fcs::recording::TemporaryDirectory tmp("fcs-manifest-test");
  const std::map<std::string, std::string> good{{"manifest_version", "1"}, {"scenario_path", "scenarios/x.yaml"}};
  EXPECT_TRUE(fcs::recording::read_manifest(hand_made(tmp, good, {"config/scenarios/x.yaml"})).has_value());
  expect_refused(hand_made(tmp, good, {}), "names scenarios/x.yaml, but the recording holds no attachment");
  expect_refused(
      hand_made(tmp, {{"manifest_version", "2"}, {"scenario_path", "scenarios/x.yaml"}}, {"config/scenarios/x.yaml"}),
      "is version '2'; this FCS reads version 1");
  expect_refused(hand_made(tmp, {{"manifest_version", "1"}}, {}), "names no scenario_path");
  expect_refused(hand_made(tmp, good, {"config/scenarios/x.yaml", "config/../../etc/x.yaml"}),
                 "attachment 'config/../../etc/x.yaml'");
  expect_refused(hand_made(tmp, good, {"config/scenarios/x.yaml", "config//abs.yaml"}), "outside the config root");

  RunManifest m;
  m.scenario_path = "scenarios/x.yaml";
  m.config_files = {{"scenarios/x.yaml", "name: x\n"}, {"../x.yaml", ""}};
  EXPECT_THROW(fcs::recording::materialize(m, tmp.path() + "/m"), ManifestError);
  m.config_files = {{"other.yaml", ""}};
  EXPECT_THROW(fcs::recording::materialize(m, tmp.path() + "/m"), ManifestError);
}

TEST(Manifest, TemporaryDirectoryIsRemoved) {
  std::string path;
  {
    const fcs::recording::TemporaryDirectory tmp("fcs-manifest-test");
    path = tmp.path();
    std::ofstream(path + "/f") << "x";
    EXPECT_TRUE(fs::is_directory(path));
  }
  EXPECT_FALSE(fs::exists(path));
}

}  // namespace manifest_tests
