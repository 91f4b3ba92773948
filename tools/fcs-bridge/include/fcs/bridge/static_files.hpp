// The dashboard page's files (web/dashboard), read once at start-up: requests are answered from
// memory, and only a path naming one of those files is served (nothing else on disk is reachable).
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <string_view>

namespace fcs::bridge {

class StaticFiles {
 public:
  struct File {
    std::string content_type;
    std::string body;
  };
  // Every regular file under `root` (hidden ones left out). Throws std::runtime_error naming the
  // root when it is not a directory, holds no index.html, or a file cannot be read.
  explicit StaticFiles(const std::string& root);
  // The file a request names: "/" is /index.html, a query string is ignored. nullptr: none.
  const File* find(std::string_view resource) const;
  // Serves `path`'s content at `resource` ("/overlay/trace.csv"). Throws std::runtime_error naming
  // the file when it cannot be read.
  void add_file(const std::string& resource, const std::string& path);
  std::size_t size() const { return files_.size(); }

 private:
  std::map<std::string, File, std::less<>> files_;  // "/index.html" -> file
};

// By extension: text/html, text/javascript (.js, .mjs), text/css, text/csv, image/png, ...
std::string content_type_of(std::string_view path);

}  // namespace fcs::bridge
