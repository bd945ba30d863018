#include "firmware_app/config/config_loader.hpp"

#include "firmware_app/config/config_include.hpp"
#include "firmware_app/config/config_overrides.hpp"
#include "firmware_app/config/config_schema.hpp"

namespace deckloc::app {

ServiceConfig load_config(const std::string& path, const std::vector<std::string>& overrides) {
  ConfigTree tree = read_config_tree_file(path);
  apply_overrides(overrides, tree);
  return read_service_config(tree, path);
}

ServiceConfig load_config_from_string(const std::string& yaml, const std::string& source_name,
                                      const std::vector<std::string>& overrides) {
  ConfigTree tree = read_config_tree_text(yaml, source_name);
  apply_overrides(overrides, tree);
  return read_service_config(tree, source_name);
}

}  // namespace deckloc::app
