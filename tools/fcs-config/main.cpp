// fcs-config: the config schema from the command line (docs/CONFIG.md has the keys).
//   fcs-config schema                    docs/CONFIG.md, generated from the schema
//   fcs-config check KIND FILE...        loads each FILE as the run does; "FILE: ok" per file
//   fcs-config get KIND FILE KEY...      the validated value of each KEY, one per line (defaults applied)
// KIND: services, scenario, aircraft, actuator, allocator, controller. Exit 2 for a bad file or key.
#include "fcs/config/loader.hpp"
#include "fcs/config/schema.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>
#include <vector>

namespace {

namespace schema = fcs::config::schema;

constexpr int kConfigError = 2;

std::vector<std::string> kind_names() {
  std::vector<std::string> names;
  for (const schema::FileSchema& s : schema::file_schemas()) names.push_back(s.name);
  return names;
}

int check(const std::string& kind, const std::vector<std::string>& files) {
  for (const std::string& f : files) {
    schema::check_file(schema::file_schema(kind)->kind, f);
    std::printf("%s: ok\n", f.c_str());
  }
  return 0;
}

int get(const std::string& kind, const std::string& file, const std::vector<std::string>& keys) {
  // All values first: a bad key prints nothing rather than half an answer.
  for (const std::string& v : schema::values_of(schema::file_schema(kind)->kind, file, keys)) {
    std::printf("%s\n", v.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fcs-config: the config schema (docs/CONFIG.md): validate files, read validated values"};
  app.require_subcommand(1);
  CLI::App* schema_cmd = app.add_subcommand("schema", "print docs/CONFIG.md, generated from the schema");
  std::string kind, file;
  std::vector<std::string> files, keys;
  CLI::App* check_cmd = app.add_subcommand("check", "load each FILE as a file of KIND, as the run does");
  check_cmd->add_option("kind", kind, "services, scenario, aircraft, actuator, allocator or controller")
      ->required()
      ->check(CLI::IsMember(kind_names()));
  check_cmd->add_option("files", files, "config files")->required();
  CLI::App* get_cmd = app.add_subcommand("get", "print the validated value of each KEY of FILE, one per line");
  get_cmd->add_option("kind", kind, "services, scenario, aircraft, actuator, allocator or controller")
      ->required()
      ->check(CLI::IsMember(kind_names()));
  get_cmd->add_option("file", file, "config file")->required();
  get_cmd->add_option("keys", keys, "dotted key paths, e.g. launch.stop_timeout_s or faults[0].at_s")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kConfigError;
  }
  try {
    if (*schema_cmd) {
      std::fputs(schema::markdown().c_str(), stdout);
      return 0;
    }
    if (*check_cmd) return check(kind, files);
    return get(kind, file, keys);
  } catch (const fcs::config::ConfigError& e) {
    std::fprintf(stderr, "fcs-config: %s\n", e.what());
    return kConfigError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs-config: error: %s\n", e.what());
    return 1;
  }
}
