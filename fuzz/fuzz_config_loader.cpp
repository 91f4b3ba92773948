// libFuzzer target for the YAML config loader (fcs_config): the input bytes are one config file.
// FCS_FUZZ_LOADER picks which loader reads it:
//   scenario    load_scenario on <tmp>/scenarios/fuzz.yaml, next to a copy of config/'s preset
//               directories, so the preset names a scenario gives resolve and load
//   aircraft, actuator, allocator, controller   the preset loader, on <tmp>/fuzz.yaml
// Any input must either load or be refused with ConfigError. Any other exception escaping, a
// crash or a sanitizer report (the build adds ASan + UBSan) is a bug.
#include "fcs/config/loader.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <typeinfo>

#ifndef FCS_FUZZ_LOADER
#error "FCS_FUZZ_LOADER must name the loader under test"
#endif

namespace {

namespace fs = std::filesystem;

fs::path g_root;      // the private temp copy of config/
std::string g_input;  // where each input is written

[[noreturn]] void bug(const char* what) {
  std::fprintf(stderr, "fuzz_config_loader(%s): %s\n", FCS_FUZZ_LOADER, what);
  std::abort();
}

void remove_root() {
  std::error_code ec;
  if (!g_root.empty()) fs::remove_all(g_root, ec);
}

void setup() {
  std::string tmpl = (fs::temp_directory_path() / "fcs-fuzz-config-XXXXXX").string();
  if (mkdtemp(tmpl.data()) == nullptr) bug("mkdtemp failed");
  g_root = tmpl;
  std::atexit(remove_root);
  const std::string kind = FCS_FUZZ_LOADER;
  if (kind == "scenario") {
    const fs::path src = fs::path(FCS_SOURCE_DIR) / "config";
    for (const char* dir : {"aircraft", "actuators", "allocators", "controllers"}) {
      fs::copy(src / dir, g_root / dir, fs::copy_options::recursive);
    }
    fs::create_directory(g_root / "scenarios");
    g_input = (g_root / "scenarios" / "fuzz.yaml").string();
  } else {
    g_input = (g_root / "fuzz.yaml").string();
  }
}

void check(const fcs::Scenario& s) {
  // What the loader promises about a scenario it accepts.
  if (!(s.step_s > 0.0 && s.step_s <= s.duration_s && std::isfinite(s.duration_s) && s.steps() >= 1)) {
    bug("accepted a bad step_s/duration_s");
  }
}

void load(const std::string& path) {
  const std::string kind = FCS_FUZZ_LOADER;
  if (kind == "scenario") {
    check(fcs::config::load_scenario(path));
  } else if (kind == "aircraft") {
    (void)fcs::config::load_aircraft(path);
  } else if (kind == "actuator") {
    (void)fcs::config::load_actuator_preset(path);
  } else if (kind == "allocator") {
    (void)fcs::config::load_allocator(path);
  } else if (kind == "controller") {
    (void)fcs::config::load_controller(path);
  } else {
    bug("unknown FCS_FUZZ_LOADER");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (g_root.empty()) setup();
  {
    std::ofstream f(g_input, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!f) bug("cannot write the input file");
  }
  try {
    load(g_input);
  } catch (const fcs::config::ConfigError&) {
    // The documented refusal.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_config_loader(%s): exception other than ConfigError escaped: %s: %s\n", FCS_FUZZ_LOADER,
                 typeid(e).name(), e.what());
    std::abort();
  } catch (...) {
    bug("non-std exception escaped");
  }
  return 0;
}
