#include "fcs/bridge/static_files.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace fcs::bridge {

namespace fs = std::filesystem;

std::string content_type_of(std::string_view path) {
  const auto dot = path.rfind('.');
  const std::string_view ext = dot == std::string_view::npos ? "" : path.substr(dot);
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".csv") return "text/csv; charset=utf-8";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".ico") return "image/x-icon";
  return "application/octet-stream";
}

StaticFiles::StaticFiles(const std::string& root) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw std::runtime_error(root + ": not a directory (the dashboard's web root)");
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (!name.empty() && name[0] == '.') {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file()) continue;
    std::ifstream in(it->path(), std::ios::binary);
    std::ostringstream body;
    body << in.rdbuf();
    if (!in) throw std::runtime_error(it->path().string() + ": cannot read");
    const std::string resource = "/" + fs::relative(it->path(), root).generic_string();
    files_[resource] = File{content_type_of(resource), body.str()};
  }
  if (!files_.count("/index.html")) throw std::runtime_error(root + ": no index.html (the dashboard's web root)");
}

void StaticFiles::add_file(const std::string& resource, const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw std::runtime_error(path + ": not a file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream body;
  body << in.rdbuf();
  if (!in) throw std::runtime_error(path + ": cannot read");
  files_[resource] = File{content_type_of(resource), body.str()};
}

const StaticFiles::File* StaticFiles::find(std::string_view resource) const {
  const auto q = resource.find_first_of("?#");
  if (q != std::string_view::npos) resource = resource.substr(0, q);
  if (resource.empty() || resource == "/") resource = "/index.html";
  const auto it = files_.find(resource);
  return it == files_.end() ? nullptr : &it->second;
}

}  // namespace fcs::bridge
