// How every FCS tool reads its command line: --help prints and exits 0; any other problem with the
// arguments is one line, "<tool>: <option>: <what is wrong>; expects <what it takes>", and exit 2,
// the status every FCS program gives bad arguments (CLI11's own codes, 105 to 115, are not ours).
#pragma once

#include <CLI/CLI.hpp>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <regex>
#include <string>
#include <vector>

namespace fcs::tools {

namespace detail {

// Every option of `app` and of its subcommands.
inline void collect_options(const CLI::App& app, std::vector<const CLI::Option*>& out) {
  for (const CLI::Option* o : app.get_options()) out.push_back(o);
  for (const CLI::App* sub : app.get_subcommands({})) collect_options(*sub, out);
}

// The option a CLI11 message is about: the longest of its names that the message mentions.
inline const CLI::Option* option_named_in(const CLI::App& app, const std::string& message) {
  std::vector<const CLI::Option*> options;
  collect_options(app, options);
  const CLI::Option* best = nullptr;
  std::size_t best_length = 0;
  for (const CLI::Option* o : options) {
    for (const std::string& n : o->get_lnames()) {
      const std::string name = "--" + n;
      if (name.size() > best_length && message.find(name) != std::string::npos) {
        best = o;
        best_length = name.size();
      }
    }
    for (const std::string& n : o->get_snames()) {
      const std::string name = "-" + n;
      if (name.size() + 1 > best_length && message.find(name + " ") != std::string::npos) {
        best = o;
        best_length = name.size() + 1;
      }
    }
  }
  return best;
}

}  // namespace detail

// What an option takes, as its --help shows it: "--rate FLOAT (POSITIVE): replay speed ...".
inline std::string option_expects(const CLI::Option& o) {
  if (o.get_type_size() == 0) return o.get_name() + ", a flag (no value)";
  std::string type = o.get_type_name();
  if (type.empty()) type = "TEXT";
  // CLI11 writes "INT:INT in [0 - 232]" or "FLOAT:POSITIVE": the base type, then what the check wants.
  const std::size_t colon = type.find(':');
  if (colon != std::string::npos) {
    const std::string base = type.substr(0, colon), check = type.substr(colon + 1);
    type = check.rfind(base, 0) == 0 ? check : base + " (" + check + ")";
  }
  const std::string& help = o.get_description();
  return o.get_name() + " " + type + (help.empty() ? "" : ": " + help);
}

namespace detail {

// CLI11 states "positive" as a range up to the largest double, 300 digits long: said shortly.
inline std::string shortened(std::string message) {
  static const std::regex huge_range(R"(not in range (\S+) to [0-9]{40,}\.[0-9]+)");
  message = std::regex_replace(message, huge_range, "not a number in [$1, ...)");
  return message;
}

// The first command-line word that names no option of the app or its subcommands ("--bogus"),
// or "" when every one does. Values (after an option, or negative numbers) are not options.
inline std::string unknown_option(const CLI::App& app, int argc, char** argv) {
  std::vector<const CLI::Option*> options;
  collect_options(app, options);
  for (int i = 1; i < argc; ++i) {
    std::string word = argv[i];
    if (word == "--") break;
    if (word.size() < 2 || word[0] != '-' || (std::isdigit(static_cast<unsigned char>(word[1])) != 0) ||
        word[1] == '.') {
      continue;
    }
    const bool is_long = word.rfind("--", 0) == 0;
    std::string name = is_long ? word.substr(2, word.find('=') - 2) : word.substr(1, 1);
    bool known = name == "help" || name == "h";
    for (const CLI::Option* o : options) {
      for (const std::string& n : is_long ? o->get_lnames() : o->get_snames()) known = known || n == name;
    }
    if (!known) return is_long ? "--" + name : "-" + name;
  }
  return "";
}

}  // namespace detail

// Parses the command line; nullopt: go on; else the exit status (0 after --help, 2 after a bad
// argument, said on stderr naming the option and what it takes).
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, const std::string& tool) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help
    std::string message = detail::shortened(e.what());
    // An unknown option first: CLI11 would report a missing required one instead.
    if (const std::string unknown = detail::unknown_option(app, argc, argv); !unknown.empty()) {
      message = "unknown option " + unknown;
    } else if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr) {
      std::string extra = message.substr(message.find(':') + 1);
      while (!extra.empty() && extra.front() == ' ') extra.erase(extra.begin());
      message = "unexpected argument " + extra;
    }
    std::string expects;
    if (const CLI::Option* o = detail::option_named_in(app, message)) expects = "; expects " + option_expects(*o);
    std::fprintf(stderr, "%s: %s%s (%s --help lists every option)\n", tool.c_str(), message.c_str(), expects.c_str(),
                 tool.c_str());
    return 2;
  }
}

// An error about a --scenario that is a scenario's name ("paper-deadzone") rather than its file:
// `what` followed by the file meant, when there is one (beside the working directory, or in the
// config tree this executable belongs to: the source tree it was built from, or an installation).
inline std::string with_scenario_hint(const std::string& what, const std::string& scenario) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (what.find("cannot open file") == std::string::npos || scenario.find('/') != std::string::npos ||
      fs::exists(scenario, ec)) {
    return what;
  }
  const std::string file =
      scenario.size() > 5 && scenario.compare(scenario.size() - 5, 5, ".yaml") == 0 ? scenario : scenario + ".yaml";
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec).parent_path();
  for (const fs::path& dir :
       {fs::path("config/scenarios"), exe / "../../config/scenarios", exe / "../share/fcs/config/scenarios"}) {
    const fs::path candidate = dir / file;
    if (fs::exists(candidate, ec)) {
      return what + " (a file is expected: --scenario " + fs::weakly_canonical(candidate, ec).string() + ")";
    }
  }
  return what;
}

}  // namespace fcs::tools
