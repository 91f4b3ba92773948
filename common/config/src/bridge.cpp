#include "fcs/config/bridge.hpp"

#include "binding.hpp"
#include "table.hpp"
#include "validate.hpp"
#include "yaml_doc.hpp"

#include <filesystem>

namespace fcs::config {

BridgeConfig load_bridge_config(const std::string& path) {
  const detail::YamlDoc d(path);
  BridgeConfig c = detail::read_as<BridgeConfig>(detail::validate(d, schema::file_schema(schema::FileKind::kBridge)));
  c.source_file = path;
  return c;
}

std::string default_bridge_config_path(const std::string& services_config_path) {
  return (std::filesystem::absolute(services_config_path).parent_path() / "bridge.yaml").lexically_normal().string();
}

std::map<std::string, std::string> dashboard_metadata(const DashboardConfig& d) {
  BridgeConfig c;
  c.dashboard = d;
  std::map<std::string, std::string> out;
  for (const schema::Key* k : detail::children(schema::file_schema(schema::FileKind::kBridge), "dashboard")) {
    out[k->path] = detail::bound<BridgeConfig>(*k).write(c, {}).Scalar();
  }
  return out;
}

}  // namespace fcs::config
