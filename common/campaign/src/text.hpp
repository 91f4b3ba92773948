// What the campaign's writers and readers share: files, CSV cells and JSON text. Internal to
// fcs_campaign.
#pragma once

#include "fcs/io/json.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fcs::campaign::detail {

// Throws std::runtime_error naming the file.
void write_file(const std::filesystem::path& path, const std::string& text);
std::string read_file(const std::filesystem::path& path);
std::vector<std::string> read_lines(const std::filesystem::path& path);

std::vector<std::string> split_csv(const std::string& line);
std::string join_csv(const std::vector<std::string>& cells);

using fcs::io::json_string;
// Shortest exact, null for NaN and infinities (JSON has neither).
std::string json_number(double v);
// A JSON list of numbers.
std::string json_numbers(const std::vector<double>& v);
std::optional<double> parse_number(const std::string& s);
std::string hex64(std::uint64_t v);

}  // namespace fcs::campaign::detail
