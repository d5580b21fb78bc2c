// Default output folders of scenes (scene_io.hpp).
#include <toml++/toml.h>

#include "fiberdem/io/scene_io.hpp"

namespace fiberdem {

namespace fs = std::filesystem;

namespace {
fs::path from_key(const std::string& dir, const fs::path& scene_file) {
  return dir.empty() ? fs::path("out") / scene_file.stem() : fs::path(dir);
}
}  // namespace

fs::path default_output_dir(const Scene& scene) { return from_key(scene.output.dir, scene.source); }

fs::path default_output_dir_of(const fs::path& scene_file) {
  toml::table root;
  try {
    root = toml::parse_file(scene_file.string());
  } catch (const toml::parse_error& e) {
    throw InputError(scene_file.string() + ": cannot read its [output] dir (" +
                     std::string(e.description()) + ")");
  }
  const toml::node* dir = root.at_path("output.dir").node();
  if (dir && !dir->is_string())
    throw InputError(scene_file.string() + ": output.dir must be a string");
  return from_key(dir ? dir->as_string()->get() : std::string(), scene_file);
}

}  // namespace fiberdem
